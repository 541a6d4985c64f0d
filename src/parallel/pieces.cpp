#include "parallel/pieces.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "io/id_order.hpp"

namespace dem {

namespace {

template <class T>
void copyRows(const std::vector<T>& in, size_t n_rows, const std::vector<std::int64_t>& rows, std::vector<T>& out,
              const std::string& key) {
  out.clear();
  if (n_rows == 0 || in.empty()) return;
  if (in.size() % n_rows != 0)
    throw std::runtime_error("checkpoint " + key + " has " + std::to_string(in.size()) +
                             " elements, not a multiple of its " + std::to_string(n_rows) + " rows");
  const size_t w = in.size() / n_rows;
  out.resize(rows.size() * w);
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k] < 0 || size_t(rows[k]) >= n_rows) throw std::logic_error("extractPiece: row out of range");
    std::copy_n(in.begin() + std::ptrdiff_t(size_t(rows[k]) * w), w, out.begin() + std::ptrdiff_t(k * w));
  }
}

template <class Map>
void extractSection(char section, const Map& in, Map& out, size_t n, size_t ns, const std::vector<std::int64_t>& rows,
                    const std::vector<std::int64_t>& slots) {
  for (const auto& [k, v] : in) {
    const CheckpointRows kind = checkpointRows(section, k);
    if (section == 'i' && (k == "contacts/first" || k == "contacts/second")) continue;  // as ids in Piece
    if (kind == CheckpointRows::Particle) copyRows(v, n, rows, out[k], k);
    else if (kind == CheckpointRows::Slot) copyRows(v, ns, slots, out[k], k);
  }
}

// --- bytes ---
struct Writer {
  Bytes b;
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void raw(const void* p, size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void str(const std::string& s) { u64(s.size()); raw(s.data(), s.size()); }
  template <class T>
  void vec(const std::vector<T>& v) { u64(v.size()); if (!v.empty()) raw(v.data(), v.size() * sizeof(T)); }
  template <class Map>
  void map(const Map& m) {
    u64(m.size());
    for (const auto& [k, v] : m) { str(k); vec(v); }
  }
};
struct Reader {
  const Bytes& b;
  size_t at = 0;
  void raw(void* p, size_t n) {
    if (n > b.size() - at) throw std::runtime_error("a decomposition message is truncated");
    std::memcpy(p, b.data() + at, n);
    at += n;
  }
  std::uint64_t u64() { std::uint64_t v; raw(&v, sizeof v); return v; }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > b.size() - at) throw std::runtime_error("a decomposition message is truncated");
    std::string s(reinterpret_cast<const char*>(b.data() + at), size_t(n));
    at += size_t(n);
    return s;
  }
  template <class T>
  std::vector<T> vec() {
    const std::uint64_t n = u64();
    if (n > (b.size() - at) / sizeof(T)) throw std::runtime_error("a decomposition message is truncated");
    std::vector<T> v(static_cast<size_t>(n));
    if (n > 0) raw(v.data(), size_t(n) * sizeof(T));
    return v;
  }
  template <class Map>
  void map(Map& m) {
    const std::uint64_t n = u64();
    for (std::uint64_t q = 0; q < n; ++q) {
      std::string k = str();
      m[k] = vec<typename Map::mapped_type::value_type>();
    }
  }
};

/// Row width of key k across the pieces (elements per row; 0 when no piece has a row of it).
template <class Get>
size_t rowWidth(const std::vector<Piece>& pieces, Get rows_of, const std::string& k, bool per_slot) {
  for (const Piece& p : pieces) {
    const size_t n = per_slot ? p.first.size() : p.id.size();
    const auto* v = rows_of(p, k);
    if (v && n > 0 && !v->empty()) return v->size() / n;
  }
  return 0;
}

}  // namespace

Piece extractPiece(const Checkpoint& c, const std::vector<std::int64_t>& rows, const std::vector<std::uint8_t>& owned,
                   const std::vector<std::int64_t>& slots) {
  if (owned.size() != rows.size()) throw std::logic_error("extractPiece: one owned flag per row");
  const auto& id = c.i64.at("particles/id");
  const auto& first = c.i64.at("contacts/first");
  const auto& second = c.i64.at("contacts/second");
  const auto& build_id = c.i64.at("contacts/build_id");
  if (build_id != id)
    throw std::logic_error("extractPiece: the list was built for another storage order (save right after a rebuild)");
  const size_t n = id.size(), ns = first.size();
  Piece p;
  extractSection('f', c.f64, p.rows.f64, n, ns, rows, slots);
  extractSection('i', c.i64, p.rows.i64, n, ns, rows, slots);
  extractSection('b', c.bytes, p.rows.bytes, n, ns, rows, slots);
  p.id.reserve(rows.size());
  for (const std::int64_t r : rows) p.id.push_back(id[size_t(r)]);
  p.owned = owned;
  for (const std::int64_t s : slots) {
    if (s < 0 || size_t(s) >= ns) throw std::logic_error("extractPiece: slot out of range");
    p.first.push_back(id.at(size_t(first[size_t(s)])));
    p.second.push_back(id.at(size_t(second[size_t(s)])));
  }
  return p;
}

Bytes packPiece(const Piece& p) {
  Writer w;
  w.map(p.rows.f64);
  w.map(p.rows.i64);
  w.map(p.rows.bytes);
  w.vec(p.id);
  w.vec(p.owned);
  w.vec(p.first);
  w.vec(p.second);
  return std::move(w.b);
}

Piece unpackPiece(const Bytes& b) {
  Reader r{b};
  Piece p;
  r.map(p.rows.f64);
  r.map(p.rows.i64);
  r.map(p.rows.bytes);
  p.id = r.vec<std::int64_t>();
  p.owned = r.vec<std::uint8_t>();
  p.first = r.vec<std::int64_t>();
  p.second = r.vec<std::int64_t>();
  if (r.at != b.size() || p.owned.size() != p.id.size() || p.first.size() != p.second.size())
    throw std::runtime_error("a decomposition message is malformed");
  return p;
}

Checkpoint assemblePieces(const std::vector<Piece>& pieces, const Checkpoint& like, std::int64_t& n_owned) {
  // The particles: (id, owned, piece, row), once per id.
  struct Src { std::int64_t id; bool owned; size_t piece, row; };
  std::vector<Src> src;
  for (size_t q = 0; q < pieces.size(); ++q)
    for (size_t k = 0; k < pieces[q].id.size(); ++k) src.push_back({pieces[q].id[k], pieces[q].owned[k] != 0, q, k});
  std::stable_sort(src.begin(), src.end(), [](const Src& a, const Src& b) { return a.id < b.id; });
  src.erase(std::unique(src.begin(), src.end(), [](const Src& a, const Src& b) { return a.id == b.id; }), src.end());
  std::stable_partition(src.begin(), src.end(), [](const Src& s) { return s.owned; });
  const size_t n = src.size();
  n_owned = std::int64_t(std::count_if(src.begin(), src.end(), [](const Src& s) { return s.owned; }));
  std::unordered_map<std::int64_t, std::int64_t> local;  // id -> storage index
  local.reserve(n);
  for (size_t i = 0; i < n; ++i) local.emplace(src[i].id, std::int64_t(i));

  // The slots among them, once per (id, id), as the detection orders them.
  struct Slot { std::int64_t a, b, ga, gb; size_t piece, row; };
  std::vector<Slot> slots;
  for (size_t q = 0; q < pieces.size(); ++q)
    for (size_t k = 0; k < pieces[q].first.size(); ++k) {
      const auto ia = local.find(pieces[q].first[k]), ib = local.find(pieces[q].second[k]);
      if (ia == local.end() || ib == local.end()) continue;
      slots.push_back({ia->second, ib->second, pieces[q].first[k], pieces[q].second[k], q, k});
    }
  std::stable_sort(slots.begin(), slots.end(),
                   [](const Slot& x, const Slot& y) { return std::make_pair(x.a, x.gb) < std::make_pair(y.a, y.gb); });
  slots.erase(std::unique(slots.begin(), slots.end(), [](const Slot& x, const Slot& y) { return x.a == y.a && x.b == y.b; }),
              slots.end());
  const size_t ns = slots.size();

  Checkpoint o;
  o.scene_text = like.scene_text;
  o.model = like.model;
  o.time = like.time;
  o.step = like.step;
  o.rebuilds = like.rebuilds;
  o.builds = like.builds;
  auto fill = [&](char section, const auto& like_map, auto& out_map, auto rows_of) {
    for (const auto& kv : like_map) {
      const std::string& k = kv.first;
      const CheckpointRows kind = checkpointRows(section, k);
      auto& v = out_map[k];
      if (kind == CheckpointRows::Scalar) { v = kv.second; continue; }
      if (kind == CheckpointRows::List || (section == 'i' && (k == "contacts/first" || k == "contacts/second")))
        continue;  // rebuilt below
      const bool per_slot = kind == CheckpointRows::Slot;
      const size_t w = rowWidth(pieces, rows_of, k, per_slot);
      std::vector<decltype(rows_of(pieces[0], k))> in(pieces.size());  // each piece's array, looked up once
      for (size_t q = 0; q < pieces.size(); ++q) in[q] = rows_of(pieces[q], k);
      v.assign((per_slot ? ns : n) * w, {});
      for (size_t t = 0; t < (per_slot ? ns : n); ++t) {
        const size_t q = per_slot ? slots[t].piece : src[t].piece, r = per_slot ? slots[t].row : src[t].row;
        if (!in[q] || in[q]->size() < (r + 1) * w) throw std::runtime_error("a decomposition message lacks " + k);
        std::copy_n(in[q]->begin() + std::ptrdiff_t(r * w), w, v.begin() + std::ptrdiff_t(t * w));
      }
    }
  };
  fill('f', like.f64, o.f64, [](const Piece& p, const std::string& k) {
    const auto it = p.rows.f64.find(k);
    return it == p.rows.f64.end() ? nullptr : &it->second;
  });
  fill('i', like.i64, o.i64, [](const Piece& p, const std::string& k) {
    const auto it = p.rows.i64.find(k);
    return it == p.rows.i64.end() ? nullptr : &it->second;
  });
  fill('b', like.bytes, o.bytes, [](const Piece& p, const std::string& k) {
    const auto it = p.rows.bytes.find(k);
    return it == p.rows.bytes.end() ? nullptr : &it->second;
  });
  // The list: rows by first (storage index), partners by id; the transposed index by the id of first.
  std::vector<std::int64_t> first(ns), second(ns), off(n + 1, 0), troff(n + 1, 0), tr(ns);
  for (size_t s = 0; s < ns; ++s) {
    first[s] = slots[s].a;
    second[s] = slots[s].b;
    ++off[size_t(slots[s].a) + 1];
    ++troff[size_t(slots[s].b) + 1];
  }
  std::partial_sum(off.begin(), off.end(), off.begin());
  std::partial_sum(troff.begin(), troff.end(), troff.begin());
  std::vector<size_t> by_first_id(ns);
  std::iota(by_first_id.begin(), by_first_id.end(), size_t(0));
  std::stable_sort(by_first_id.begin(), by_first_id.end(), [&](size_t x, size_t y) { return slots[x].ga < slots[y].ga; });
  std::vector<std::int64_t> cursor(troff.begin(), troff.end() - 1);
  for (const size_t s : by_first_id) tr[size_t(cursor[size_t(slots[s].b)]++)] = std::int64_t(s);
  o.i64["contacts/first"] = first;
  o.i64["contacts/second"] = second;
  o.i64["contacts/offsets"] = off;
  o.i64["contacts/tr_offsets"] = troff;
  o.i64["contacts/tr_slots"] = tr;
  return o;
}

}  // namespace dem

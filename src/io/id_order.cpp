#include "io/id_order.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

namespace {

bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }
bool endsWith(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

const std::vector<std::int64_t>& need(const Checkpoint& c, const std::string& key) {
  const auto it = c.i64.find(key);
  if (it == c.i64.end()) throw std::runtime_error("inIdOrder: the checkpoint has no " + key);
  return it->second;
}

/// out row k = in row order[k], rows of in.size() / order.size() elements.
template <class T>
std::vector<T> permuteRows(const std::vector<T>& in, const std::vector<std::int64_t>& order, const std::string& key) {
  const size_t n = order.size();
  if (n == 0) return in;
  if (in.size() % n != 0)
    throw std::runtime_error("inIdOrder: " + key + " has " + std::to_string(in.size()) +
                             " elements, not a multiple of the " + std::to_string(n) + " rows");
  const size_t w = in.size() / n;
  std::vector<T> out(in.size());
  for (size_t k = 0; k < n; ++k)
    std::copy_n(in.begin() + std::ptrdiff_t(size_t(order[k]) * w), w, out.begin() + std::ptrdiff_t(k * w));
  return out;
}

/// order[g] = the storage index of id g; throws unless ids are 0..n-1, each once.
std::vector<std::int64_t> byId(const std::vector<std::int64_t>& id, const std::string& key) {
  std::vector<std::int64_t> order(id.size(), -1);
  for (size_t i = 0; i < id.size(); ++i) {
    const std::int64_t g = id[i];
    if (g < 0 || size_t(g) >= id.size() || order[size_t(g)] != -1)
      throw std::runtime_error("inIdOrder: " + key + " is not a permutation of 0.." + std::to_string(id.size() - 1) +
                               " (id " + std::to_string(g) + " at index " + std::to_string(i) + ")");
    order[size_t(g)] = std::int64_t(i);
  }
  return order;
}

}  // namespace

CheckpointRows checkpointRows(char section, const std::string& k) {
  using R = CheckpointRows;
  if (section == 'i') {
    if (k == "particles/id" || k == "particles/species" || k == "contacts/build_id") return R::Particle;
    if (k == "contacts/first" || k == "contacts/second") return R::Slot;
    if (k == "contacts/offsets" || k == "contacts/tr_offsets" || k == "contacts/tr_slots") return R::List;
  } else if (section == 'f') {
    if (startsWith(k, "particles/") || k == "liquid/film" || k == "contacts/x_ref") return R::Particle;
    if (k == "bodies/lid") return R::Scalar;
  } else if (section == 'b') {
    if (k == "history/walls" || (startsWith(k, "history/") && endsWith(k, "_walls"))) return R::Particle;
    if (k == "history/pairs" || (startsWith(k, "history/") && endsWith(k, "_pairs"))) return R::Slot;
    if (k == "walls") return R::Scalar;
  }
  throw std::logic_error("checkpoint key " + k + " is neither per particle nor per slot: add it to checkpointRows");
}

Checkpoint inIdOrder(const Checkpoint& c) {
  Checkpoint o = c;
  const auto& id = need(c, "particles/id");
  const auto& build_id = need(c, "contacts/build_id");
  const auto& offsets = need(c, "contacts/offsets");
  const auto& first = need(c, "contacts/first");
  const auto& second = need(c, "contacts/second");
  const size_t n = id.size(), ns = first.size();
  if (build_id.size() != n || offsets.size() != n + 1 || second.size() != ns)
    throw std::runtime_error("inIdOrder: the contact list does not match the " + std::to_string(n) + " particles");
  for (size_t k = 0; k < ns; ++k)
    if (first[k] < 0 || size_t(first[k]) >= n || second[k] < 0 || size_t(second[k]) >= n)
      throw std::runtime_error("inIdOrder: contact slot " + std::to_string(k) + " names particle " +
                               std::to_string(first[k] < 0 || size_t(first[k]) >= n ? first[k] : second[k]) +
                               " of " + std::to_string(n));
  const auto order = byId(id, "particles/id");
  const auto build_order = byId(build_id, "contacts/build_id");

  // Slots by (id of first, id of second), the ids of the build the list came from.
  std::vector<std::int64_t> slot_order(ns);
  std::iota(slot_order.begin(), slot_order.end(), std::int64_t(0));
  auto key = [&](std::int64_t s) {
    return std::make_pair(build_id[size_t(first[size_t(s)])], build_id[size_t(second[size_t(s)])]);
  };
  std::sort(slot_order.begin(), slot_order.end(), [&](std::int64_t a, std::int64_t b) { return key(a) < key(b); });
  // The list for storage in id order (index = id): rows by first, partners by id, and the
  // transposed index by the id of first.
  std::vector<std::int64_t> nfirst(ns), nsecond(ns), noff(n + 1, 0), ntroff(n + 1, 0), ntr(ns);
  for (size_t k = 0; k < ns; ++k) {
    const auto [a, b] = key(slot_order[k]);
    nfirst[k] = a;
    nsecond[k] = b;
    ++noff[size_t(a) + 1];
    ++ntroff[size_t(b) + 1];
  }
  std::partial_sum(noff.begin(), noff.end(), noff.begin());
  std::partial_sum(ntroff.begin(), ntroff.end(), ntroff.begin());
  std::vector<std::int64_t> cursor(ntroff.begin(), ntroff.end() - 1);
  // slots are in (first, second) order, so each segment fills by increasing id of first
  for (size_t k = 0; k < ns; ++k) ntr[size_t(cursor[size_t(nsecond[k])]++)] = std::int64_t(k);

  for (auto& [k, v] : o.i64) {
    if (k == "particles/id" || k == "contacts/build_id") {
      std::iota(v.begin(), v.end(), std::int64_t(0));
    } else if (k == "contacts/offsets") {
      v = noff;
    } else if (k == "contacts/first") {
      v = nfirst;
    } else if (k == "contacts/second") {
      v = nsecond;
    } else if (k == "contacts/tr_offsets") {
      v = ntroff;
    } else if (k == "contacts/tr_slots") {
      v = ntr;
    } else if (checkpointRows('i', k) == CheckpointRows::Particle) {
      v = permuteRows(c.i64.at(k), order, k);
    } else {
      throw std::logic_error("inIdOrder: checkpoint key " + k + " has no rule here");
    }
  }
  for (auto& [k, v] : o.f64) {
    const CheckpointRows rows = checkpointRows('f', k);
    if (k == "contacts/x_ref") v = permuteRows(c.f64.at(k), build_order, k);
    else if (rows == CheckpointRows::Particle) v = permuteRows(c.f64.at(k), order, k);
  }
  for (auto& [k, v] : o.bytes) {
    const CheckpointRows rows = checkpointRows('b', k);
    if (rows == CheckpointRows::Particle) {
      v = permuteRows(c.bytes.at(k), order, k);
    } else if (rows == CheckpointRows::Slot) {
      if (ns == 0) continue;
      v = permuteRows(c.bytes.at(k), slot_order, k);
    }
  }
  return o;
}

}  // namespace dem

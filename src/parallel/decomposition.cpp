#include "parallel/decomposition.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "parallel/pieces.hpp"

namespace dem {

namespace {

const std::vector<double>& coordinates(const Checkpoint& c, const char* key) {
  const auto it = c.f64.find(key);
  if (it == c.f64.end()) throw std::logic_error(std::string("Decomposition: the checkpoint has no ") + key);
  return it->second;
}

}  // namespace

Decomposition::Decomposition(const Comm& comm, Slabs slabs, double halo)
    : comm_(comm), slabs_(std::move(slabs)), halo_(halo) {
  if (slabs_.ranks() != comm_.size())
    throw std::logic_error("Decomposition: " + std::to_string(slabs_.ranks()) + " slabs for " +
                           std::to_string(comm_.size()) + " ranks");
  if (!(halo_ > 0)) throw std::logic_error("Decomposition: the halo must be positive");
}

Slabs Decomposition::cutsFor(const Checkpoint& whole, int ranks, int axis, double lo, double hi, bool periodic,
                             bool even) {
  const auto& x = coordinates(whole, "contacts/x_ref");
  const size_t n = x.size() / 3;
  std::vector<double> coord(n), weight(n, 1.0);
  for (size_t i = 0; i < n; ++i) coord[i] = x[3 * i + size_t(axis)];
  for (const char* k : {"contacts/first", "contacts/second"})
    for (const std::int64_t i : whole.i64.at(k)) weight.at(size_t(i)) += 1.0;
  if (even) weight.assign(n, 0.0);  // no weight at all: weightedSlabs cuts equal widths
  return weightedSlabs(coord, weight, ranks, axis, lo, hi, periodic);
}

std::int64_t Decomposition::ghosts() const {
  std::int64_t g = 0;
  for (const auto& r : recv_) g += std::int64_t(r.size());
  return g;
}

Checkpoint Decomposition::fromFull(const Checkpoint& whole) {
  const auto& x = coordinates(whole, "contacts/x_ref");  // the positions the list was built at
  const int me = comm_.rank();
  const size_t n = x.size() / 3;
  std::vector<std::int64_t> rows;
  std::vector<std::uint8_t> owned, keep(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const double c = x[3 * i + size_t(slabs_.axis)];
    const bool own = slabs_.owner(c) == me;
    bool ghost = false;
    if (!own)
      for (const int r : slabs_.ghostRanks(c, halo_)) ghost = ghost || r == me;
    if (own || ghost) {
      rows.push_back(std::int64_t(i));
      owned.push_back(own ? 1 : 0);
      keep[i] = own ? 2 : 1;
    }
  }
  // the listed pairs of this rank's own particles (two ghosts' pairs are their owners' to list)
  const auto& first = whole.i64.at("contacts/first");
  const auto& second = whole.i64.at("contacts/second");
  std::vector<std::int64_t> slots;
  for (size_t s = 0; s < first.size(); ++s) {
    const int a = keep.at(size_t(first[s])), b = keep.at(size_t(second[s]));
    if (a && b && (a == 2 || b == 2)) slots.push_back(std::int64_t(s));
  }
  std::vector<Bytes> mine(size_t(comm_.size()));
  mine[size_t(me)] = packPiece(extractPiece(whole, rows, owned, slots));
  return assembleAndPlan(mine, whole, "contacts/x_ref");
}

Checkpoint Decomposition::migrate(const Checkpoint& local) {
  const auto& x = coordinates(local, "particles/x");  // wrapped; the rebuild that follows lists at these
  const int R = comm_.size();
  const size_t n_own = size_t(owned_);
  // Where each owned particle goes: its owner (as owned) and the ranks within the halo (as a ghost).
  std::vector<std::vector<int>> dest(n_own);
  std::vector<std::vector<std::int64_t>> rows(static_cast<size_t>(R)), slots(static_cast<size_t>(R));
  std::vector<std::vector<std::uint8_t>> owned(static_cast<size_t>(R));
  for (size_t i = 0; i < n_own; ++i) {
    const double c = x[3 * i + size_t(slabs_.axis)];
    const int o = slabs_.owner(c);
    dest[i].push_back(o);
    for (const int r : slabs_.ghostRanks(c, halo_)) dest[i].push_back(r);
    for (const int r : dest[i]) {
      rows[size_t(r)].push_back(std::int64_t(i));
      owned[size_t(r)].push_back(r == o ? 1 : 0);
    }
  }
  // Every slot with an owned particle goes wherever that particle goes (its copy here is right:
  // an owned particle's pairs are exactly the one-process run's); the receiver keeps it when it
  // holds both particles.
  const auto& first = local.i64.at("contacts/first");
  const auto& second = local.i64.at("contacts/second");
  std::vector<std::int64_t> last(size_t(R), -1);
  for (size_t s = 0; s < first.size(); ++s)
    for (const std::int64_t e : {first[s], second[s]}) {
      if (e < 0 || size_t(e) >= n_own) continue;
      for (const int r : dest[size_t(e)])
        if (last[size_t(r)] != std::int64_t(s)) {
          slots[size_t(r)].push_back(std::int64_t(s));
          last[size_t(r)] = std::int64_t(s);
        }
    }
  std::vector<Bytes> send(static_cast<size_t>(R));
  for (int r = 0; r < R; ++r)
    if (!rows[size_t(r)].empty())
      send[size_t(r)] = packPiece(extractPiece(local, rows[size_t(r)], owned[size_t(r)], slots[size_t(r)]));
  return assembleAndPlan(comm_.exchange(send), local, "particles/x");
}

Checkpoint Decomposition::assembleAndPlan(const std::vector<Bytes>& received, const Checkpoint& like,
                                          const char* coordinate) {
  std::vector<Piece> pieces;
  for (const Bytes& b : received)
    if (!b.empty()) pieces.push_back(unpackPiece(b));
  Checkpoint local = assemblePieces(pieces, like, owned_);
  // The ghost refresh: the same rule on both sides, from the same coordinates (bit for bit).
  const auto& x = coordinates(local, coordinate);
  const int R = comm_.size(), me = comm_.rank();
  send_.assign(size_t(R), {});
  recv_.assign(size_t(R), {});
  const size_t n = x.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    const double c = x[3 * i + size_t(slabs_.axis)];
    if (std::int64_t(i) < owned_) {
      for (const int r : slabs_.ghostRanks(c, halo_)) send_[size_t(r)].push_back(std::int64_t(i));
    } else {
      const int o = slabs_.owner(c);
      if (o == me) throw std::logic_error("Decomposition: a ghost of this rank belongs to it");
      recv_[size_t(o)].push_back(std::int64_t(i));
    }
  }
  return local;
}

Checkpoint Decomposition::gatherWhole(const Checkpoint& local, bool slots) const {
  std::vector<std::int64_t> rows, sl;
  for (std::int64_t i = 0; i < owned_; ++i) rows.push_back(i);
  const auto& first = local.i64.at("contacts/first");
  if (slots)
    for (size_t s = 0; s < first.size(); ++s)
      if (first[s] < owned_) sl.push_back(std::int64_t(s));
  const std::vector<Bytes> all =
      comm_.allGather(packPiece(extractPiece(local, rows, std::vector<std::uint8_t>(rows.size(), 1), sl)));
  std::vector<Piece> pieces;
  for (const Bytes& b : all) pieces.push_back(unpackPiece(b));
  std::int64_t n = 0;
  return assemblePieces(pieces, local, n);
}

}  // namespace dem

// Simulation on several ranks (issue 16): the members that split a run over the ranks of a Comm
// and keep each rank's part right (src/parallel/decomposition.hpp says how, and why the result
// does not depend on the rank count). Host side; the kernels are the one-process ones, run over
// this rank's owned particles and ghosts. Included by src/simulation.hpp.
#pragma once
#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "simulation.hpp"

namespace dem {

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::decompose(const Comm& comm, const DecompositionOptions& opt) {
  if (dd_) throw std::logic_error("Simulation::decompose: already decomposed");
  if (has_bodies_)
    throw std::runtime_error("a scene with a rigid body (the shear cell's lid) runs on one process: the lid moves with "
                             "the load of every particle at every step. Run it without mpirun.");
  if (liquid_.on())
    throw std::runtime_error("conserved liquid (capillary.liquid = \"conserved\") runs on one process: a particle's "
                             "film is shared among all its forming bridges, which a rank does not all see for a "
                             "ghost. Run it without mpirun, or without capillary.liquid = \"conserved\".");
  if (opt.axis < 0 || opt.axis > 2) throw std::logic_error("Simulation::decompose: axis must be 0, 1 or 2");
  Checkpoint whole;
  save(whole);
  const auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.radius);
  double rmax = 0;
  for (size_t i = 0; i < r.extent(0); ++i) rmax = std::max(rmax, double(r(i)));
  // The farthest centre distance at which a pair is listed (detection: gap < skin + range), with
  // a margin for the rounding of the slab distance.
  const double halo = (2.0 * rmax + det_.skin + det_.range) * (1.0 + 1e-9) + 1e-12;
  const int a = opt.axis;
  Slabs s = Decomposition::cutsFor(whole, comm.size(), a, dom_.lo[a], dom_.hi[a], dom_.periodic[a], opt.even);
  dd_ = std::make_unique<Decomposition>(comm, std::move(s), halo);
  prm_.reorder_every = 0;  // the storage is the decomposition's: owned by id, then ghosts by id
  restoreResized(dd_->fromFull(whole));
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::restoreResized(const Checkpoint& c) {
  p_.allocate(index_t(c.i64.at("particles/id").size()));
  restore(c);
  det_.keyByIndex(p_.n);  // the history remap's key: dense local indices (the ids are a sparse subset)
  det_.owned = index_t(dd_->owned());  // no pairs of two ghosts in this rank's lists
  if (record_walls_ || has_bodies_) allocateWallLoads();
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::migrate() {
  wrapPositions();  // the rebuild's own wrap, first: owners are decided at the listed positions
  Checkpoint c;
  save(c);
  restoreResized(dd_->migrate(c));
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::refreshGhosts() {
  const auto& send = dd_->sendRows();
  const auto& recv = dd_->recvRows();
  auto hx = Kokkos::create_mirror_view(p_.x);
  auto hv = Kokkos::create_mirror_view(p_.v);
  auto hw = Kokkos::create_mirror_view(p_.w);
  Kokkos::deep_copy(hx, p_.x);
  Kokkos::deep_copy(hv, p_.v);
  Kokkos::deep_copy(hw, p_.w);
  constexpr size_t rec = 3 * sizeof(double) + 6 * sizeof(real);
  std::vector<Bytes> out(send.size());
  for (size_t r = 0; r < send.size(); ++r) {
    out[r].resize(send[r].size() * rec);
    std::uint8_t* b = out[r].data();
    for (const std::int64_t i : send[r]) {
      for (int k = 0; k < 3; ++k, b += sizeof(double)) std::memcpy(b, &hx(i, k), sizeof(double));
      for (int k = 0; k < 3; ++k, b += sizeof(real)) std::memcpy(b, &hv(i, k), sizeof(real));
      for (int k = 0; k < 3; ++k, b += sizeof(real)) std::memcpy(b, &hw(i, k), sizeof(real));
    }
  }
  const std::vector<Bytes> in = dd_->comm().exchange(out);
  for (size_t r = 0; r < recv.size(); ++r) {
    if (in[r].size() != recv[r].size() * rec)
      throw std::logic_error("Simulation: rank " + std::to_string(r) + " sent " + std::to_string(in[r].size() / rec) +
                             " ghosts, this rank expects " + std::to_string(recv[r].size()));
    const std::uint8_t* b = in[r].data();
    for (const std::int64_t i : recv[r]) {
      for (int k = 0; k < 3; ++k, b += sizeof(double)) std::memcpy(&hx(i, k), b, sizeof(double));
      for (int k = 0; k < 3; ++k, b += sizeof(real)) std::memcpy(&hv(i, k), b, sizeof(real));
      for (int k = 0; k < 3; ++k, b += sizeof(real)) std::memcpy(&hw(i, k), b, sizeof(real));
    }
  }
  Kokkos::deep_copy(p_.x, hx);
  Kokkos::deep_copy(p_.v, hv);
  Kokkos::deep_copy(p_.w, hw);
}

template <class Exec, class ModelT>
index_t Simulation<Exec, ModelT>::ownSlots() const {
  if (!dd_) return cl_.n_slots;
  // rows are by first particle and the owned particles are stored first
  const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(cl_.offsets, dd_->owned()));
  return index_t(off());
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::gatherRows(std::vector<real>& rows, std::vector<std::int64_t>& ids) const {
  Bytes mine(sizeof(std::uint64_t) + ids.size() * sizeof(std::int64_t) + rows.size() * sizeof(real));
  const std::uint64_t n = ids.size();
  std::memcpy(mine.data(), &n, sizeof n);
  std::memcpy(mine.data() + sizeof n, ids.data(), ids.size() * sizeof(std::int64_t));
  if (!rows.empty()) std::memcpy(mine.data() + sizeof n + ids.size() * sizeof(std::int64_t), rows.data(), rows.size() * sizeof(real));
  const size_t w = ids.empty() ? 0 : rows.size() / ids.size();
  const std::vector<Bytes> all = dd_->comm().allGather(mine);
  rows.clear();
  ids.clear();
  for (const Bytes& b : all) {
    std::uint64_t m = 0;
    std::memcpy(&m, b.data(), sizeof m);
    const size_t rb = (b.size() - sizeof m - m * sizeof(std::int64_t)) / sizeof(real);
    const size_t at = ids.size();
    ids.resize(at + m);
    std::memcpy(ids.data() + at, b.data() + sizeof m, m * sizeof(std::int64_t));
    const size_t r0 = rows.size();
    rows.resize(r0 + rb);
    if (rb) std::memcpy(rows.data() + r0, b.data() + sizeof m + m * sizeof(std::int64_t), rb * sizeof(real));
  }
  if (w > 0 && rows.size() != ids.size() * w) throw std::logic_error("Simulation::gatherRows: ranks disagree on the row width");
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::saveWhole(Checkpoint& c) const {
  if (!dd_) return save(c);
  Checkpoint local;
  save(local);
  c = dd_->gatherWhole(local, /*slots=*/true);
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::wholeParticles(Particles<mem>& out, View<real*>& film) const {
  if (!dd_) {
    out = p_;
    film = liquid_.film();
    return;
  }
  Checkpoint local;
  save(local);
  const Checkpoint c = dd_->gatherWhole(local, /*slots=*/false);
  const index_t n = index_t(c.i64.at("particles/id").size());
  out.allocate(n);
  auto load = [&](const auto& section, const char* k, const auto& v) {
    auto h = Kokkos::create_mirror_view(v);
    const auto& src = section.at(k);
    using T = typename decltype(h)::value_type;
    for (size_t q = 0; q < h.span(); ++q) h.data()[q] = T(src.at(q));
    Kokkos::deep_copy(v, h);
  };
  load(c.f64, "particles/x", out.x); load(c.f64, "particles/v", out.v); load(c.f64, "particles/w", out.w);
  load(c.f64, "particles/f", out.f); load(c.f64, "particles/t", out.t); load(c.f64, "particles/radius", out.radius);
  load(c.f64, "particles/mass", out.mass); load(c.f64, "particles/inertia", out.inertia);
  load(c.i64, "particles/species", out.species); load(c.i64, "particles/id", out.gid);
  film = View<real*>();
}

}  // namespace dem

// Simulation::save and Simulation::restore: everything that decides the future of a run, bit for
// bit (src/checkpoint.hpp says what and why). Included by src/simulation.hpp.
#pragma once
#include <algorithm>
#include <cstddef>

#include "simulation.hpp"

namespace dem {

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::save(Checkpoint& c) const {
  Kokkos::fence();
  c.model = modelName();
  c.time = time_;
  c.step = step_;
  c.rebuilds = rebuilds_;
  c.builds = det_.builds;
  auto f64 = [&](const std::string& k, const auto& v) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    std::vector<double>& out = c.f64[k];
    out.resize(h.span());
    for (size_t q = 0; q < h.span(); ++q) out[q] = double(h.data()[q]);
  };
  auto i64 = [&](const std::string& k, const auto& v, size_t n) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    std::vector<std::int64_t>& out = c.i64[k];
    out.resize(n);
    for (size_t q = 0; q < n; ++q) out[q] = std::int64_t(h.data()[q]);
  };
  auto raw = [&](const std::string& k, const auto& v) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    const auto* b = reinterpret_cast<const std::uint8_t*>(h.data());
    c.bytes[k].assign(b, b + h.span() * sizeof(typename decltype(h)::value_type));
  };
  f64("particles/x", p_.x); f64("particles/v", p_.v); f64("particles/w", p_.w);
  f64("particles/f", p_.f); f64("particles/t", p_.t); f64("particles/radius", p_.radius);
  f64("particles/mass", p_.mass); f64("particles/inertia", p_.inertia);
  i64("particles/species", p_.species, size_t(p_.n)); i64("particles/id", p_.gid, size_t(p_.n));
  i64("contacts/offsets", cl_.offsets, size_t(p_.n) + 1);
  i64("contacts/first", cl_.first, size_t(cl_.n_slots));
  i64("contacts/second", cl_.second, size_t(cl_.n_slots));
  i64("contacts/tr_offsets", cl_.tr_offsets, size_t(p_.n) + 1);
  i64("contacts/tr_slots", cl_.tr_slots, size_t(cl_.n_slots));
  // decomposed: the detector keys a rank's particles by index (keyByIndex); storage has not moved
  // since the build, so the build's ids are the particles'
  i64("contacts/build_id", dd_ ? p_.gid : det_.gid(), size_t(p_.n));
  f64("contacts/x_ref", det_.xRef());
  if constexpr (Model::has_history) {
    // The file keeps one History struct after another (the layout of "history/walls"), so a
    // checkpoint does not depend on how the engine stores the columns in memory.
    auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hist_.w);
    const HistoryStore<History, Kokkos::HostSpace> host(hw);
    std::vector<std::uint8_t>& out = c.bytes["history/pairs"];
    out.resize(size_t(cl_.n_slots) * sizeof(History));
    for (index_t q = 0; q < cl_.n_slots; ++q) {
      const History h = host.load(q);
      std::memcpy(out.data() + size_t(q) * sizeof(History), static_cast<const void*>(&h), sizeof(History));
    }
    raw("history/walls", wall_hist_);
  }
  coh_h_.save(c, cl_.n_slots);
  roll_h_.save(c, cl_.n_slots);
  liquid_.save(c);
  if (has_bodies_) c.f64["bodies/lid"] = lid_.pack();
  const auto* wb = reinterpret_cast<const std::uint8_t*>(&walls_);
  std::vector<std::uint8_t>& w = c.bytes["walls"];
  w.assign(wb, wb + sizeof(WallSet));
  // The padding bytes hold whatever the memory held: zeroed, so that two checkpoints of one run
  // are the same bytes (a decomposed run's walls were copied through other processes' memory).
  const auto zero = [&](size_t from, size_t to) { std::fill(w.begin() + std::ptrdiff_t(from), w.begin() + std::ptrdiff_t(to), 0); };
  zero(offsetof(WallSet, n_planes) + sizeof(int), offsetof(WallSet, planes));
  zero(offsetof(WallSet, has_drum) + sizeof(bool), offsetof(WallSet, drum));
  zero(offsetof(WallSet, drum) + offsetof(DrumWall, omega) + sizeof(real), offsetof(WallSet, drum) + sizeof(DrumWall));
  static_assert(sizeof(PlaneWall) == 3 * sizeof(double) + 6 * sizeof(real),
                "PlaneWall has padding: zero it here");
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::restore(const Checkpoint& c) {
  if (c.model != modelName())
    throw std::runtime_error("checkpoint was written by model " + c.model + ", this run uses " + modelName());
  const auto need = [&](const auto& m, const std::string& k) -> const auto& {
    const auto it = m.find(k);
    if (it == m.end()) throw std::runtime_error("checkpoint lacks " + k);
    return it->second;
  };
  const index_t n = index_t(need(c.i64, "particles/id").size());
  if (n != p_.n)
    throw std::runtime_error("checkpoint has " + std::to_string(n) + " particles, the scene makes " + std::to_string(p_.n));
  auto f64 = [&](const std::string& k, const auto& v) {
    const auto& src = need(c.f64, k);
    auto h = Kokkos::create_mirror_view(v);
    if (src.size() != h.span()) throw std::runtime_error("checkpoint " + k + " has the wrong size");
    using T = typename decltype(h)::value_type;
    for (size_t q = 0; q < h.span(); ++q) h.data()[q] = T(src[q]);
    Kokkos::deep_copy(v, h);
  };
  auto i64 = [&](const std::string& k, const auto& v) {
    const auto& src = need(c.i64, k);
    auto h = Kokkos::create_mirror_view(v);
    using T = typename decltype(h)::value_type;
    for (size_t q = 0; q < src.size() && q < h.span(); ++q) h.data()[q] = T(src[q]);
    Kokkos::deep_copy(v, h);
  };
  auto idx = [&](const std::string& k) {
    const auto& src = need(c.i64, k);
    return std::vector<index_t>(src.begin(), src.end());
  };
  f64("particles/x", p_.x); f64("particles/v", p_.v); f64("particles/w", p_.w);
  f64("particles/f", p_.f); f64("particles/t", p_.t); f64("particles/radius", p_.radius);
  f64("particles/mass", p_.mass); f64("particles/inertia", p_.inertia);
  i64("particles/species", p_.species); i64("particles/id", p_.gid);
  View<gid_t*> bgid("dem::Checkpoint::build_id", n);
  View<double* [3]> xref("dem::Checkpoint::x_ref", n);
  i64("contacts/build_id", bgid);
  f64("contacts/x_ref", xref);
  det_.restore(n, idx("contacts/offsets"), idx("contacts/first"), idx("contacts/second"),
               idx("contacts/tr_offsets"), idx("contacts/tr_slots"), bgid, xref, long(c.builds));
  cl_ = det_.list();
  if constexpr (Model::has_history) {
    const auto layoutError = [](const std::string& k) {
      return std::runtime_error("checkpoint " + k + " does not match this build's history layout");
    };
    {
      const auto& src = need(c.bytes, "history/pairs");
      if (src.size() != size_t(cl_.n_slots) * sizeof(History)) throw layoutError("history/pairs");
      hist_ = HistoryStore<History, mem>("dem::History::pairs", cl_.n_slots);
      auto hw = Kokkos::create_mirror_view(hist_.w);
      const HistoryStore<History, Kokkos::HostSpace> host(hw);
      for (index_t q = 0; q < cl_.n_slots; ++q) {
        History h;
        std::memcpy(static_cast<void*>(&h), src.data() + size_t(q) * sizeof(History), sizeof(History));
        host.store(q, h);
      }
      Kokkos::deep_copy(hist_.w, hw);
    }
    {
      const auto& src = need(c.bytes, "history/walls");
      wall_hist_ = View<History**>("dem::History::walls", n, walls_.count());
      auto h = Kokkos::create_mirror_view(wall_hist_);
      if (src.size() != h.span() * sizeof(History)) throw layoutError("history/walls");
      if (!src.empty()) std::memcpy(static_cast<void*>(h.data()), src.data(), src.size());  // none: no walls
      Kokkos::deep_copy(wall_hist_, h);
    }
  }
  coh_h_.restore(c, cl_.n_slots, n, walls_.count());
  roll_h_.restore(c, cl_.n_slots, n, walls_.count());
  liquid_.restore(c, n);
  const auto& wb = need(c.bytes, "walls");
  if (wb.size() != sizeof(WallSet)) throw std::runtime_error("checkpoint walls do not match this build");
  std::memcpy(static_cast<void*>(&walls_), wb.data(), sizeof(WallSet));
  wallHistoriesUnknown(n);
  if (has_bodies_) {
    lid_.unpack(need(c.f64, "bodies/lid"));
  }
  time_ = c.time;
  step_ = long(c.step);
  rebuilds_ = long(c.rebuilds);
  loads_step_ = -1;  // the checkpoint's forces were not recorded
  Kokkos::fence();
}

}  // namespace dem

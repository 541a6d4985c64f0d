// Conserved liquid, host side: the per-particle films of a run whose capillary effect conserves
// liquid (capillary.liquid = "conserved"; docs/liquid.md), permuted with the particles, saved in
// checkpoints ("liquid/film"), exchanged with the bridges after every force pass
// (kernels/liquid.hpp) and summed for the reports. Off (the default): nothing is allocated and
// every call is a no-op.
#pragma once
#include <Kokkos_Core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "dem/cohesion_set.hpp"
#include "effect_history.hpp"
#include "kernels/liquid.hpp"
#include "kernels/reorder.hpp"

namespace dem {

/// Liquid totals [m^3]: on the films, in pair bridges, in wall bridges, and the bridge counts.
struct LiquidTotals {
  double film = 0, pair_bridges = 0, wall_bridges = 0;
  long n_pair_bridges = 0, n_wall_bridges = 0;
  double total() const { return film + pair_bridges + wall_bridges; }
};

/// The totals, summed on the host in the particles' and slots' order.
template <class Mem, class H>
LiquidTotals liquidTotals(const Kokkos::View<real*, Mem>& film, const HistoryStore<H, Mem>& pairs,
                          const Kokkos::View<H**, Mem>& walls, index_t n_slots) {
  LiquidTotals t;
  Kokkos::fence();
  const auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), film);
  for (size_t i = 0; i < f.extent(0); ++i) t.film += double(f(i));
  const auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs.w);
  const HistoryStore<H, Kokkos::HostSpace> host(hw);
  for (index_t s = 0; s < n_slots; ++s) {
    H h = host.load(s);
    if (h.first().formed == real(1)) {
      t.pair_bridges += double(h.first().volume);
      ++t.n_pair_bridges;
    }
  }
  const auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), walls);
  for (size_t i = 0; i < w.extent(0); ++i)
    for (size_t k = 0; k < w.extent(1); ++k) {
      H h = w(i, k);
      if (h.first().formed == real(1)) {
        t.wall_bridges += double(h.first().volume);
        ++t.n_wall_bridges;
      }
    }
  return t;
}

template <class Exec>
class LiquidFilms {
 public:
  using mem = typename Exec::memory_space;
  using H = typename CohesionSet::History;

  /// On when the set's capillary effect conserves liquid; `film` is the initial film volume of
  /// each particle [m^3] (InitialState::liquid), required then.
  void init(const CohesionSet& set, const std::vector<double>& film, index_t n) {
    on_ = set.conservesLiquid();
    if (!on_) return;
    if (film.size() != size_t(n))
      throw std::logic_error("Simulation: conserved liquid needs InitialState::liquid, one film volume per particle");
    law_ = set.capillary();
    lv_.film = Kokkos::View<real*, mem>("dem::Liquid::film", n);
    auto h = Kokkos::create_mirror_view(lv_.film);
    for (index_t i = 0; i < n; ++i) {
      if (!(film[size_t(i)] >= 0)) throw std::invalid_argument("Simulation: a film volume is negative or NaN");
      h(i) = real(film[size_t(i)]);
    }
    Kokkos::deep_copy(lv_.film, h);
  }
  bool on() const { return on_; }
  /// Free liquid per particle [m^3], in the particles' current order (empty when off).
  const Kokkos::View<real*, mem>& film() const { return lv_.film; }

  void reordered(const Kokkos::View<index_t*, mem>& perm, index_t n) {
    if (on_) permuteRows<Exec>(lv_.film, perm, n, scratch_);
  }

  /// After a force pass: the bridges' events settled against the films.
  void exchange(const Particles<mem>& p, const ContactList<mem>& cl, const EffectHistory<Exec, H>& hist) {
    if (!on_) return;
    if (lv_.offer.extent(0) < size_t(cl.n_slots))
      lv_.offer = Kokkos::View<real* [2], mem>("dem::Liquid::offer", cl.n_slots + cl.n_slots / 4 + 16);
    if constexpr (CohesionSet::kHasCapillary) exchangeLiquid<Exec>(p, cl, hist.pairs(), hist.walls(), law_, lv_);
  }

  /// Where the liquid is now (host sums in the particles' and slots' order).
  LiquidTotals totals(const ContactList<mem>& cl, const EffectHistory<Exec, H>& hist) const {
    if constexpr (CohesionSet::kHasCapillary) {
      if (on_) return liquidTotals(lv_.film, hist.pairs(), hist.walls(), cl.n_slots);
    }
    return LiquidTotals{};
  }

  void save(Checkpoint& c) const {
    if (!on_) return;
    const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), lv_.film);
    std::vector<double>& out = c.f64["liquid/film"];
    out.resize(h.extent(0));
    for (size_t i = 0; i < h.extent(0); ++i) out[i] = double(h(i));
  }
  void restore(const Checkpoint& c, index_t n) {
    if (!on_) return;
    const auto it = c.f64.find("liquid/film");
    if (it == c.f64.end()) throw std::runtime_error("checkpoint lacks liquid/film (written without conserved liquid)");
    if (it->second.size() != size_t(n)) throw std::runtime_error("checkpoint liquid/film has the wrong size");
    lv_.film = Kokkos::View<real*, mem>("dem::Liquid::film", n);
    auto h = Kokkos::create_mirror_view(lv_.film);
    for (index_t i = 0; i < n; ++i) h(i) = real(it->second[size_t(i)]);
    Kokkos::deep_copy(lv_.film, h);
  }

 private:
  bool on_ = false;
  CapillaryBridge law_{};
  LiquidViews<mem> lv_;
  Kokkos::View<real*, mem> scratch_;
};

}  // namespace dem

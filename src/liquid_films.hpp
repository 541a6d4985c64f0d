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

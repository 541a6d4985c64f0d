// Conserved liquid: the exchange between the particles' films and the liquid bridges, after each
// force pass (docs/liquid.md; opt-in: capillary.liquid = "conserved"). The capillary law
// (include/dem/laws/capillary.hpp) reads a bridge's volume and marks the events: a touching wet
// pair without a bridge is kPending, a bridge that ruptured is kRuptured with its volume kept.
// Here, in three passes with no atomics (each value has one writer, sums run in the fixed slot
// order of the gather), so the result is bitwise the same on every backend and thread count:
//   1. per particle: take back half of each ruptured bridge's volume (all of it from a wall
//      bridge); share the film equally among the particle's pending pairs: each is offered
//      min(film / pending, V_0/2) (a wall bridge: min(film / pending, V_0), formed at once);
//   2. per slot: a pending pair whose two offers are both > 0 and add up to at least
//      phi_min V_0 forms a bridge of that volume; otherwise the offers are withdrawn;
//   3. per particle: the film gives what its accepted offers took.
// Liquid is conserved to rounding: film + bridges changes only by the order of the sums.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/cohesion_set.hpp"
#include "dem/contact_list.hpp"
#include "dem/history_store.hpp"
#include "dem/particles.hpp"

namespace dem {

template <class Mem>
struct LiquidViews {
  Kokkos::View<real*, Mem> film;      ///< free liquid on each particle [m^3]
  Kokkos::View<real* [2], Mem> offer;  ///< per slot: what first (0) and second (1) give a forming bridge [m^3]
};

/// H: the joined cohesion history (CohesionSet::History), whose first part is the bridge's.
template <class Exec, class H>
void exchangeLiquid(const Particles<typename Exec::memory_space>& p,
                    const ContactList<typename Exec::memory_space>& cl,
                    const HistoryStore<H, typename Exec::memory_space>& pairs,
                    const Kokkos::View<H**, typename Exec::memory_space>& walls,
                    const CapillaryBridge& law, const LiquidViews<typename Exec::memory_space>& lv) {
  constexpr real kPending = CapillaryBridge::kPending, kRuptured = CapillaryBridge::kRuptured;
  const auto off = cl.offsets, troff = cl.tr_offsets, trs = cl.tr_slots;
  const auto first = cl.first, second = cl.second;
  const auto radius = p.radius;
  const auto film = lv.film;
  const auto offer = lv.offer;
  const auto hp = pairs;
  const auto hw = walls;
  const int nw = int(walls.extent(1));
  const CapillaryBridge cap = law;
  const real phi_min = law.phi_min;
  Kokkos::parallel_for(
      "dem::Liquid::returnAndOffer", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        real free = film(i);
        int pending = 0;
        auto visit = [&](index_t s) {
          H h = hp.load(s);
          const real f = h.first().formed;
          if (f == kRuptured) free += real(0.5) * h.first().volume;
          else if (f == kPending) ++pending;
        };
        for (index_t s = off(i); s < off(i + 1); ++s) visit(s);
        for (index_t k = troff(i); k < troff(i + 1); ++k) visit(trs(k));
        for (int k = 0; k < nw; ++k) {
          H h = hw(i, k);
          if (h.first().formed == kRuptured) {
            free += h.first().volume;
            hw(i, k) = H{};
          } else if (h.first().formed == kPending) {
            ++pending;
          }
        }
        const real share = pending > 0 && free > real(0) ? free / real(pending) : real(0);
        auto give = [&](index_t s, int side) {
          H h = hp.load(s);
          const real half = real(0.5) * cap.targetVolume(radius(first(s)), radius(second(s)));
          offer(s, side) = h.first().formed == kPending ? (share < half ? share : half) : real(0);
        };
        for (index_t s = off(i); s < off(i + 1); ++s) give(s, 0);
        for (index_t k = troff(i); k < troff(i + 1); ++k) give(trs(k), 1);
        for (int k = 0; k < nw; ++k) {
          H h = hw(i, k);
          if (h.first().formed != kPending) continue;
          const real v0 = cap.targetVolume(radius(i), real(0));
          const real o = share < v0 ? share : v0;
          if (o > real(0) && o >= phi_min * v0) {  // pending only at a wet wall (the law's rule)
            h.first().formed = real(1);
            h.first().volume = o;
            hw(i, k) = h;
            free -= o;
          }
        }
        film(i) = free;
      });
  Kokkos::parallel_for(
      "dem::Liquid::form", Kokkos::RangePolicy<Exec>(0, cl.n_slots), KOKKOS_LAMBDA(const index_t s) {
        H h = hp.load(s);
        const real f = h.first().formed;
        if (f == kRuptured) {
          hp.store(s, H{});
        } else if (f == kPending) {
          const real a = offer(s, 0), b = offer(s, 1), v = a + b;
          if (a > real(0) && b > real(0) && v >= phi_min * cap.targetVolume(radius(first(s)), radius(second(s)))) {
            h.first().formed = real(1);
            h.first().volume = v;
            hp.store(s, h);
          } else {
            offer(s, 0) = real(0);
            offer(s, 1) = real(0);
          }
        }
      });
  Kokkos::parallel_for(
      "dem::Liquid::take", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        real free = film(i);
        for (index_t s = off(i); s < off(i + 1); ++s) free -= offer(s, 0);
        for (index_t k = troff(i); k < troff(i + 1); ++k) free -= offer(trs(k), 1);
        film(i) = free;
      });
}

}  // namespace dem

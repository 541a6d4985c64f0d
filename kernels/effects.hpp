// The runtime effects of the force passes: the cohesive effects a scene names
// (include/dem/cohesion_set.hpp) and its rolling resistance (include/dem/rolling_set.hpp), each
// with its per-slot and per-(particle, wall) history. The pair pass calls them per slot after the
// (normal, tangential) model, the gather per wall contact; a scene that names none launches none
// of this code (one test per chunk or per wall contact). No physics here: the laws are in
// include/dem/laws/.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/cohesion_set.hpp"
#include "dem/history_store.hpp"
#include "dem/materials.hpp"
#include "dem/rolling_set.hpp"
#include "kernels/pair_geometry.hpp"

namespace dem {

template <class Mem>
struct EffectPasses {
  using CohHistory = typename CohesionSet::History;
  using RollHistory = typename RollingSet::History;
  CohesionSet cohesion;
  HistoryStore<CohHistory, Mem> coh_pairs;  ///< allocated when a named effect keeps a history
  Kokkos::View<CohHistory**, Mem> coh_walls;
  RollingSet rolling;
  HistoryStore<RollHistory, Mem> roll_pairs;  ///< allocated when the rolling law keeps a history
  Kokkos::View<RollHistory**, Mem> roll_walls;

  /// The named cohesive effects on particle i at wall k (updates their wall history).
  KOKKOS_FORCEINLINE_FUNCTION ContactForce wallCohesion(index_t i, int k, const PairInfo& pair,
                                                        const ContactState& c) const {
    const bool keep = cohesion.keepsHistory();
    CohHistory h{};
    if (keep) h = coh_walls(i, k);
    const ContactForce g = cohesion.force(pair, c, h);
    if (keep) coh_walls(i, k) = h;
    return g;
  }
  /// The rolling torque on particle i (species si, radius r, mass m, inertia I) at wall k (table
  /// row sw), whose normal law gave Fn; w_rel = w_i less the wall's angular velocity.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 wallRolling(index_t i, int k, int si, int sw, const ContactState& c, real Fn,
                                               real E_star, Vec3 w_rel, real r, real m, real I) const {
    const bool keep = rolling.keepsHistory();
    if (!(c.overlap > real(0))) {  // no contact: no rolling resistance, the spring is released
      if (keep) roll_walls(i, k) = RollHistory{};
      return zero3();
    }
    RollHistory h{};
    if (keep) h = roll_walls(i, k);
    const RollingState s =
        rollingState(c, Fn, E_star, w_rel, r, real(0), detail::contactPointInertia(I, m, r), real(0));
    const Vec3 M = rolling.torque(si, sw, s, h);
    if (keep) roll_walls(i, k) = h;
    return M;
  }
};

/// Adds the runtime effects of slot s to its outputs, from one evaluation of the pair's state:
/// first the rolling couple (M on i, -M on j; it reads the normal law's force back from the slot,
/// its normal component before any cohesive force), then the named cohesive effects (a slot with
/// no cohesive force is left untouched, bit for bit).
template <class P, class MT, class Mem, class IV, class FV>
KOKKOS_FORCEINLINE_FUNCTION void pairSlotEffects(const P& pt, const Domain& dom, const MT& mt,
                                                 const EffectPasses<Mem>& fx, bool rolling, bool cohesive, real dt,
                                                 const IV& first, const IV& second, const FV& of, const FV& oti,
                                                 const FV& otj, index_t s) {
  const index_t i = first(s), j = second(s);
  const int si = pt.species(i), sj = pt.species(j);
  const real ri = pt.radius(i), rj = pt.radius(j);
  const double xi[3] = {pt.x(i, 0), pt.x(i, 1), pt.x(i, 2)};
  const double xj[3] = {pt.x(j, 0), pt.x(j, 1), pt.x(j, 2)};
  const Vec3 d = dom.separation(xi, xj);
  // A slot out of contact and beyond every named effect's range (with a margin for rounding) gets
  // nothing from them, and their history is the default one (a bridge has ruptured): the cohesion
  // contract (include/dem/law_contract.hpp, tested in tests/test_model_space.cpp). Its state is
  // then not built (most listed slots of a wet bed: the list's skin is wider than the bridges).
  const real overlap = ri + rj - norm(d);
  const bool touching = overlap > real(0);
  const bool in_range =
      cohesive && (touching || !(-overlap > fx.cohesion.range(PairInfo{si, sj, ri, rj}) * real(1.000001)));
  const bool liquid = fx.cohesion.conservesLiquid();
  if (!in_range && !(rolling && touching)) {
    if (cohesive && fx.cohesion.keepsHistory())
      fx.coh_pairs.store(s, liquid ? fx.cohesion.released(fx.coh_pairs.load(s)) : typename CohesionSet::History{});
    if (rolling && fx.rolling.keepsHistory()) fx.roll_pairs.store(s, typename RollingSet::History{});
    return;
  }
  real ai, aj;
  const ContactState c = contactFromSeparation(pt, d, i, j, dt, ai, aj);
  if (rolling && c.overlap > real(0)) {  // rolling resistance needs contact (Fn > 0)
    const real Fn = -dot(load3(of, s), c.n);
    const bool keep = fx.rolling.keepsHistory();
    typename RollingSet::History h{};
    if (keep) h = fx.roll_pairs.load(s);
    const RollingState st = rollingState(c, Fn, mt(si, sj).E_star, load3(pt.w, i) - load3(pt.w, j), ri, rj,
                                         detail::contactPointInertia(pt.inertia(i), pt.mass(i), ri),
                                         detail::contactPointInertia(pt.inertia(j), pt.mass(j), rj));
    const Vec3 M = fx.rolling.torque(si, sj, st, h);
    if (keep) fx.roll_pairs.store(s, h);
    store3(oti, s, load3(oti, s) + M);
    store3(otj, s, load3(otj, s) - M);
  } else if (rolling && fx.rolling.keepsHistory()) {
    fx.roll_pairs.store(s, typename RollingSet::History{});  // contact lost: the spring is released
  }
  if (!in_range) {
    if (cohesive && fx.cohesion.keepsHistory())
      fx.coh_pairs.store(s, liquid ? fx.cohesion.released(fx.coh_pairs.load(s)) : typename CohesionSet::History{});
    return;
  }
  const bool keep = fx.cohesion.keepsHistory();
  typename CohesionSet::History hs{};
  if (keep) hs = fx.coh_pairs.load(s);
  const ContactForce g = fx.cohesion.force(PairInfo{si, sj, ri, rj}, c, hs);
  if (keep) fx.coh_pairs.store(s, hs);
  if (g.Fn == real(0) && g.Ft.x == real(0) && g.Ft.y == real(0) && g.Ft.z == real(0)) return;
  const Vec3 nxG = cross(c.n, g.Ft);
  store3(of, s, load3(of, s) + (g.Ft - g.Fn * c.n));
  store3(oti, s, load3(oti, s) + ai * nxG);
  store3(otj, s, load3(otj, s) + aj * nxG);
}

}  // namespace dem

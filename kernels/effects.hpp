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

#if !defined(DEM_DRY_ONLY)
/// Whether the chunks of a pair pass may take capillaryChunkFast(): the capillary bridge is the one
/// named effect, with the fixed volume, and no rolling resistance (a uniform test per launch).
template <class Mem>
inline bool capillaryAlone(const EffectPasses<Mem>& fx) {
  return fx.cohesion.mask == CohesionSet::bit<CapillaryBridge>() && !fx.cohesion.conservesLiquid() &&
         !fx.rolling.any() && fx.cohesion.capillary().n_nodes >= 2;
}

/// What capillaryChunkFast() keeps of a slot between its loops.
struct CapillarySlot {
  CapillaryBridge::FastBridge fb;
  real failed;  ///< the branch-free periodic image gave up (FastStatus)
  Vec3 n;
  real ai, aj;
};

/// The first half of slot s (capillaryChunkFast): the pair's state, the law's fastBegin() and the
/// slot's new history (the old one where the image gave up: the slot goes through pairSlotEffects()).
template <class P, class HS>
KOKKOS_FORCEINLINE_FUNCTION CapillarySlot capillarySlotBegin(const P& pt, const PairImage& img, const CapillaryBridge& cap,
                                                             const HS& hist, real dt, index_t i, index_t j, index_t s) {
  FastStatus st;
  CapillarySlot out;
  const ContactState c = pairStateFast(pt, img, i, j, dt, out.ai, out.aj, st);
  // The capillary history is the first part of the effects' joined history (CohesionSet), so its
  // words are the store's first two (read as words: the vectoriser rejects the struct's accessors).
  static_assert(sizeof(CapillaryBridge::History) == 2 * sizeof(real) && HS::words >= 2, "capillary history layout");
  const real formed0 = hist.w(s, 0), volume0 = hist.w(s, 1);
  CapillaryBridge::History hc{formed0, volume0};
  out.fb = cap.fastBegin(pt.species(i), pt.species(j), c, hc);
  hist.w(s, 0) = st.ok() ? hc.formed : formed0;
  hist.w(s, 1) = st.ok() ? hc.volume : volume0;
  out.fb.alive = st.ok() ? out.fb.alive : real(0);
  out.failed = st.failed;
  out.n = c.n;
  return out;
}

/// The second half of slot s: the law's fastEnd() and pairSlotEffects()'s write of the slot (a
/// slot with no cohesive force is left untouched).
template <class FV>
KOKKOS_FORCEINLINE_FUNCTION void capillarySlotEnd(const CapillaryBridge& cap, real log_arg, real ell, real alive, int row,
                                                  real nx, real ny, real nz, real ai, real aj, real log_of_arg,
                                                  const FV& of, const FV& oti, const FV& otj, index_t s) {
  CapillarySlot cs;
  cs.fb = {log_arg, ell, alive, row};
  cs.n = {nx, ny, nz};
  cs.ai = ai;
  cs.aj = aj;
  const real Fn = cap.fastEnd(cs.fb, log_of_arg);
  const bool add = !(Fn == real(0));
  const Vec3 Ft = zero3();
  const Vec3 nxG = cross(cs.n, Ft);
  const Vec3 f0 = load3(of, s), ti0 = load3(oti, s), tj0 = load3(otj, s);
  const Vec3 f1 = f0 + (Ft - Fn * cs.n), ti1 = ti0 + cs.ai * nxG, tj1 = tj0 + cs.aj * nxG;
  store3(of, s, {add ? f1.x : f0.x, add ? f1.y : f0.y, add ? f1.z : f0.z});
  store3(oti, s, {add ? ti1.x : ti0.x, add ? ti1.y : ti0.y, add ? ti1.z : ti0.z});
  store3(otj, s, {add ? tj1.x : tj0.x, add ? tj1.y : tj0.y, add ? tj1.z : tj0.z});
}

/// pairSlotEffects() for the slots [b, e) of a chunk when capillaryAlone(fx), bit for bit: the
/// law's branch-free halves (CapillaryBridge::fastBegin, fastEnd) in two `omp simd` loops, and
/// between them a scalar loop of the logarithms, the one step no vector instruction does as the
/// scalar code does. A slot whose periodic image the branch-free form gave up on (PairImage) goes
/// through pairSlotEffects(), after the others. Most listed slots of a wet bed hold a bridge,
/// so the fast form evaluates every slot instead of testing which to skip.
template <class P, class MT, class Mem, class IV, class FV>
KOKKOS_FORCEINLINE_FUNCTION void capillaryChunkFast(const P& pt, const PairImage& img, const Domain& dom, const MT& mt,
                                                    const EffectPasses<Mem>& fx, real dt, const IV& first,
                                                    const IV& second, const FV& of, const FV& oti, const FV& otj,
                                                    index_t b, index_t e) {
  const CapillaryBridge cap = fx.cohesion.parts.template get<CapillaryBridge>();
  const auto hist = fx.coh_pairs;
  const real dt_l = dt;
  const PairImage img_l = img;
  // One array per member (arrays of structs do not vectorise).
  real arg[pair_chunk], ell[pair_chunk], alive[pair_chunk], failed[pair_chunk];
  real nx[pair_chunk], ny[pair_chunk], nz[pair_chunk], ai[pair_chunk], aj[pair_chunk];
  int row[pair_chunk];
  DEM_SIMD
  for (index_t s = b; s < e; ++s) {
    const index_t k = s - b;
    const CapillarySlot c = capillarySlotBegin(pt, img_l, cap, hist, dt_l, first(s), second(s), s);
    arg[k] = c.fb.log_arg;
    ell[k] = c.fb.ell;
    alive[k] = c.fb.alive;
    row[k] = c.fb.r;
    failed[k] = c.failed;
    nx[k] = c.n.x;
    ny[k] = c.n.y;
    nz[k] = c.n.z;
    ai[k] = c.ai;
    aj[k] = c.aj;
  }
  real lg[pair_chunk];
  for (index_t k = 0; k < e - b; ++k) lg[k] = alive[k] != real(0) ? math::log(arg[k]) : real(0);
  DEM_SIMD
  for (index_t s = b; s < e; ++s) {
    const index_t k = s - b;
    capillarySlotEnd(cap, arg[k], ell[k], alive[k], row[k], nx[k], ny[k], nz[k], ai[k], aj[k], lg[k], of, oti, otj, s);
  }
  for (index_t s = b; s < e; ++s)
    if (failed[s - b] != real(0))
      pairSlotEffects(pt, dom, mt, fx, /*rolling=*/false, /*cohesive=*/true, dt, first, second, of, oti, otj, s);
}
#endif

}  // namespace dem

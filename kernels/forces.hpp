// The force passes. Pass 1 runs over contact slots and writes each slot's force on i and the
// torques on i and j, and the slot's new history; pass 2 (the gather) runs over particles and
// sums, in a fixed order, the particle's own slots, its transposed slots, its wall contacts and
// gravity, and on an ordinary step also applies the second kick and the per-particle guard
// (GatherTail). No atomics: results are bitwise identical for any backend and thread count.
// No physics here: the contact law comes from the Model (include/dem/model.hpp).
#pragma once
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <type_traits>

#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/history_store.hpp"
#include "dem/materials.hpp"
#include "dem/model.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "kernels/effects.hpp"
#include "kernels/guards.hpp"
#include "kernels/pair_geometry.hpp"

namespace dem {

template <class MemSpace>
struct SlotForces {
  Kokkos::View<real* [3], MemSpace> f;   ///< force on i
  Kokkos::View<real* [3], MemSpace> ti;  ///< torque on i
  Kokkos::View<real* [3], MemSpace> tj;  ///< torque on j
  void resize(index_t n_slots) {
    if (index_t(f.extent(0)) >= n_slots && f.extent(0) > 0) return;
    const index_t cap = n_slots + n_slots / 4 + 16;
    f = Kokkos::View<real* [3], MemSpace>("dem::SlotForces::f", cap);
    ti = Kokkos::View<real* [3], MemSpace>("dem::SlotForces::ti", cap);
    tj = Kokkos::View<real* [3], MemSpace>("dem::SlotForces::tj", cap);
  }
};

/// One slot of the pair pass through the laws' branch-free forms (Model::has_fast_path).
/// Writes the slot's forces and new history, or, where a law or the image gave up, leaves the
/// history untouched and returns a non-zero failure count (the caller re-evaluates the slot
/// with pairSlot()).
template <class P, class MT, class Model, class IV, class H, class FV>
KOKKOS_FORCEINLINE_FUNCTION real pairSlotFast(const P& pt, const PairImage& img, const MT& mt, const Model& model,
                                              real dt, const IV& first, const IV& second, const H& h,
                                              const FV& of, const FV& oti, const FV& otj, index_t s) {
  const index_t i = first(s), j = second(s);
  FastStatus st;
  real ai, aj;
  const ContactState c = pairStateFast(pt, img, i, j, dt, ai, aj, st);
  const typename Model::History h_old = h.load(s);
  typename Model::History hs = h_old;
  const ContactForce cf = model.evaluateFast(mt(pt.species(i), pt.species(j)), c, hs, st);
  if constexpr (Model::has_history) {
    // Word-wise select: the old history stays where the slot will be re-evaluated.
    constexpr int nw = int(sizeof(hs) / sizeof(real));
    real wn[nw], wo[nw];
    __builtin_memcpy(wn, static_cast<const void*>(&hs), sizeof(hs));
    __builtin_memcpy(wo, static_cast<const void*>(&h_old), sizeof(hs));
    for (int k = 0; k < nw; ++k) wn[k] = st.failed == real(0) ? wn[k] : wo[k];
    __builtin_memcpy(static_cast<void*>(&hs), wn, sizeof(hs));
    h.store(s, hs);
  }
  storeSlot(of, oti, otj, s, c.n, cf, ai, aj);
  return st.failed;
}

/// One slot of the pair pass through the reference laws.
template <class P, class MT, class Model, class IV, class H, class FV>
KOKKOS_FORCEINLINE_FUNCTION void pairSlot(const P& pt, const Domain& dom, const MT& mt, const Model& model, real dt,
                                          const IV& first, const IV& second, const H& h, const FV& of,
                                          const FV& oti, const FV& otj, index_t s) {
  const index_t i = first(s), j = second(s);
  real ai, aj;
  const ContactState c = pairState(pt, dom, i, j, dt, ai, aj);
  typename Model::History hs;
  if constexpr (Model::has_history) hs = h.load(s);
  const int si = pt.species(i), sj = pt.species(j);
  const ContactForce cf = model.evaluate(mt(si, sj), c, PairInfo{si, sj, pt.radius(i), pt.radius(j)}, hs);
  if constexpr (Model::has_history) h.store(s, hs);
  storeSlot(of, oti, otj, s, c.n, cf, ai, aj);
}

/// Which form of the laws the pair pass uses: Auto = the branch-free form where the model has one.
enum class PairPath { Auto, Reference };

/// Pass 1: per-slot forces and history update: the (normal, tangential) model, then the runtime
/// effects of `fx` (none by default): the rolling resistance, which reads the normal law's force,
/// then the named cohesive effects.
/// kEffects = false is the kernel of a scene without runtime effects: the code of the effects is
/// not in it at all (with it, the dry fast path lost ~3 % and the gather ~35 % to the bigger loop).
template <bool kEffects, class Exec, class Model, PairPath Path>
void pairForcesImpl(const Particles<typename Exec::memory_space>& p,
                    const ContactList<typename Exec::memory_space>& cl, const Domain& dom,
                    const MaterialTable<typename Exec::memory_space>& mat, const Model& model, real dt,
                    const HistoryStore<typename Model::History, typename Exec::memory_space>& hist,
                    const SlotForces<typename Exec::memory_space>& out,
                    const EffectPasses<typename Exec::memory_space>& fx) {
  static_assert(Model::is_dry, "pairForces: the cohesive effects come as a CohesionSet, not in the Model type");
  const auto first = cl.first;
  const auto second = cl.second;
  const auto pt = p;
  const auto mt = mat;
  const auto h = hist;
  const auto of = out.f, oti = out.ti, otj = out.tj;
  // Chunks of slots, each an `omp simd` loop: a plain RangePolicy lambda is not vectorised by
  // gcc 12 with Kokkos 3.4 (../shared/PERFORMANCE.md), a chunked inner loop is. The body is the
  // same per-slot code either way, so results do not depend on the chunking.
  const index_t n_slots = cl.n_slots;
  const index_t n_chunks = (n_slots + pair_chunk - 1) / pair_chunk;
  const PairImage image(dom);
  [[maybe_unused]] const bool cohesive = fx.cohesion.any(), rolling = fx.rolling.any();
  const auto eff = fx;
  // The capillary bridge alone (the wet shear cells): its branch-free form, per chunk.
  [[maybe_unused]] bool capillary_fast = false;
#if !defined(DEM_DRY_ONLY)
  if constexpr (kEffects && Path == PairPath::Auto) capillary_fast = capillaryAlone(fx);
#endif
  Kokkos::parallel_for(
      "dem::Forces::pairs", Kokkos::RangePolicy<Exec>(0, n_chunks), KOKKOS_LAMBDA(const index_t chunk) {
        const index_t b = chunk * pair_chunk;
        const index_t e = b + pair_chunk < n_slots ? b + pair_chunk : n_slots;
        if constexpr (Model::has_fast_path && Path == PairPath::Auto) {
          // Branch-free laws: gcc if-converts and vectorises this loop (8 slots per AVX-512
          // instruction), which hides the latency of the law's divisions and roots. Loop
          // invariants are copied into locals (loads through the closure inside the loop are
          // data references the vectoriser rejects); the body is a force-inlined function
          // (references into its locals would otherwise become per-lane arrays). Slots where a
          // law gave up (extreme magnitudes, far periodic images: never in a sane run) are
          // re-evaluated by the reference laws from their untouched history, in slot order; the
          // named cohesive effects (table look-ups, branches) follow per slot, scalar, except
          // the capillary bridge alone (capillaryChunkFast, kernels/effects.hpp).
          const real dt_l = dt;
          const PairImage img = image;
          const Model model_l = model;
          real failed[pair_chunk];
          DEM_SIMD
          for (index_t s = b; s < e; ++s)
            failed[s - b] = pairSlotFast(pt, img, mt, model_l, dt_l, first, second, h, of, oti, otj, s);
          for (index_t s = b; s < e; ++s)
            if (failed[s - b] != real(0)) pairSlot(pt, dom, mt, model, dt, first, second, h, of, oti, otj, s);
        } else {
          DEM_SIMD
          for (index_t s = b; s < e; ++s) pairSlot(pt, dom, mt, model, dt, first, second, h, of, oti, otj, s);
        }
        if constexpr (kEffects) {
#if !defined(DEM_DRY_ONLY)
          if (capillary_fast) {
            capillaryChunkFast(pt, image, dom, mt, eff, dt, first, second, of, oti, otj, b, e);
            return;
          }
#endif
          for (index_t s = b; s < e; ++s)
            pairSlotEffects(pt, dom, mt, eff, rolling, cohesive, dt, first, second, of, oti, otj, s);
        }
      });
}

template <class Exec, class Model, PairPath Path = PairPath::Auto>
void pairForces(const Particles<typename Exec::memory_space>& p,
                const ContactList<typename Exec::memory_space>& cl, const Domain& dom,
                const MaterialTable<typename Exec::memory_space>& mat, const Model& model, real dt,
                const HistoryStore<typename Model::History, typename Exec::memory_space>& hist,
                const SlotForces<typename Exec::memory_space>& out,
                const EffectPasses<typename Exec::memory_space>& fx = {}) {
#if !defined(DEM_DRY_ONLY)
  if (fx.cohesion.any() || fx.rolling.any()) {
    pairForcesImpl<true, Exec, Model, Path>(p, cl, dom, mat, model, dt, hist, out, fx);
    return;
  }
#endif
  pairForcesImpl<false, Exec, Model, Path>(p, cl, dom, mat, model, dt, hist, out, fx);
}

/// Contact state of particle i against a wall (R* from the wall's curvature, m* = m_i).
KOKKOS_INLINE_FUNCTION ContactState wallState(const WallContact& wc, real r, real m, Vec3 v, Vec3 w,
                                              real dt, real& a) {
  ContactState c;
  c.n = wc.n;
  c.overlap = wc.overlap;
  a = r - c.overlap;
  const Vec3 vrel = v + cross(w, a * c.n) - wc.v_wall;
  c.overlap_rate = dot(v - wc.v_wall, c.n);
  c.vt = tangential(vrel, c.n);
  c.R_star = real(1) / (real(1) / r + wc.inv_curv);
  c.m_star = m;
  c.dt = dt;
  return c;
}

/// Columns per wall of the wall-load record (gatherForces' `wall_load`): the force of the particle
/// on the wall (x, y, z) and its torque about the drum axis (z through (drum.cx, drum.cy); 0 for
/// a plane wall), applied at the contact point x_i + a n.
constexpr int wall_load_columns = 4;

/// What the gather also does for each particle once its force and torque are summed, in the same
/// pass: the end of an ordinary step (Simulation::step), so that the second kick and the
/// per-particle guard do not each re-read every particle in passes of their own. The arithmetic
/// is that of kick() (kernels/integrate.hpp) and the test that of firstBadParticle()
/// (kernels/guards.hpp), so a run is bitwise the same with or without the fusion
/// (tests/test_fused_step.cpp). Default: neither, a plain force pass.
struct GatherTail {
  bool kick = false;   ///< v += (dt/2) F/m, w += (dt/2) T/I
  bool guard = false;  ///< find the first particle that is non-finite, out of the box or through a wall (after the kick)
  Domain dom{};
  real escape_fraction = 0;
};

/// Whether every bit of a history is zero (History{}: a contact at rest, or none yet).
template <class H>
KOKKOS_FORCEINLINE_FUNCTION bool historyAtRest(const H& h) {
  if constexpr (std::is_empty_v<H>) {
    (void)h;
    return true;
  } else {
    using W = std::conditional_t<sizeof(H) % 8 == 0, unsigned long long, unsigned int>;
    static_assert(sizeof(H) % sizeof(W) == 0, "a history is made of reals");
    constexpr int nw = int(sizeof(H) / sizeof(W));
    W w[nw];
    __builtin_memcpy(w, static_cast<const void*>(&h), sizeof(H));
    W any = 0;
    for (int k = 0; k < nw; ++k) any |= w[k];
    return any == 0;
  }
}

/// Pass 2: gather slot forces, add wall contacts and gravity, write p.f and p.t; then what `tail`
/// asks for. Returns the first particle the guard rejects, or -1 (also without a guard).
/// With `record_walls` (a uniform branch, off on ordinary steps) the wall loads of particle i are
/// also written to row i of `wall_load` (n x wall_load_columns * walls.count(), wall k at
/// columns 4k..4k+3): no sums here, the host adds the rows in particle-id order.
/// `wall_live` (optional, >= p.n x walls.count(); Model::rest_out_of_contact models only): 0 where
/// the wall history of (i, k) is known to be at rest. The gather keeps it so and skips such a wall
/// while i does not touch it: the laws would give no force and leave the history as it is, so
/// neither is read nor written (the wet shear cell 7.6c: gather 96 -> 72 ns per particle-step).
/// Exact: the skipped terms are zeros, and a sum that started at +0 never holds -0, so adding a
/// zero changes no bit (tests/test_wall_skip.cpp). 1 = not known: the wall is evaluated. A
/// recorded step writes +0 for a skipped wall's load (the law's zeros may be -0; every reader adds
/// the rows to a sum that starts at +0, where the sign of a zero changes nothing).
template <bool kEffects, class Exec, class Model>
index_t gatherForcesImpl(const Particles<typename Exec::memory_space>& p,
                  const ContactList<typename Exec::memory_space>& cl,
                  const SlotForces<typename Exec::memory_space>& sf, const WallSet& walls,
                  const MaterialTable<typename Exec::memory_space>& mat, const Model& model,
                  const Vec3 gravity, real dt,
                  const Kokkos::View<typename Model::History**, typename Exec::memory_space>& wall_hist,
                  const Kokkos::View<real**, typename Exec::memory_space>& wall_load,
                  const bool record_walls, const EffectPasses<typename Exec::memory_space>& fx,
                  const GatherTail& tail, const Kokkos::View<std::uint8_t**, typename Exec::memory_space>& wall_live) {
  const auto pt = p;
  const GatherTail tl = tail;
  const real half_dt = real(0.5) * dt;  // as kick()
  const auto wl = wall_load;
  const auto off = cl.offsets, troff = cl.tr_offsets, trs = cl.tr_slots;
  const auto of = sf.f, oti = sf.ti, otj = sf.tj;
  const auto mt = mat;
  const auto wh = wall_hist;
  const int nw = walls.count();
  const auto live = wall_live;
  [[maybe_unused]] const bool track = Model::rest_out_of_contact && nw > 0 && index_t(live.extent(0)) >= p.n &&
                                      int(live.extent(1)) >= nw;
  [[maybe_unused]] const bool cohesive = fx.cohesion.any(), rolling = fx.rolling.any();
  const auto eff = fx;
  index_t bad = p.n;
  Kokkos::parallel_reduce(
      "dem::Forces::gather", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i, index_t& first_bad) {
        Vec3 F = zero3(), T = zero3();
        for (index_t s = off(i); s < off(i + 1); ++s) {
          F += load3(of, s);
          T += load3(oti, s);
        }
        for (index_t k = troff(i); k < troff(i + 1); ++k) {
          const index_t s = trs(k);
          F -= load3(of, s);
          T += load3(otj, s);
        }
        const double xi[3] = {pt.x(i, 0), pt.x(i, 1), pt.x(i, 2)};
        const real r = pt.radius(i), m = pt.mass(i);
        const Vec3 v = load3(pt.v, i), w = load3(pt.w, i);
        const int si = pt.species(i);
        // Every wall has the wall material: whether a named effect acts at a wall is per particle.
        [[maybe_unused]] const bool wall_cohesive =
            kEffects && cohesive && eff.cohesion.range(PairInfo{si, mt.wall(), r, real(0)}) > real(0);
        bool walls_ok = true;
        // Walls at rest may be skipped (`wall_live` above) where nothing but the laws acts there.
        [[maybe_unused]] const bool may_skip = track && (!kEffects || (!rolling && !wall_cohesive));
        for (int k = 0; k < nw; ++k) {
          const WallContact wc = walls.contact(k, xi, r);
          walls_ok = walls_ok & notThroughWall(wc.overlap, r, tl.escape_fraction);
          if constexpr (Model::rest_out_of_contact) {
            if (may_skip && !(wc.overlap > real(0)) && live(i, k) == 0) {
              if (record_walls)  // the laws' zeros; the host and bodyLoads add the rows to sums from +0
                for (int d = 0; d < wall_load_columns; ++d) wl(i, wall_load_columns * k + d) = real(0);
              continue;
            }
          }
          real a;
          const ContactState c = wallState(wc, r, m, v, w, dt, a);
          typename Model::History hs;
          if constexpr (Model::has_history) hs = wh(i, k);
          const PairInfo pair{si, mt.wall(), r, real(0)};
          const ContactForce cf = model.evaluate(mt(si, mt.wall()), c, pair, hs);
          if constexpr (Model::has_history) wh(i, k) = hs;
          if constexpr (Model::rest_out_of_contact) {
            if (track) live(i, k) = (wc.overlap > real(0)) | !historyAtRest(hs) ? 1 : 0;
          }
          F += cf.Ft - cf.Fn * c.n;
          T += a * cross(c.n, cf.Ft);
          Vec3 Fw = cf.Fn * c.n - cf.Ft;  // the particle's force on the wall
          real Mwz = real(0);  // the rolling couple on the wall, z (about any axis)
          if constexpr (kEffects) {
            if (rolling) {
              const Vec3 ww = k >= walls.n_planes ? Vec3{real(0), real(0), walls.drum.omega} : zero3();
              const Vec3 M =
                  eff.wallRolling(i, k, si, mt.wall(), c, cf.Fn, mt(si, mt.wall()).E_star, w - ww, r, m, pt.inertia(i));
              T += M;
              Mwz = -M.z;
            }
            if (wall_cohesive) {  // else no named effect acts at the walls (range 0: the law contract)
              const ContactForce g = eff.wallCohesion(i, k, pair, c);
              F += g.Ft - g.Fn * c.n;
              T += a * cross(c.n, g.Ft);
              Fw += g.Fn * c.n - g.Ft;
            }
          }
          if (record_walls) {
            const int col = wall_load_columns * k;
            wl(i, col + 0) = Fw.x;
            wl(i, col + 1) = Fw.y;
            wl(i, col + 2) = Fw.z;
            real tz = real(0);
            if (k >= walls.n_planes) {  // the drum: lever arm from its axis to the contact point
              const double lx = xi[0] - walls.drum.cx + double(a * c.n.x);
              const double ly = xi[1] - walls.drum.cy + double(a * c.n.y);
              tz = real(lx * double(Fw.y) - ly * double(Fw.x));
            }
            wl(i, col + 3) = tz + Mwz;
          }
        }
        F += m * gravity;
        store3(pt.f, i, F);
        store3(pt.t, i, T);
        if (tl.kick) {
          const real im = real(1) / m, iI = real(1) / pt.inertia(i);
          const Vec3 v1 = {v.x + half_dt * F.x * im, v.y + half_dt * F.y * im, v.z + half_dt * F.z * im};
          const Vec3 w1 = {w.x + half_dt * T.x * iI, w.y + half_dt * T.y * iI, w.z + half_dt * T.z * iI};
          store3(pt.v, i, v1);
          store3(pt.w, i, w1);
          if (tl.guard && !(finiteAndInBox(xi, v1, w1, F, T, tl.dom) & walls_ok) && i < first_bad) first_bad = i;
        }
      },
      Kokkos::Min<index_t>(bad));
  return bad < p.n ? bad : -1;
}

template <class Exec, class Model>
index_t gatherForces(const Particles<typename Exec::memory_space>& p,
                  const ContactList<typename Exec::memory_space>& cl,
                  const SlotForces<typename Exec::memory_space>& sf, const WallSet& walls,
                  const MaterialTable<typename Exec::memory_space>& mat, const Model& model,
                  const Vec3 gravity, real dt,
                  const Kokkos::View<typename Model::History**, typename Exec::memory_space>& wall_hist,
                  const Kokkos::View<real**, typename Exec::memory_space>& wall_load = {},
                  const bool record_walls = false, const EffectPasses<typename Exec::memory_space>& fx = {},
                  const GatherTail& tail = {},
                  const Kokkos::View<std::uint8_t**, typename Exec::memory_space>& wall_live = {}) {
#if !defined(DEM_DRY_ONLY)
  if (fx.cohesion.any() || fx.rolling.any())
    return gatherForcesImpl<true, Exec>(p, cl, sf, walls, mat, model, gravity, dt, wall_hist, wall_load, record_walls,
                                        fx, tail, wall_live);
#endif
  return gatherForcesImpl<false, Exec>(p, cl, sf, walls, mat, model, gravity, dt, wall_hist, wall_load, record_walls,
                                       fx, tail, wall_live);
}

}  // namespace dem

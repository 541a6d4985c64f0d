// Mindlin microslip tangential force, incremental Walton-Braun form (dissertation eq. 4.11-4.14;
// O. R. Walton & R. L. Braun, J. Rheol. 30 (1986) 949; Walton, Mech. Mater. 16 (1993) 239;
// R. D. Mindlin & H. Deresiewicz, J. Appl. Mech. 20 (1953) 327). Units: [N], [m], [N/m].
//
//   Ft = Ft_old - k_t ds                                                               (4.11)
//   k_t = k_t0 (1 - (T - F*)/(mu Fn - F*))^{1/3}   while T increases (loading)          (4.12)
//   k_t = k_t0 (1 - (F* - T)/(mu Fn + F*))^{1/3}   while T decreases (unloading)         (4.13)
//   k_t0 = 8 G* a,  a = sqrt(R* alpha)  (Mindlin; with Hertz dFn/dalpha = 2 E* a this gives the
//   compliance ratio (1 - nu/2)/(1 - nu) of eq. 4.14 for equal materials), exponent c = 1/3.
// T and F* are signed along the current force direction e = Ft/|Ft| (so T = |Ft| >= 0); F* is T at
// the last slip reversal. Written with the sense d = +1 (loading) / -1 (unloading) both are
//   k_t = k_t0 u^{1/3},  u = 1 - d (T - F*)/D,  D = mu Fn - d F*  (u in [0, 1]; u = 0: gross slip).
//
// Implementation choices (this is a law of one contact; all state lives in History):
//  * Each step, the stored Ft is rotated onto the current tangent plane keeping its magnitude,
//    and ds = vt dt is split into the part along e and the rest. The part along e decides the
//    sense (dot(ds, e) < 0 raises |Ft|: loading; > 0: unloading; = 0 keeps the sense); a change
//    of sense is a slip reversal and sets F* = T.
//  * Along e the 1-D law is integrated exactly over the step (for the step's alpha and Fn):
//    du/ds = -(k_t0/D) u^{1/3} gives u_new^{2/3} = u^{2/3} - (2/3)(k_t0/D)|ds_e|,
//    T_new = T + d D (u - u_new). This is the Mindlin-Deresiewicz curve T = mu Fn [1 - (1 -
//    delta/delta_s)^{3/2}], delta_s = 3 mu Fn/(2 k_t0), on first loading, independent of dt, and
//    gross sliding (u = 0) is reached exactly at T = mu Fn, with no overshoot.
//  * The slip component perpendicular to e turns the force with the initial stiffness k_t0
//    (an elastic stick response; in gross sliding it rotates the force towards -ds).
//  * If T_new < 0 the force has passed through zero (unloading past zero): the frame flips,
//    F* -> -F* and d -> -d, so the signed law continues unchanged.
//  * Normal force changes (Walton 1993): F* is scaled by Fn/Fn_prev and clamped to |F*| <= mu Fn;
//    Ft itself is only truncated, |Ft| <= mu Fn, keeping its direction.
//  * Every power base is clamped to [0, 1] and every division is guarded: no NaN for finite
//    input. mu Fn <= 0 or alpha <= 0 gives Ft = 0 and a cleared history; |Ft| = 0 restarts as
//    virgin loading (F* = 0).
#pragma once
#include "dem/contact.hpp"
#include "dem/laws/linear_coulomb.hpp"

namespace dem {

struct MindlinTangential {
  static constexpr const char* name = "mindlin";

  struct History {
    Vec3 Ft;       ///< tangential force on i [N]
    real F_star;   ///< turning-point force, signed along Ft's direction [N]
    real Fn_prev;  ///< normal force at the previous evaluation [N]
    real dir;      ///< +1 loading, -1 unloading, 0 no contact yet
    /// i <-> j: the force on the new i is -Ft. F* and dir are relative to Ft's own direction and
    /// so are unchanged.
    KOKKOS_FORCEINLINE_FUNCTION void flip() { Ft = -Ft; }
  };

  /// Tangential force on i [N]; Fn is the current normal force (only Fn > 0 carries friction).
  KOKKOS_FORCEINLINE_FUNCTION Vec3 force(const PairMaterial& m, const ContactState& c, real Fn,
                                    History& h) const {
    const real muN = m.mu * Fn;
    if (!(muN > real(0)) || !(c.overlap > real(0))) {
      h = History{zero3(), real(0), real(0), real(0)};
      return zero3();
    }
    const real k0 = detail::mindlinStiffness(m.G_star, c.R_star, c.overlap);
    const Vec3 ds = tangential(c.vt, c.n) * c.dt;

    // Previous state on the current plane, with the turning point scaled to the current Fn.
    Vec3 F = detail::rotateOntoPlane(h.Ft, c.n);
    real T = detail::safeNorm(F);
    real Fs = h.F_star;
    if (h.Fn_prev > real(0) && Fs != real(0)) Fs *= Fn / h.Fn_prev;  // (0 * inf would be NaN)
    Fs = math::clamp(Fs, -muN, muN);
    real d = h.dir < real(0) ? real(-1) : real(1);
    if (T > muN) {
      F = (F / T) * muN;
      T = muN;
    }
    const bool virgin = !(T > real(0));
    Vec3 e;
    if (!virgin) {
      e = F / T;
    } else {  // virgin loading along -ds
      e = detail::safeUnit(-ds);
      Fs = real(0);
      d = real(1);
    }

    // Sense of this increment; a change of sense is a slip reversal.
    const real s_e = dot(ds, e);
    const real d_new = s_e < real(0) ? real(1) : (s_e > real(0) ? real(-1) : d);
    if (d_new != d) {
      Fs = T;
      d = d_new;
    }

    // Exact integration of the 1-D law along e.
    const real D = muN - d * Fs;  // in [0, 2 mu Fn]
    real T_new = T;
    if (D > real(0)) {
      const real iD = real(1) / D;
      const real u0 = math::clamp(real(1) - d * (T - Fs) * iD, real(0), real(1));
      const real w = math::max(math::cbrtPositive(u0 * u0) - real(2) / real(3) * k0 * math::abs(s_e) * iD,
                               real(0));
      T_new = T + d * D * (u0 - math::pow32(w));
    }
    // Slip across e (none by construction on virgin loading; re-projected so that rounding of a
    // huge ds cannot leave the plane).
    const Vec3 ds_perp = virgin ? zero3() : tangential(ds - s_e * e, c.n);
    Vec3 F_new = detail::coulombCap(T_new * e - k0 * ds_perp, muN, ds);
    if (dot(F_new, e) < real(0)) {  // passed through zero: flip the frame of the signed law
      Fs = -Fs;
      d = -d;
    }
    h = History{F_new, Fs, Fn, d};
    return F_new;
  }

  /// force() without branches, for the vectorised pair pass (Model::evaluateFast): the same
  /// steps and arithmetic, each alternative computed and the result selected. Fails where
  /// force() would take a rescaled path for extreme magnitudes (then the caller re-evaluates
  /// with force() from the unchanged history). Tested against force() in tests/test_fast_path.cpp.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 forceFast(const PairMaterial& m, const ContactState& c, real Fn, History& h,
                                             FastStatus& st) const {
    const real muN = m.mu * Fn;
    const bool active = (muN > real(0)) & (c.overlap > real(0));
    const real k0 = detail::mindlinStiffness(m.G_star, c.R_star, c.overlap);
    const Vec3 ds = tangential(c.vt, c.n) * c.dt;
    FastStatus local;

    Vec3 F = detail::rotateOntoPlaneFast(h.Ft, c.n);
    real T = detail::normFast(F, local);
    real Fs = h.F_star;
    const bool rescale = (h.Fn_prev > real(0)) & (Fs != real(0));
    Fs = rescale ? Fs * (Fn / (rescale ? h.Fn_prev : real(1))) : Fs;
    Fs = math::clamp(Fs, -muN, muN);
    real d = h.dir < real(0) ? real(-1) : real(1);
    const bool over = T > muN;
    const Vec3 Fc = (F / (over ? T : real(1))) * muN;
    F = {over ? Fc.x : F.x, over ? Fc.y : F.y, over ? Fc.z : F.z};
    T = over ? muN : T;
    const bool virgin = !(T > real(0));
    // e = F / T, or on virgin loading safeUnit(-ds): (-ds / s) / |-ds / s|, s = max |ds_k|.
    const real s = math::max(math::abs(ds.x), math::max(math::abs(ds.y), math::abs(ds.z)));
    const bool s_ok = (s > real(0)) & (s <= math::finiteMax<real>());
    const Vec3 base = virgin ? -ds : F;
    const bool e_zero = virgin & !s_ok;
    const Vec3 wv = base / (virgin & s_ok ? s : real(1));
    const real len = virgin ? norm(wv) : T;
    const Vec3 ev = wv / (e_zero ? real(1) : len);
    const Vec3 e = {e_zero ? real(0) : ev.x, e_zero ? real(0) : ev.y, e_zero ? real(0) : ev.z};
    Fs = virgin ? real(0) : Fs;
    d = virgin ? real(1) : d;

    const real s_e = dot(ds, e);
    const real d_new = s_e < real(0) ? real(1) : (s_e > real(0) ? real(-1) : d);
    Fs = d_new != d ? T : Fs;
    d = d_new;

    const real D = muN - d * Fs;
    const bool Dp = D > real(0);
    const real iD = real(1) / (Dp ? D : real(1));
    const real u0 = math::clamp(real(1) - d * (T - Fs) * iD, real(0), real(1));
    const real w = math::max(math::cbrtPositive(u0 * u0) - real(2) / real(3) * k0 * math::abs(s_e) * iD, real(0));
    const real T_new = Dp ? T + d * D * (u0 - math::pow32(w)) : T;
    const Vec3 dp = tangential(ds - s_e * e, c.n);
    const Vec3 ds_perp = {virgin ? real(0) : dp.x, virgin ? real(0) : dp.y, virgin ? real(0) : dp.z};
    const Vec3 F_new = detail::coulombCapFast(T_new * e - k0 * ds_perp, muN, local);
    const bool through_zero = dot(F_new, e) < real(0);
    Fs = through_zero ? -Fs : Fs;
    d = through_zero ? -d : d;

    st.failed += active ? local.failed : real(0);
    const real z = real(0);
    h = History{{active ? F_new.x : z, active ? F_new.y : z, active ? F_new.z : z},
                active ? Fs : z, active ? Fn : z, active ? d : z};
    return h.Ft;
  }
};

}  // namespace dem

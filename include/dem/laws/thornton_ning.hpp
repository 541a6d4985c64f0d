// Adhesive elastic-plastic contact: Thornton & Ning normal law (JKR + yield) and the Thornton-Yin
// tangential law (Savkoor-Briggs peeling, adhesive sliding criteria). Dissertation sec. 8.1-8.2,
// eq. 8.1-8.21 (transcript lines 1723-1938); C. Thornton & Z. Ning, Powder Technol. 99 (1998) 154;
// C. Thornton & K. K. Yin, Powder Technol. 65 (1991) 153; K. L. Johnson, K. Kendall & A. D. Roberts,
// Proc. R. Soc. A 324 (1971) 301; A. R. Savkoor & G. A. D. Briggs, Proc. R. Soc. A 356 (1977) 103.
// Units: SI ([m], [N], [Pa], Gamma [J/m^2]).
//
// Gamma is the WORK OF ADHESION (Dupre: gamma_1 + gamma_2 - gamma_12, = 2 gamma_s for two identical
// surfaces of surface energy gamma_s); the dissertation's eq. 8.4 F_c = (3/2) pi Gamma R* uses it so
// (its "Fc = 3 pi Gamma R*" on line 1737 uses the surface energy gamma_s instead).
//
// JKR on a radius R (eq. 8.3-8.5 with T = 0; a = contact radius):
//   F(a) = 4 E* a^3/(3R) - sqrt(8 pi Gamma E* a^3),   alpha(a) = a^2/R - sqrt(2 pi Gamma a/E*).
// Characteristic points (derived; a_f^3 = pi Gamma R^2/(8 E*), tau = sqrt(a/a_f), F_c = 1.5 pi Gamma R):
//   F = F_c (tau^6/9 - 2 tau^3/3),  alpha = (a_f^2/R)(tau^4 - 4 tau)
//   * snap-in at alpha = 0: tau^3 = 4, F = -(8/9) F_c (line 1767);
//   * pull-off (force control, min F): tau^3 = 3, F = -F_c, a_c^3 = 9 pi Gamma R^2/(8E*);
//   * separation (displacement control, d alpha/da = 0): tau = 1, a = a_f,
//       alpha_f = -3 a_f^2/R = -(3/4) (pi^2 Gamma^2 R/E*^2)^{1/3},  F = -(5/9) F_c (line 1794).
// Given alpha the stable branch tau >= 1 is found by Newton on tau^4 - 4 tau = beta, beta = alpha R/a_f^2
// (convex, started above the root: monotone, at most kNewtonIter steps, never NaN).
//
// Normal law (state machine in History):
//  * No contact until alpha > 0; then the contact jumps in onto the JKR curve (F = -(8/9)F_c: a
//    discontinuity by nature) and persists into alpha < 0 until the displacement-controlled limit.
//  * Virgin loading (alpha >= alpha_max): a from the elastic JKR relation on R* (eq. 8.3 with F1 of
//    eq. 8.5; in Thornton's model the plastic contact radius equals the elastic one at the same overlap,
//    a^2 = R* alpha for Gamma = 0). Elastic F(a) until a reaches the yield radius a_y of eq. 8.6,
//      sigma_y = 2 E* a_y/(pi R*) - sqrt(2 Gamma E*/(pi a_y))    (JKR centre pressure = yield stress).
//    Beyond, the plastic stiffness eq. 8.7, k_p = (3 pi R* sigma_y sqrt(F1) - 2E* a_y sqrt(F_c))/(3 sqrt(F1)
//    - sqrt(F_c)), integrated exactly along the elastic a(alpha) (d alpha/da from JKR; derived here):
//      F = F_y + pi sigma_y (a^2 - a_y^2) - 8 E* a_y a_f^{3/2} (sqrt(a) - sqrt(a_y))/R*        (8.8)
//    F and dF/dalpha are continuous at yield; Gamma = 0 gives Thornton (1997) exactly.
//  * Unloading / reloading below alpha_max: JKR on the enlarged radius (eq. 8.10, T = 0)
//      R_p = 4 E* a_max^3/(3 (F_max + sqrt(8 pi Gamma E* a_max^3)))  (the JKR curve on R_p through
//      (a_max, F_max); as printed with F1max from eq. 8.5 it would be identically R*),
//    with alpha_p fixed by alpha(a_max; R_p) = alpha_max - alpha_p; F(a) on R_p (eq. 8.12-8.15), minimum
//    -F_cu = -1.5 pi Gamma R_p (point B), separation at alpha - alpha_p = alpha_f(R_p), F = -(5/9)F_cu
//    (point D). R_p is clamped to [R*, kRpCap R*] (bounds range()). If separation happens at alpha > 0
//    (strong plasticity) the contact stays open with its plastic memory (F = 0) and snaps back onto the
//    R_p curve when alpha - alpha_p >= 0 again; alpha <= 0 while open clears the history.
//  * Contact damping (eq. 8.21 only gives a coefficient): F_d = 2 zeta sqrt(2 E* a m*) d(alpha)/dt,
//    a viscous dashpot on the normal rate with the contact stiffness k = 2 E* a (dF/dalpha of Hertz).
//    Its power -F_d alpha' = -2 zeta sqrt(2E* a m*) alpha'^2 <= 0 (never creates energy); it uses only
//    the scalar normal rate (frame-independent) and vanishes with a; zeta = 0: off.
#pragma once
#include "dem/contact.hpp"
#include "dem/laws/linear_coulomb.hpp"

namespace dem {
namespace jkr {

constexpr int kNewtonIter = 64;

/// a_f = (pi Gamma R^2/(8 E*))^{1/3}: the contact radius at displacement-controlled separation [m].
KOKKOS_INLINE_FUNCTION real separationRadius(real R, real E, real G) {
  return math::cbrt(real(math::pi) * G * R * R / (real(8) * E));
}
/// alpha_f = -(3/4)(pi^2 Gamma^2 R/E*^2)^{1/3} (0 for Gamma = 0) [m].
KOKKOS_INLINE_FUNCTION real separationOverlap(real R, real E, real G) {
  const real q = real(math::pi) * G / E;
  return real(-0.75) * math::cbrt(q * q * R);
}
/// Pull-off force F_c = (3/2) pi Gamma R (eq. 8.4) [N].
KOKKOS_INLINE_FUNCTION real pullOff(real R, real G) { return real(1.5) * real(math::pi) * G * R; }
/// JKR force of a contact of radius a on radius R [N].
KOKKOS_INLINE_FUNCTION real force(real a, real R, real E, real G) {
  const real a3 = a * a * a;
  return real(4) * E * a3 / (real(3) * R) - math::sqrt(real(8) * real(math::pi) * G * E * a3);
}
/// JKR overlap of a contact of radius a on radius R [m].
KOKKOS_INLINE_FUNCTION real overlap(real a, real R, real E, real G) {
  return a * a / R - math::sqrt(real(2) * real(math::pi) * G * a / E);
}
/// Stable-branch root tau >= 1 of tau^4 - 4 tau = beta (beta >= -3; below, tau = 1 is returned).
KOKKOS_INLINE_FUNCTION real solveTau(real beta) {
  if (!(beta > real(-3))) return real(1);
  real t = math::max(real(2), math::sqrt(math::sqrt(math::max(real(2) * beta, real(0)))));
  for (int k = 0; k < kNewtonIter; ++k) {
    const real t3 = t * t * t;
    const real dt = (t3 * t - real(4) * t - beta) / (real(4) * (t3 - real(1)));
    const real tn = math::max(t - dt, real(1));
    if (!(tn < t)) break;  // monotone from above: stop once no further decrease (also stops NaN)
    t = tn;
  }
  return t;
}
/// Contact radius on the stable JKR branch for overlap alpha on radius R [m]; Hertz for Gamma = 0.
KOKKOS_INLINE_FUNCTION real contactRadius(real alpha, real R, real E, real G) {
  if (!(G > real(0))) return math::sqrt(math::max(R * alpha, real(0)));
  const real af = separationRadius(R, E, G);
  const real t = solveTau(alpha * R / (af * af));
  return af * t * t;
}
/// Yield contact radius a_y of eq. 8.6 (JKR centre pressure = sigma_y); 0 if sigma_y <= 0 [m].
/// With a = a_f tau^2 eq. 8.6 reads tau^3 - b tau - 2 = 0, b = pi R sigma_y/(2 E* a_f) (derived).
KOKKOS_INLINE_FUNCTION real yieldRadius(real R, real E, real G, real sy) {
  if (!(sy > real(0))) return real(0);
  const real aH = real(math::pi) * R * sy / (real(2) * E);  // Hertz (Gamma = 0) value
  if (!(G > real(0))) return aH;
  const real af = separationRadius(R, E, G);
  const real b = aH / af;
  real t = math::sqrt(b) + math::cbrt(real(2));  // f(t) >= 0 there: Newton decreases monotonically
  for (int k = 0; k < kNewtonIter; ++k) {
    const real tn = t - (t * t * t - b * t - real(2)) / (real(3) * t * t - b);
    if (!(tn < t)) break;
    t = tn;
  }
  return af * t * t;
}
/// Plastic loading force (8.8 integrated) at contact radius a >= a_y on R* [N].
KOKKOS_INLINE_FUNCTION real plasticForce(real a, real ay, real R, real E, real G, real sy) {
  const real af = separationRadius(R, E, G);
  return force(ay, R, E, G) + real(math::pi) * sy * (a * a - ay * ay) -
         real(8) * E * ay * af * math::sqrt(af) * (math::sqrt(a) - math::sqrt(ay)) / R;
}

}  // namespace jkr

struct ThorntonNingNormal {
  static constexpr const char* name = "thornton_ning";
  static constexpr bool plastic = true;   ///< needs the species' yield_stress
  static constexpr bool adhesive = true;  ///< needs the species' surface_energy (JKR)
  static constexpr int kMaxPairs = 5;   ///< kMaxSpecies (4) + the wall
  static constexpr real kRpCap = 100;   ///< R_p <= kRpCap R* (bounds the separation range)

  real gamma[kMaxPairs][kMaxPairs] = {};   ///< work of adhesion per pair [J/m^2]; index n_species = wall
  real E_star[kMaxPairs][kMaxPairs] = {};  ///< E* per pair [Pa] (only for range())
  real damping = 0;                        ///< damping ratio zeta [-], 0 = off
  int n_species = 1;

  struct History {
    real state;      ///< 0 none, 1 in contact, 2 open with plastic memory
    real alpha_max;  ///< largest overlap of this contact [m]
    real R_p;        ///< unloading radius [m]; 0 = not yielded (R*)
    real alpha_p;    ///< overlap offset of the unloading curve [m]
    real a;          ///< current contact radius [m] (0 when open)
    KOKKOS_INLINE_FUNCTION void flip() {}
  };

  /// Largest surface gap at which a contact of this pair can still be open [m].
  KOKKOS_INLINE_FUNCTION real range(int si, int sj, real Ri, real Rj) const {
    const real Rs = Rj > real(0) ? Ri * Rj / (Ri + Rj) : Ri;
    const real G = gamma[si][sj], E = E_star[si][sj];
    if (!(G > real(0)) || !(E > real(0))) return real(0);
    return -jkr::separationOverlap(kRpCap * Rs, E, G);
  }

  /// Normal force on i along -n for the pair (si, sj) [N]; updates h.
  KOKKOS_INLINE_FUNCTION real force(int si, int sj, const PairMaterial& m, const ContactState& c,
                                    History& h) const {
    return evaluate(gamma[si][sj], m, c, h);
  }
  /// Dry-normal-law signature: uses pair (0, 0)'s Gamma (exact for one species and no wall).
  KOKKOS_INLINE_FUNCTION real force(const PairMaterial& m, const ContactState& c, History& h) const {
    return evaluate(gamma[0][0], m, c, h);
  }

  KOKKOS_INLINE_FUNCTION real evaluate(real G, const PairMaterial& m, const ContactState& c,
                                       History& h) const {
    const real alpha = c.overlap, E = m.E_star, Rs = c.R_star, sy = m.yield_stress;
    if (!(E > real(0)) || !(Rs > real(0))) { h = History{}; return real(0); }
    G = math::max(G, real(0));
    if (h.state == real(0)) {
      if (!(alpha > real(0))) return real(0);
      h = History{real(1), real(0), real(0), real(0), real(0)};
    }
    if (h.state == real(2)) {  // open with plastic memory
      if (!(alpha > real(0))) { h = History{}; return real(0); }
      if (!(alpha - h.alpha_p >= real(0))) return real(0);
      h.state = real(1);  // snap back onto the R_p curve
    }
    real F, a;
    if (alpha >= h.alpha_max) {  // virgin loading on R*
      a = jkr::contactRadius(alpha, Rs, E, G);
      const real ay = jkr::yieldRadius(Rs, E, G, sy);
      if (sy > real(0) && a > ay) {
        F = jkr::plasticForce(a, ay, Rs, E, G, sy);
        const real a3 = a * a * a;
        const real den = F + math::sqrt(real(8) * real(math::pi) * G * E * a3);
        const real Rcap = kRpCap * Rs;
        const real num = real(4) * E * a3 / real(3);
        const real Rp = den > num / Rcap ? math::clamp(num / den, Rs, Rcap) : Rcap;
        h.R_p = Rp;
        h.alpha_p = alpha - jkr::overlap(a, Rp, E, G);
      } else {
        F = jkr::force(a, Rs, E, G);
        h.R_p = real(0);
        h.alpha_p = real(0);
      }
      h.alpha_max = alpha;
    } else {  // unloading / reloading on R_p
      const real R = h.R_p > real(0) ? h.R_p : Rs;
      const real ae = alpha - h.alpha_p;
      if (!(ae >= jkr::separationOverlap(R, E, G)) || (!(G > real(0)) && !(ae > real(0)))) {
        if (alpha > real(0) && h.R_p > real(0)) {  // keep the plastic memory while overlapped
          h.state = real(2);
          h.a = real(0);
        } else {
          h = History{};
        }
        return real(0);
      }
      a = jkr::contactRadius(ae, R, E, G);
      F = jkr::force(a, R, E, G);
    }
    h.a = a;
    if (damping > real(0) && c.m_star > real(0))
      F += real(2) * damping * math::sqrt(real(2) * E * a * c.m_star) * c.overlap_rate;
    return F;
  }
};

/// Thornton-Yin adhesive tangential law (eq. 8.5, 8.16-8.20). Spring-slider on the stored force
/// (as LinearCoulombTangential: Ft <- R(Ft) - k_t vt dt, then |Ft| <= T_lim), with
///  * k_t = 8 G* a and the contact radius reduced by the tangential force T = |Ft| (Savkoor-Briggs
///    peeling, eq. 8.5): a^3 = 3 R* F1/(4 E*), F1 = Fn + 2F_c + sqrt(max(4 Fn F_c + 4 F_c^2 - T^2 E*/(4G*), 0));
///    at T >= T_c = 4 sqrt((Fn F_c + F_c^2) G*/E*) (eq. 8.16) peeling is complete and F1 = Fn + 2F_c
///    (eq. 8.17): the radius is continuous at T_c (Thornton-Yin's smooth transition), never NaN;
///  * the sliding limit T_lim (Thornton-Yin, eq. 8.18-8.20): mu (Fn + 2 F_c) if Fn >= -0.3 F_c or
///    Fn > F* = 2F_c[(eta - 1) + sqrt(eta(eta - 1))], eta = 4 G*/(mu^2 E*); otherwise eq. 8.19
///    mu F1 [1 - (F1 - Fn)/(3 F1)]^{3/2} with F1 of eq. 8.5 at T = 0. T_c is where peeling ends, not a
///    force cap (for Fn < F*, T_c > mu(Fn + 2F_c): sliding starts before peeling completes). The two
///    branches of T_lim differ by 0.9 % at Fn = -0.3 F_c (the source's criterion is not continuous).
///  * Active while alpha > 0, or while the previous step was active and alpha > alpha_f(R*) with
///    Fn != 0 (the JKR contact persists into negative overlap). Gamma = 0 gives LinearCoulombTangential.
///  The Mindlin microslip softening (eq. 4.12-4.13) is not applied (linear spring up to T_lim).
struct ThorntonYinTangential {
  static constexpr const char* name = "thornton_yin";
  /// The law admits only this normal law (include/dem/laws/registry.hpp), for this reason.
  static constexpr const char* requires_normal = "thornton_ning";
  static constexpr const char* requires_why = "it needs the JKR pull-off force F_c of the adhesive normal law";
  static constexpr int kMaxPairs = 5;
  real gamma[kMaxPairs][kMaxPairs] = {};  ///< work of adhesion per pair [J/m^2]

  struct History {
    Vec3 Ft;      ///< tangential force on i [N]
    real active;  ///< 1 while in contact
    KOKKOS_INLINE_FUNCTION void flip() { Ft = -Ft; }
  };

  /// Sliding limit T_lim(Fn) of eq. 8.18-8.20 [N] (>= 0).
  KOKKOS_INLINE_FUNCTION static real slidingLimit(real Fn, real Fc, real mu, real E, real Gs) {
    if (!(mu > real(0))) return real(0);
    const real eta = real(4) * Gs / (mu * mu * E);
    const bool above_star =
        eta > real(1) ? Fn > real(2) * Fc * ((eta - real(1)) + math::sqrt(eta * (eta - real(1)))) : true;
    real T;
    if (Fn >= real(-0.3) * Fc || above_star) {
      T = mu * (Fn + real(2) * Fc);
    } else {
      const real F1 = Fn + real(2) * Fc + real(2) * math::sqrt(math::max(Fc * (Fn + Fc), real(0)));
      if (!(F1 > real(0))) return real(0);
      const real u = math::clamp(real(1) - (F1 - Fn) / (real(3) * F1), real(0), real(1));
      T = mu * F1 * math::pow32(u);
    }
    return math::max(T, real(0));
  }

  KOKKOS_INLINE_FUNCTION Vec3 force(int si, int sj, const PairMaterial& m, const ContactState& c, real Fn,
                                    History& h) const {
    return evaluate(gamma[si][sj], m, c, Fn, h);
  }
  /// Dry-tangential-law signature: uses pair (0, 0)'s Gamma.
  KOKKOS_INLINE_FUNCTION Vec3 force(const PairMaterial& m, const ContactState& c, real Fn, History& h) const {
    return evaluate(gamma[0][0], m, c, Fn, h);
  }

  KOKKOS_INLINE_FUNCTION Vec3 evaluate(real G, const PairMaterial& m, const ContactState& c, real Fn,
                                       History& h) const {
    G = math::max(G, real(0));
    const real E = m.E_star, Gs = m.G_star, Rs = c.R_star;
    const bool touching = c.overlap > real(0) ||
                          (h.active > real(0) && Fn != real(0) && c.overlap > jkr::separationOverlap(Rs, E, G));
    if (!touching || !(E > real(0)) || !(Gs > real(0)) || !(Rs > real(0)) || !math::isfinite(Fn)) {
      h = History{zero3(), real(0)};
      return zero3();
    }
    const real Fc = jkr::pullOff(Rs, G);
    const real Tlim = slidingLimit(Fn, Fc, m.mu, E, Gs);
    Vec3 F = detail::rotateOntoPlane(h.Ft, c.n);
    const real T = detail::safeNorm(F);
    const real disc = real(4) * Fc * (Fn + Fc) - T * T * E / (real(4) * Gs);
    const real F1 = math::max(Fn + real(2) * Fc + math::sqrt(math::max(disc, real(0))), real(0));
    const real a = math::cbrt(real(3) * Rs * F1 / (real(4) * E));
    const Vec3 ds = tangential(c.vt, c.n) * c.dt;
    h.Ft = detail::coulombCap(F - real(8) * Gs * a * ds, Tlim, ds);
    h.active = real(1);
    return h.Ft;
  }
};

}  // namespace dem

// Closed forms for two-body normal impacts and the time step, host- and device-callable; used by
// the tests, the time-step check and the scene checker. SI units throughout.
//
// Hertz impact at relative normal speed v (Johnson 1985, ch. 11): energy balance
// (1/2) m* v^2 = (2/5) k_n alpha_max^{5/2}, k_n = (4/3) E* sqrt(R*), gives
//   alpha_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5},   F_max = k_n alpha_max^{3/2},
//   t_c = 2 I alpha_max / v = 2.8683 (m*^2 / (R* E*^2 v))^{1/5},
// with I = int_0^1 (1 - x^{5/2})^{-1/2} dx = Gamma(7/5) Gamma(1/2) / Gamma(9/10) = 1.471638.
//
// Thornton (1997) elastic-perfectly-plastic impact (laws/thornton.hpp). Yield velocity from
// (1/2) m* V_y^2 = (2/5) F_y alpha_y:   V_y = sqrt(4 F_y alpha_y / (5 m*))
// (= 1.56 sqrt(p_y^5 / (E*^4 rho)) for a sphere on a rigid wall, Thornton's eq.). For x = V_i/V_y > 1:
//  * loading work (2/5) F_y alpha_y + F_y (alpha_max - alpha_y) + (k_y/2)(alpha_max - alpha_y)^2,
//    k_y = (3/2) F_y/alpha_y, equals (1/2) m* V_i^2 = x^2 (2/5) F_y alpha_y; solving the quadratic,
//        f = F_max/F_y = sqrt((6 x^2 - 1)/5);
//  * elastic unloading on R_p returns (2/5) F_max (alpha_max - alpha_p)
//    = (2/5) F_y alpha_y f^2 sqrt(3/(2f+1)) (see thornton.hpp for alpha_max - alpha_p);
//  * e^2 = returned / loading work = (f^2/x^2) sqrt(3/(2f+1)), i.e.
//        e = sqrt(6 sqrt(3)/5) sqrt(1 - (1/6)(V_y/V_i)^2)
//            * [ (V_y/V_i) / (V_y/V_i + 2 sqrt(6/5 - (1/5)(V_y/V_i)^2)) ]^{1/4},
//    which is Thornton's closed form (J. Appl. Mech. 64 (1997) 383, his coefficient of restitution
//    for elastic-perfectly-plastic spheres); e = 1 for V_i <= V_y.
//
// Elastic adhesive (JKR) impact (laws/thornton_ning.hpp with no yield and no damping; Thornton &
// Ning, Powder Technol. 99 (1998) 154). The contact snaps in at alpha = 0 and follows the stable
// JKR branch in and out; loading and unloading above alpha = 0 are the same curve, so the only
// loss is the work of stretching the neck from alpha = 0 to the displacement-controlled
// separation alpha_f = -3 a_f^2/R*. With tau = sqrt(a/a_f), F = F_c (tau^6/9 - 2 tau^3/3) and
// alpha = (a_f^2/R*)(tau^4 - 4 tau) (thornton_ning.hpp), tau from 1 (alpha_f) to 4^{1/3} (alpha = 0):
//   W = int_{alpha_f}^{0} -F dalpha = -(F_c a_f^2/R*) int_1^{4^{1/3}} (tau^6/9 - 2 tau^3/3)(4 tau^3 - 4) dtau
//     = ((8/5) 4^{1/3} + 4/15) F_c a_f^2/R* = 2.8065 F_c a_f^2/R*   (derived here),
// the sticking velocity (1/2) m* V_s^2 = W, V_s = sqrt(2 W/m*) (= Thornton & Ning's
// 1.84 (Gamma^5/(rho^3 E*^2 R^5))^{1/6} for a sphere on a wall, their 1.84 quoted to 3 digits),
// and above it e = sqrt(1 - (V_s/V)^2) (the loss W does not depend on V); below it the particle
// is captured (e = 0).
//
// Rayleigh time step (dissertation eq. 4.3, Thornton & Randall; the constant alpha of eq. 4.3
// written as the usual fit 0.1631 nu + 0.8766 of the Rayleigh-wave speed):
//   dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
#pragma once
#include "dem/laws/hertz.hpp"
#include "dem/laws/thornton.hpp"
#include "dem/laws/thornton_ning.hpp"

namespace dem {

/// 2 Gamma(7/5) Gamma(1/2) / Gamma(9/10): t_c = hertz_time_constant alpha_max / v.
constexpr double hertz_time_constant = 2.9432751843247;

/// Largest Hertz overlap of an impact at normal speed v [m].
KOKKOS_INLINE_FUNCTION real hertzMaxOverlap(real m_star, real R_star, real E_star, real v) {
  const real q = real(15) * m_star * v * v / (real(16) * E_star * math::sqrt(R_star));
  return math::pow(q, real(0.4));
}

/// Largest Hertz force of an impact at normal speed v [N].
KOKKOS_INLINE_FUNCTION real hertzMaxForce(real m_star, real R_star, real E_star, real v) {
  return hertzStiffness(E_star, R_star) * math::pow32(hertzMaxOverlap(m_star, R_star, E_star, v));
}

/// Hertz collision duration t_c = 2.868 (m*^2/(R* E*^2 v))^{1/5} [s].
KOKKOS_INLINE_FUNCTION real hertzCollisionTime(real m_star, real R_star, real E_star, real v) {
  return real(hertz_time_constant) * hertzMaxOverlap(m_star, R_star, E_star, v) / v;
}

/// Thornton's yield force F_y = (4/3) E* sqrt(R*) alpha_y^{3/2} [N].
KOKKOS_INLINE_FUNCTION real thorntonYieldForce(real E_star, real R_star, real p_y) {
  return hertzStiffness(E_star, R_star) * math::pow32(thorntonYieldOverlap(E_star, R_star, p_y));
}

/// Thornton's yield velocity V_y = sqrt(4 F_y alpha_y / (5 m*)) [m/s].
KOKKOS_INLINE_FUNCTION real thorntonYieldVelocity(real m_star, real R_star, real E_star, real p_y) {
  const real a_y = thorntonYieldOverlap(E_star, R_star, p_y);
  return math::sqrt(real(4) * thorntonYieldForce(E_star, R_star, p_y) * a_y / (real(5) * m_star));
}

/// Thornton's (1997) coefficient of restitution e(V_i/V_y); 1 for x <= 1.
KOKKOS_INLINE_FUNCTION real thorntonRestitution(real x) {
  if (!(x > real(1))) return real(1);
  const real y2 = real(1) / (x * x);
  const real f = math::sqrt((real(6) * x * x - real(1)) / real(5));
  const real e2 = real(1.2) * math::sqrt(real(3)) * (real(1) - y2 / real(6)) /
                  math::sqrt(real(2) * f + real(1));
  return math::sqrt(e2);
}

/// Peak force of a Thornton impact over F_y: x^{6/5} (elastic, x <= 1), sqrt((6x^2-1)/5) beyond.
KOKKOS_INLINE_FUNCTION real thorntonMaxForceRatio(real x) {
  if (!(x > real(1))) return math::pow(math::max(x, real(0)), real(1.2));
  return math::sqrt((real(6) * x * x - real(1)) / real(5));
}

/// Work lost by an elastic JKR contact from snap-in to separation, W = 2.8065 F_c a_f^2/R* [J].
KOKKOS_INLINE_FUNCTION real jkrSeparationWork(real R_star, real E_star, real Gamma) {
  const real af = jkr::separationRadius(R_star, E_star, Gamma);
  const real c = real(1.6) * math::cbrt(real(4)) + real(4) / real(15);
  return c * jkr::pullOff(R_star, Gamma) * af * af / R_star;
}

/// Elastic JKR sticking velocity V_s = sqrt(2 W/m*) (Thornton & Ning 1998) [m/s].
KOKKOS_INLINE_FUNCTION real jkrStickingVelocity(real m_star, real R_star, real E_star, real Gamma) {
  return math::sqrt(real(2) * jkrSeparationWork(R_star, E_star, Gamma) / m_star);
}

/// Elastic JKR coefficient of restitution at x = V/V_s: sqrt(1 - 1/x^2), 0 (captured) for x <= 1.
KOKKOS_INLINE_FUNCTION real jkrElasticRestitution(real x) {
  if (!(x > real(1))) return real(0);
  return math::sqrt(real(1) - real(1) / (x * x));
}

/// Rayleigh time step dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (eq. 4.3) [s].
KOKKOS_INLINE_FUNCTION real rayleighTimeStep(real R, real rho, real G, real nu) {
  return real(math::pi) * R * math::sqrt(rho / G) / (real(0.1631) * nu + real(0.8766));
}

}  // namespace dem

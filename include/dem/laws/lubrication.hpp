// Viscous lubrication forces between wet bodies (dissertation sec. 2.1.1, eq. 2.2 and 2.3).
// Units: mu [Pa s], lengths [m], velocities [m/s], forces [N].
//
//  * Normal (eq. 2.2; Reynolds lubrication, printed as "F = 6 pi mu R v_n R/S"):
//        Fn = c_n v_n,   c_n = 6 pi mu R*^2 / S_eff,   v_n = overlap_rate (> 0 approaching)
//    with R* the reduced radius R_i R_j/(R_i+R_j) (sphere-plane: R*; two equal spheres give the
//    classical 3/2 pi mu R^2 v_n / S). Repulsive while approaching, attractive while separating.
//  * Tangential (eq. 2.3; Goldman, Cox & Brenner, Chem. Eng. Sci. 22 (1967) 637, sphere
//    translating parallel to a plane):
//        Ft = -c_t vt,   c_t = 6 pi mu R* ((8/15) ln(R*/S_eff) + 0.9588),   vt tangential part
//    of the relative velocity of i w.r.t. j (force on i opposes it).
//  * Acts for pairs of wet bodies with gap S = -overlap < S_max = s_max_rel R* (the source lets
//    the viscous force act while the bridge exists; this law keeps no history, so S_max is a
//    cut-off comparable to the rupture gap: default 0.1 R*, where c_n has fallen to 1 % of its
//    value at S_min). Regularised: S_eff = max(S, S_min), S_min = s_min_rel R* (default 1e-3 R*:
//    the asperity scale of glass beads, ~0.1-1 um on 1 mm, below which the lubrication film is
//    not continuous); in contact (overlap > 0) S_eff = S_min.
//  * Stability: the damping is applied in the implicit (backward-Euler) form
//        F = c v / (1 + c dt / m),   m = m* (normal) or (2/7) m* (tangential: solid spheres,
//    sliding with rolling allowed), so one step's velocity change F dt/m = v (c dt/m)/(1 + c dt/m)
//    never exceeds |v|: the damping cannot reverse the relative velocity at any gap, and for
//    c dt / m << 1 it is the explicit law. dt = 0 or m* = 0 gives the explicit law.
#pragma once
#include <vector>

#include "dem/contact.hpp"
#include "dem/model.hpp"

namespace dem {

struct Lubrication {
  static constexpr const char* name = "lubrication";
  using History = NoHistory;

  real mu = 0;            ///< fluid viscosity [Pa s]
  real s_max_rel = 0.1;   ///< cut-off gap / R*
  real s_min_rel = 1e-3;  ///< regularisation gap / R*
  unsigned wet_mask = 0;  ///< bit s: species s is wet; bit n_species: the wall is wet
  int n_species = 0;

  KOKKOS_INLINE_FUNCTION bool wetPair(int si, int sj) const {
    return ((wet_mask >> si) & 1u) && ((wet_mask >> sj) & 1u);
  }
  KOKKOS_INLINE_FUNCTION static real reducedRadius(real Ri, real Rj) {
    if (!(Rj > real(0))) return Ri;
    const real s = Ri + Rj;
    return s > real(0) ? Ri * Rj / s : real(0);
  }
  KOKKOS_INLINE_FUNCTION real range(int si, int sj, real Ri, real Rj) const {
    return wetPair(si, sj) ? s_max_rel * reducedRadius(Ri, Rj) : real(0);
  }
  /// Normal and tangential damping coefficients c_n [N s/m], c_t [N s/m] at gap S.
  KOKKOS_INLINE_FUNCTION void coefficients(real R, real S, real& cn, real& ct) const {
    const real Se = math::max(S, s_min_rel * R);
    cn = real(6 * math::pi) * mu * R * R / Se;
    ct = real(6 * math::pi) * mu * R *
         math::max(real(8) / real(15) * math::log(R / Se) + real(0.9588), real(0));
  }

  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(int si, int sj, real /*Ri*/, real /*Rj*/,
                                                 const ContactState& c, History&) const {
    const real R = c.R_star;
    const real S = -c.overlap;
    if (!wetPair(si, sj) || !(R > real(0)) || !(mu > real(0)) || !(S < s_max_rel * R) ||
        !math::isfinite(c.overlap))
      return {real(0), zero3()};
    real cn, ct;
    coefficients(R, S, cn, ct);
    const bool implicit = c.m_star > real(0) && c.dt > real(0);
    const real kn = implicit ? c.dt / c.m_star : real(0);
    const real kt = implicit ? real(3.5) * c.dt / c.m_star : real(0);  // dt / ((2/7) m*)
    const real Fn = cn * c.overlap_rate / (real(1) + cn * kn);
    const Vec3 vt = tangential(c.vt, c.n);
    const Vec3 Ft = vt * (-ct / (real(1) + ct * kt));
    return {Fn, Ft};
  }
};

/// Host builder: wet flag per species (wall flag last), viscosity and the two gap parameters.
inline Lubrication buildLubrication(double mu, const std::vector<int>& wet, bool wall_wet,
                                    double s_max_rel = 0.1, double s_min_rel = 1e-3) {
  Lubrication l;
  l.mu = real(mu);
  l.s_max_rel = real(s_max_rel);
  l.s_min_rel = real(s_min_rel);
  l.n_species = static_cast<int>(wet.size());
  l.wet_mask = 0;
  for (size_t s = 0; s < wet.size() && s < 31; ++s)
    if (wet[s]) l.wet_mask |= 1u << s;
  if (wall_wet) l.wet_mask |= 1u << l.n_species;
  return l;
}

}  // namespace dem

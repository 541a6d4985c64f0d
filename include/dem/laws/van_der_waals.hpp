// Van der Waals (Hamaker) attraction between spheres and between a sphere and a plane wall
// (dissertation sec. 2.1.2, eq. 2.4-2.7, transcript lines 396-440; H. C. Hamaker, Physica 4 (1937)
// 1058; J. N. Israelachvili, Intermolecular and Surface Forces, ch. 13). Units: A [J], lengths [m], F [N].
//
// Full Hamaker sphere-sphere force (what is implemented; -dU/dd of Hamaker's sphere-sphere energy
// U = -(A/6)[2R1R2/p + 2R1R2/q + ln(p/q)], d = R1 + R2 + S the centre distance):
//   F(S) = (32/3) A R1^3 R2^3 d / (p^2 q^2),   p = S (S + 2R1 + 2R2),  q = p + 4 R1 R2      (attractive)
// which tends to Derjaguin's F = A R*/(6 S^2) for S << R* and, for R2 -> infinity, to the sphere-plane
//   F(S) = (2/3) A R^3 / (S^2 (S + 2R)^2)  ->  A R/(6 S^2)   (S << R).
// NOTE: eq. 2.7 as printed (F = A R/(12 S^2)) is not the derivative of eq. 2.6 (W = -A R/(6S)), which
// is A R/(6 S^2); we follow eq. 2.6 / Hamaker. A wall is a plane: Rj <= 0 (concave walls use the plane).
//
// Regularisation and range:
//  * S_eff = max(S, S_min), S_min = 0.4 nm by default (the usual minimum separation, Krupp, Adv. Colloid
//    Interface Sci. 1 (1967) 111; Yang, Zou & Yu, Powder Technol. 107 (2000) 262). In contact
//    (overlap > 0) the force is the constant F(S_min): it acts in contact. Do NOT combine this with an
//    adhesive normal law (ThorntonNingNormal), whose JKR Gamma already holds the contact adhesion.
//  * Cut-off S_max = range(): F = 0 beyond. The force is tapered by the C1 smoothstep
//    w = 1 - 3x^2 + 2x^3, x = (S - S_on)/(S_max - S_on), S_on = taper_start S_max, so F is continuous.
//    The energy lost relative to the untruncated law from contact (int_{S_min}^inf F dS = A R*/(6 S_min)
//    in the Derjaguin limit) is below S_min/S_on (measured in tests/test_adhesion.cpp).
// Per-pair A from per-species constants by A_ij = sqrt(A_i A_j) (Israelachvili's combining rule).
// No history; Ft = 0.
#pragma once
#include "dem/contact.hpp"
#include "dem/model.hpp"

namespace dem {

struct VanDerWaals {
  static constexpr const char* name = "van_der_waals";
  /// Not with this normal law (include/dem/laws/registry.hpp), for this reason.
  static constexpr const char* excludes_normal = "thornton_ning";
  static constexpr const char* excludes_why =
      "the JKR surface energy of thornton_ning already holds the adhesion in contact, and this law acts in contact "
      "too (F(S_min)): the contact adhesion would be counted twice";
  static constexpr int kMaxPairs = 5;
  using History = NoHistory;

  real hamaker[kMaxPairs][kMaxPairs] = {};  ///< A per pair [J]; index n_species = wall
  real S_min = real(4e-10);                 ///< minimum separation [m]
  real S_max = real(1e-7);                  ///< cut-off gap [m]
  real taper_start = real(0.5);             ///< taper from taper_start * S_max to S_max [-]

  /// Untapered Hamaker force magnitude (attractive) at gap S >= S_min [N]; Rj <= 0: plane.
  KOKKOS_INLINE_FUNCTION static real hamakerForce(real A, real S, real Ri, real Rj) {
    if (!(Rj > real(0))) {  // sphere-plane, in units of Ri
      const real s = S / Ri;
      const real d = s * (s + real(2));
      return real(2) / real(3) * (A / Ri) / (d * d);
    }
    // Grouped as F = (32/3) A u^2 v^2 (1/R* + S/(R1 R2)), u = R1R2/p, v = R1R2/q (v <= 1/4): every
    // factor is O(1) or O(R/S), so neither precision under/overflows for any radius ratio.
    // (ordered by size so that swapping i and j gives bit-identical results)
    const real R1 = math::min(Ri, Rj), R2 = math::max(Ri, Rj);
    const real u = (R1 / S) * (R2 / (S + real(2) * (R1 + R2)));
    const real v = real(1) / ((S / R1) * ((S + real(2) * (R1 + R2)) / R2) + real(4));
    const real g = real(1) / R1 + real(1) / R2 + (S / R1) / R2;
    return real(32) / real(3) * A * (u * v) * (u * v) * g;
  }

  KOKKOS_INLINE_FUNCTION real range(int, int, real, real) const { return S_max; }

  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(int si, int sj, real Ri, real Rj, const ContactState& c,
                                                 History&) const {
    const real A = hamaker[si][sj];
    const real S = -c.overlap;
    if (!(A > real(0)) || !(S < S_max) || !(Ri > real(0))) return {real(0), zero3()};
    const real Se = math::max(S, S_min);
    real F = hamakerForce(A, Se, Ri, Rj);
    const real S_on = taper_start * S_max;
    if (S > S_on) {
      const real x = math::clamp((S - S_on) / (S_max - S_on), real(0), real(1));
      F *= real(1) - x * x * (real(3) - real(2) * x);
    }
    return {-F, zero3()};
  }
};

}  // namespace dem

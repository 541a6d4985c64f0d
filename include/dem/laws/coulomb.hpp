// Coulomb force between charged particles (dissertation eq. 2.8, transcript lines 441-455):
//   F = q_i q_j / (4 pi eps0 eps_r d^2)   along the centre line, d = R_i + R_j - overlap [m],
// repulsive (Fn > 0) for like charges, attractive for unlike ones; q [C], eps0 = 8.8541878128e-12 F/m,
// eps_r the relative permittivity of the interstitial medium (1 for air).
//
// Truncation: shifted-force form, continuous at the cut-off centre distance r_c (a parameter in
// metres, e.g. a few times the largest diameter):
//   F_sf(d) = k q_i q_j (1/d^2 - 1/r_c^2)  for d < r_c,  0 beyond  (k = 1/(4 pi eps0 eps_r)).
// Error: at distance d the pair force is low by the fraction (d/r_c)^2 (1 % at d = r_c/10); the force
// of all neglected charges beyond r_c is NOT bounded in general for a non-neutral packing (a uniform
// charge density rho_q outside r_c gives zero net force by symmetry on average, but its fluctuations and
// any macroscopic charge gradient do not vanish); the law is meant for dilute or near-neutral mixtures
// where r_c spans the screening of neighbouring opposite charges. Quantified in the tests: force
// fraction at the cut-off and the shift error. No wall interaction (no image charges): sj = n_species -> 0.
// The distance is clamped to d >= d_floor (Ri + Rj)/2 so deep overlaps cannot blow up. No history.
#pragma once
#include "dem/contact.hpp"
#include "dem/model.hpp"

namespace dem {

struct Coulomb {
  static constexpr const char* name = "coulomb";
  static constexpr int kMaxPairs = 5;
  static constexpr double eps0 = 8.8541878128e-12;  ///< vacuum permittivity [F/m]
  using History = NoHistory;

  real qq_k[kMaxPairs][kMaxPairs] = {};  ///< q_i q_j / (4 pi eps0 eps_r) per pair [N m^2]
  real r_cut = 0;                        ///< cut-off centre distance [m]
  real d_floor = real(0.5);              ///< minimum d / (Ri + Rj)
  int n_species = 1;                     ///< index of the wall (no interaction)

  KOKKOS_INLINE_FUNCTION real range(int si, int sj, real Ri, real Rj) const {
    if (sj >= n_species || si >= n_species || qq_k[si][sj] == real(0)) return real(0);
    return math::max(r_cut - Ri - Rj, real(0));
  }

  /// Untruncated Coulomb force at centre distance d [N] (> 0 repulsive).
  KOKKOS_INLINE_FUNCTION static real bare(real kqq, real d) { return kqq / (d * d); }

  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(int si, int sj, real Ri, real Rj, const ContactState& c,
                                                 History&) const {
    if (sj >= n_species || si >= n_species) return {real(0), zero3()};
    const real kqq = qq_k[si][sj];
    const real d = math::max(Ri + Rj - c.overlap, d_floor * (Ri + Rj));
    if (!(d < r_cut) || kqq == real(0)) return {real(0), zero3()};
    const real x = d / r_cut;
    return {kqq / (d * d) * (real(1) - x * x), zero3()};
  }
};

}  // namespace dem

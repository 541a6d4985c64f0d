// Pendular liquid-bridge (capillary) cohesion, tabulated from the Laplace-Young solution
// (dissertation sec. 4.3, eq. 4.15-4.25 with the contact angle theta restored; Lian, Thornton &
// Adams, J. Colloid Interface Sci. 161 (1993) 138). Units: [N], [m].
//
//  * Force: Fn = -F(S) (attractive, along +n on i), F from the stable Laplace-Young branch of the
//    pair at surface gap S = -overlap; in contact (overlap > 0) F = F(0). No tangential part
//    (viscous resistance is the Lubrication law).
//  * Life of a bridge (dissertation lines 1350-1357): it forms when two wet bodies touch
//    (overlap > 0; History::formed = 1), keeps a constant volume, acts for 0 <= S < S_c and
//    ruptures at S >= S_c (formed = 0; it re-forms only on a new contact). An unformed pair at a
//    gap feels nothing. Dry pairs (S_c = 0 in the table) never form a bridge.
//  * Tables: F/ell (N/m) on nodes q_k = k/(N-1) of the transformed gap
//        sigma = S/S_c,  t = 1 - sqrt(1 - sigma),  q = ln(1 + t/eps) / ln(1 + 1/eps),
//    where t removes the square-root fold of F(S) at S_c and q clusters nodes near S = 0; cubic
//    Hermite interpolation in q with monotone (Fritsch-Butland) node slopes. Lengths are in units
//    of the pair's R* (ell = R_i R_j/(R_i+R_j); sphere-wall: ell = R_i), so a contact whose radii
//    differ from the species' nominal ones by a common factor (liquid volume scaling with the
//    particle volume, as the source's 0.1 % rule does) reads the exact scaled force.
//  * range(si, sj, Ri, Rj) = S_c of the pair (0 for dry pairs).
//  * Conserved liquid (beyond the source; opt-in, n_levels > 0; docs/liquid.md): a bridge holds
//    its own volume V (History::volume) instead of the fixed V_0 = volume_fraction x the volume of
//    the larger body. F and S_c at phi = V / V_0 in [phi_min, 1] come from n_levels tables built
//    at phi_k = phi_min^(1 - k/(n_levels-1)) (same q map, same nodes), read at the same sigma =
//    S / S_c(phi) and blended linearly in ln(phi); S_c(phi) is blended the same way. At phi = 1
//    the result is the fixed-volume table's, bit for bit. The law only reads V and reports the
//    events: a touching pair without a bridge becomes kPending, a bridge that ruptures becomes
//    kRuptured with its volume kept; the liquid pass (kernels/liquid.hpp) gives a pending pair
//    its volume from the partners' films and returns a ruptured bridge's volume to them.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/contact.hpp"
#include "dem/model.hpp"

namespace dem {

/// Monotone cubic Hermite interpolation of n >= 2 node values f(k) with node slopes d(k) (per unit
/// index) at the fractional index u in [0, n-1] (clamped); f and d are callables.
template <class Fv, class Dv>
KOKKOS_FORCEINLINE_FUNCTION real hermiteAt(const Fv& f, const Dv& d, int n, real u) {
  u = math::clamp(u, real(0), real(n - 1));
  int k = static_cast<int>(math::floor(u));
  if (k > n - 2) k = n - 2;
  const real s = u - real(k), s2 = s * s, s3 = s2 * s;
  return (real(2) * s3 - real(3) * s2 + real(1)) * f(k) + (s3 - real(2) * s2 + s) * d(k) +
         (real(-2) * s3 + real(3) * s2) * f(k + 1) + (s3 - s2) * d(k + 1);
}

/// Monotone cubic Hermite lookup on a table of n values f and node slopes d (per unit index),
/// at the fractional index u in [0, n-1] (clamped).
KOKKOS_FORCEINLINE_FUNCTION real hermiteLookup(const real* f, const real* d, int n, real u) {
  if (n < 2) return n == 1 ? f[0] : real(0);
  return hermiteAt([f](int k) { return f[k]; }, [d](int k) { return d[k]; }, n, u);
}

struct CapillaryBridge {
  static constexpr const char* name = "capillary";

  struct History {
    real formed;  ///< 1 while a bridge exists, else 0 (conserved liquid also: kPending, kRuptured)
    real volume;  ///< conserved liquid: the bridge's liquid volume [m^3] (0 with the fixed volume)
    KOKKOS_INLINE_FUNCTION void flip() {}
  };
  /// Conserved liquid: a touching pair without a bridge, waiting for liquid from the films.
  static constexpr real kPending = real(2);
  /// Conserved liquid: a bridge ruptured in this force pass; its volume goes back to the films.
  static constexpr real kRuptured = real(-1);

  /// Row layout of `table` (one row per ordered pair a*(n_species+1)+b, the last index = wall):
  /// [0] S_c/ell, [1] eps, [2] 1/ln(1+1/eps), [3] reserved, [4, 4+N) F/ell [N/m], [4+N, 4+2N) slopes.
  static constexpr int kHeader = 4;
  int n_species = 0;
  int n_nodes = 0;
  Kokkos::View<real**, Kokkos::LayoutRight> table;

  // Conserved liquid (n_levels = 0: the source's fixed volume). Row r * n_levels + k of `levels`:
  // [0] S_c/ell at phi_k, [1, 1+N) F/ell [N/m], [1+N, 1+2N) slopes; k = n_levels - 1 is phi = 1.
  int n_levels = 0;
  real volume_fraction = 0;  ///< V_0 / volume of the larger body
  real phi_min = 0;          ///< smallest bridge volume / V_0 tabulated (a smaller one does not form)
  real inv_log_phi_min = 0;  ///< 1 / ln(phi_min)
  Kokkos::View<real**, Kokkos::LayoutRight> levels;

  KOKKOS_INLINE_FUNCTION int row(int si, int sj) const { return si * (n_species + 1) + sj; }
  KOKKOS_INLINE_FUNCTION bool conserved() const { return n_levels > 0; }
  /// V_0 of the pair: volume_fraction x the volume of the larger body (Rj <= 0: a plane, R_i).
  KOKKOS_INLINE_FUNCTION real targetVolume(real Ri, real Rj) const {
    const real R = Rj > Ri ? Rj : Ri;
    return volume_fraction * real(4.188790204786390984616857844372670512) * R * R * R;
  }

  /// Pair length unit ell = R_i R_j / (R_i + R_j); Rj <= 0 means a plane wall (ell = R_i).
  KOKKOS_INLINE_FUNCTION static real lengthUnit(real Ri, real Rj) {
    if (!(Rj > real(0))) return Ri;
    const real s = Ri + Rj;
    return s > real(0) ? Ri * Rj / s : real(0);
  }

  KOKKOS_INLINE_FUNCTION real range(int si, int sj, real Ri, real Rj) const {
    const real ell = lengthUnit(Ri, Rj);
    return ell > real(0) ? table(row(si, sj), 0) * ell : real(0);
  }

  /// Bridge force magnitude F (attractive > 0) at gap S for the pair row r and length unit ell.
  KOKKOS_FORCEINLINE_FUNCTION real bridgeForce(int r, real ell, real S) const {
    const real sc = table(r, 0);
    const real sigma = math::clamp(S / (sc * ell), real(0), real(1));
    const real t = real(1) - math::sqrt(real(1) - sigma);
    const real q = math::log(real(1) + t / table(r, 1)) * table(r, 2);
    const real* f = &table(r, kHeader);
    return ell * hermiteLookup(f, f + n_nodes, n_nodes, q * real(n_nodes - 1));
  }

  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(int si, int sj, real Ri, real Rj,
                                                 const ContactState& c, History& h) const {
    if (n_levels > 0) return forceConserved(si, sj, Ri, Rj, c, h);
    const int r = row(si, sj);
    const real ell = c.R_star;
    const real sc = table(r, 0);
    if (!(sc > real(0)) || !(ell > real(0)) || !math::isfinite(c.overlap)) {
      h = History{};
      return {real(0), zero3()};
    }
    const real S = -c.overlap;
    if (c.overlap > real(0)) {
      h.formed = real(1);  // (re-)formed or kept by the contact
    } else if (!(h.formed > real(0)) || !(S < sc * ell)) {
      h = History{};  // never formed, or ruptured
      return {real(0), zero3()};
    }
    return {-bridgeForce(r, ell, math::max(S, real(0))), zero3()};
  }

  /// force() with the fixed volume, without branches, for the vectorised pair pass: every path is
  /// computed and the result selected, with the arithmetic force() uses on the path it takes. In
  /// two halves around the law's one logarithm (no vectorised logarithm is the scalar one bit for
  /// bit): fastBegin() updates `h` as force() does and returns the argument of the logarithm;
  /// the caller takes log() of it, and fastEnd() gives force()'s Fn. Conserved liquid has no
  /// fast form (forceConserved()), nor a table of fewer than two nodes.
  struct FastBridge {
    real log_arg;  ///< 1 + t / eps
    real ell;      ///< the pair's length unit (R*)
    real alive;    ///< 1 where force() gives a bridge force, else 0
    int r;         ///< the pair's table row
  };
  KOKKOS_FORCEINLINE_FUNCTION FastBridge fastBegin(int si, int sj, const ContactState& c, History& h) const {
    const int r = row(si, sj);
    const real ell = c.R_star;
    const real sc = table(r, 0);
    const bool valid = (sc > real(0)) & (ell > real(0)) & math::isfinite(c.overlap);
    const real S = -c.overlap;
    const bool touching = c.overlap > real(0);
    const bool alive = valid & (touching | ((h.formed > real(0)) & (S < sc * ell)));
    h.formed = alive ? (touching ? real(1) : h.formed) : real(0);  // force(): formed, kept, or reset
    h.volume = alive ? h.volume : real(0);
    const real sigma = math::clamp(math::max(S, real(0)) / (sc * ell), real(0), real(1));
    const real t = real(1) - math::sqrt(real(1) - sigma);
    return {real(1) + t / table(r, 1), ell, alive ? real(1) : real(0), r};
  }
  /// force()'s Fn from fastBegin()'s result and log(b.log_arg).
  KOKKOS_FORCEINLINE_FUNCTION real fastEnd(const FastBridge& b, real log_of_arg) const {
    const bool alive = b.alive != real(0);
    const real q = log_of_arg * table(b.r, 2);
    // The table read through the View, not through a pointer per slot (the vectoriser gathers
    // from one base only). No bridge: node 0, whatever the argument was, so the look-up stays in.
    // (No copy of the View either: its reference count is a call the vectoriser cannot take.)
    const int r = b.r, n = n_nodes;
    const real F = b.ell * hermiteAt([&](int k) { return table(r, kHeader + k); },
                                     [&](int k) { return table(r, kHeader + n + k); }, n,
                                     alive ? q * real(n - 1) : real(0));
    return alive ? -F : real(0);
  }

  /// A bridge of volume h.volume (conserved liquid); see the header.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce forceConserved(int si, int sj, real Ri, real Rj, const ContactState& c,
                                                          History& h) const {
    const int r = row(si, sj);
    const real ell = c.R_star;
    const bool bridged = h.formed == real(1);
    if (!bridged || !(table(r, 0) > real(0)) || !(ell > real(0)) || !math::isfinite(c.overlap)) {
      if (bridged) {
        h.formed = kRuptured;  // a state with no bridge: the liquid goes back
      } else {
        h.formed = c.overlap > real(0) && table(r, 0) > real(0) ? kPending : real(0);
        h.volume = real(0);
      }
      return {real(0), zero3()};
    }
    const real nl = real(n_levels - 1);
    const real phi = h.volume / targetVolume(Ri, Rj);
    const real u = math::clamp(nl * (real(1) - math::log(phi) * inv_log_phi_min), real(0), nl);
    int k = static_cast<int>(math::floor(u));
    if (k > n_levels - 2) k = n_levels - 2;
    const real wt = u - real(k);
    const real* lo = &levels(r * n_levels + k, 0);
    const real* hi = &levels(r * n_levels + k + 1, 0);
    const real sc = (real(1) - wt) * lo[0] + wt * hi[0];
    const real S = -c.overlap;
    if (!(c.overlap > real(0)) && !(S < sc * ell)) {
      h.formed = kRuptured;
      return {real(0), zero3()};
    }
    const real sigma = math::clamp(math::max(S, real(0)) / (sc * ell), real(0), real(1));
    const real t = real(1) - math::sqrt(real(1) - sigma);
    const real q = math::log(real(1) + t / table(r, 1)) * table(r, 2) * real(n_nodes - 1);
    const real f_lo = hermiteLookup(lo + 1, lo + 1 + n_nodes, n_nodes, q);
    const real f_hi = hermiteLookup(hi + 1, hi + 1 + n_nodes, n_nodes, q);
    return {-ell * ((real(1) - wt) * f_lo + wt * f_hi), zero3()};
  }
};

}  // namespace dem

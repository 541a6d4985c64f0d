// Thornton (1997) elastic-perfectly-plastic normal contact, no adhesion (dissertation eq. 4.4-4.10;
// C. Thornton, "Coefficient of restitution for collinear collisions of elastic-perfectly plastic
// spheres", J. Appl. Mech. 64 (1997) 383-386). Units: overlap [m], pressures [Pa], force [N].
//
//  * Elastic loading (Hertz, eq. 4.4-4.5): F = (4/3) E* sqrt(R*) alpha^{3/2} while the Hertz peak
//    pressure p0 = 2 E* a / (pi R*) (a = sqrt(R* alpha)) is below the yield pressure p_y
//    (PairMaterial::yield_stress). Yield at
//        alpha_y = (pi p_y / (2 E*))^2 R*,    F_y = (4/3) E* sqrt(R*) alpha_y^{3/2}.
//  * Plastic loading (eq. 4.8):  F = F_y + k_y (alpha - alpha_y),  k_y = (3/2) F_y/alpha_y = pi p_y R*
//    (the Hertz tangent at yield, so F and dF/dalpha are continuous there).
//  * Unloading / reloading below alpha_max: elastic Hertz on the enlarged radius (eq. 4.10)
//        R_p = R* (F_y/F_max) ((2 F_max + F_y)/(3 F_y))^{3/2},
//        F   = (4/3) E* sqrt(R_p) (alpha - alpha_p)^{3/2},
//    where F(alpha_max) = F_max fixes alpha_p. In closed form, with f = F_max/F_y,
//        alpha_max - alpha_p = alpha_y f sqrt(3/(2f+1))
//    (insert R_p in (F_max/((4/3)E* sqrt(R_p)))^{2/3}). NOTE: eq. 4.9 as printed in the
//    transcript (F = F_max - k_n sqrt(R)(alpha_max - alpha)^{3/2}) is a known defect and is not used.
//  * F = 0 for alpha_p >= alpha > 0 (the contact has opened but remembers its plastic state);
//    alpha <= 0 ends the contact and clears the history. yield_stress == 0 gives pure Hertz.
#pragma once
#include "dem/contact.hpp"
#include "dem/laws/hertz.hpp"

namespace dem {

/// Thornton's yield overlap alpha_y = (pi p_y / (2 E*))^2 R* [m].
KOKKOS_FORCEINLINE_FUNCTION real thorntonYieldOverlap(real E_star, real R_star, real p_y) {
  return math::sq(real(math::pi) * p_y / (real(2) * E_star)) * R_star;
}

struct ThorntonNormal {
  static constexpr const char* name = "thornton";
  static constexpr bool plastic = true;  ///< needs the species' yield_stress

  /// Plastic state of one contact. All zero = virgin contact. No vector parts: flip() is a no-op.
  struct History {
    real alpha_max;  ///< largest overlap reached [m]
    real F_max;      ///< force at alpha_max [N]
    real R_p;        ///< unloading radius (eq. 4.10) [m]; R* while the contact has not yielded
    real alpha_p;    ///< plastic overlap: unloading curve reaches F = 0 there [m]
    KOKKOS_FORCEINLINE_FUNCTION void flip() {}
  };

  /// Normal force magnitude on i along -n [N]; updates `h`.
  KOKKOS_FORCEINLINE_FUNCTION real force(const PairMaterial& m, const ContactState& c, History& h) const {
    const real alpha = c.overlap;
    if (!(alpha > real(0))) {  // out of contact: contact ended, plastic state cleared
      h = History{real(0), real(0), real(0), real(0)};
      return real(0);
    }
    const real kn = hertzStiffness(m.E_star, c.R_star);
    if (!(m.yield_stress > real(0))) return kn * math::pow32(alpha);  // pure Hertz

    if (alpha >= h.alpha_max) {  // on the virgin loading curve
      const real alpha_y = thorntonYieldOverlap(m.E_star, c.R_star, m.yield_stress);
      real F;
      if (alpha <= alpha_y) {
        F = kn * math::pow32(alpha);
        h.R_p = c.R_star;
        h.alpha_p = real(0);
      } else {
        const real F_y = kn * math::pow32(alpha_y);
        F = F_y + real(math::pi) * m.yield_stress * c.R_star * (alpha - alpha_y);
        const real f = F / F_y;                    // >= 1
        const real g = (real(2) * f + real(1)) / real(3);  // >= 1
        h.R_p = c.R_star * (g / f) * math::sqrt(g);  // eq. 4.10, ordered against overflow
        h.alpha_p = alpha - alpha_y * f / math::sqrt(g);  // alpha_max - alpha_y f sqrt(3/(2f+1))
      }
      h.alpha_max = alpha;
      h.F_max = F;
      return F;
    }
    // Unloading or elastic reloading below alpha_max; open (F = 0) once alpha <= alpha_p.
    const real elastic = alpha - h.alpha_p;
    if (!(elastic > real(0))) return real(0);
    return hertzStiffness(m.E_star, h.R_p) * math::pow32(elastic);
  }

  /// force() without branches, for the vectorised pair pass: every path is computed and the
  /// result selected (same arithmetic as force() on the path it takes). Never fails.
  KOKKOS_FORCEINLINE_FUNCTION real forceFast(const PairMaterial& m, const ContactState& c, History& h,
                                             FastStatus&) const {
    const real alpha = c.overlap;
    const bool in = alpha > real(0);
    const bool plastic_model = m.yield_stress > real(0);
    const real kn = hertzStiffness(m.E_star, c.R_star);
    const real F_el = kn * math::pow32(alpha);
    // Virgin loading curve (alpha >= alpha_max): elastic below alpha_y, plastic above.
    const real alpha_y = thorntonYieldOverlap(m.E_star, c.R_star, m.yield_stress);
    const bool yielded = !(alpha <= alpha_y);
    const real F_y = kn * math::pow32(alpha_y);
    const real F_pl = F_y + real(math::pi) * m.yield_stress * c.R_star * (alpha - alpha_y);
    const real f = F_pl / (yielded ? F_y : real(1));
    const real g = (real(2) * f + real(1)) / real(3);
    const real sg = math::sqrt(g);
    const real F_load = yielded ? F_pl : F_el;
    const real Rp_load = yielded ? c.R_star * (g / f) * sg : c.R_star;
    const real ap_load = yielded ? alpha - alpha_y * f / sg : real(0);
    // Unloading / reloading below alpha_max.
    const real elastic = alpha - h.alpha_p;
    const real F_un = elastic > real(0) ? hertzStiffness(m.E_star, h.R_p) * math::pow32(elastic) : real(0);
    const bool loading = alpha >= h.alpha_max;
    const bool update = in & plastic_model & loading;
    const real F = !in ? real(0) : (!plastic_model ? F_el : (loading ? F_load : F_un));
    h.alpha_max = update ? alpha : (in ? h.alpha_max : real(0));
    h.F_max = update ? F_load : (in ? h.F_max : real(0));
    h.R_p = update ? Rp_load : (in ? h.R_p : real(0));
    h.alpha_p = update ? ap_load : (in ? h.alpha_p : real(0));
    return F;
  }
};

}  // namespace dem

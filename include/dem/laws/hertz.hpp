// Hertz elastic normal contact (dissertation eq. 4.4-4.7; Hertz 1882, Johnson 1985 ch. 4):
//   Fn = k_n alpha^{3/2},  k_n = (4/3) E* sqrt(R*)                               [N]
// with alpha the overlap [m], E* [Pa] (eq. 4.6) and R* [m] (eq. 4.7). Repulsive only; returns 0
// for alpha <= 0. Keeps no history.
#pragma once
#include "dem/contact.hpp"

namespace dem {

/// Hertz normal stiffness k_n = (4/3) E* sqrt(R*) (eq. 4.5) [N/m^{3/2}].
KOKKOS_FORCEINLINE_FUNCTION real hertzStiffness(real E_star, real R_star) {
  return real(4) / real(3) * E_star * math::sqrt(R_star);
}

struct HertzNormal {
  using History = NoHistory;
  static constexpr const char* name = "hertz";

  /// Normal force magnitude on i along -n [N] (eq. 4.4).
  KOKKOS_FORCEINLINE_FUNCTION real force(const PairMaterial& m, const ContactState& c, History&) const {
    if (!(c.overlap > real(0))) return real(0);
    return hertzStiffness(m.E_star, c.R_star) * math::pow32(c.overlap);
  }
  /// The same law without branches (selects only), for the vectorised pair pass; never fails.
  KOKKOS_FORCEINLINE_FUNCTION real forceFast(const PairMaterial& m, const ContactState& c, History&, FastStatus&) const {
    const real F = hertzStiffness(m.E_star, c.R_star) * math::pow32(c.overlap);
    return c.overlap > real(0) ? F : real(0);
  }
};

}  // namespace dem

// The simulation box: bounds and which axes are periodic (minimum-image convention).
#pragma once
#include "dem/math.hpp"
#include "dem/vec3.hpp"

namespace dem {

struct Domain {
  double lo[3] = {0, 0, 0};
  double hi[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};

  KOKKOS_FORCEINLINE_FUNCTION double length(int d) const { return hi[d] - lo[d]; }

  /// Minimum-image separation vector b - a.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 separation(const double a[3], const double b[3]) const {
    double d[3];
    for (int k = 0; k < 3; ++k) {
      d[k] = b[k] - a[k];
      if (periodic[k]) {
        // Positions are wrapped at every neighbour rebuild and move less than the skin between
        // rebuilds, so one image shift suffices (no division); far images fall back to floor.
        const double L = hi[k] - lo[k], h = 0.5 * L;
        if (d[k] > h) d[k] -= L;
        else if (d[k] < -h) d[k] += L;
        if (d[k] > h || d[k] < -h) d[k] -= L * math::floor(d[k] / L + 0.5);
      }
    }
    return {real(d[0]), real(d[1]), real(d[2])};
  }

  /// Wrap a coordinate into [lo, hi) along periodic axes.
  KOKKOS_FORCEINLINE_FUNCTION double wrap(int k, double xk) const {
    if (!periodic[k]) return xk;
    const double L = hi[k] - lo[k];
    double r = xk - L * math::floor((xk - lo[k]) / L);
    if (r >= hi[k]) r -= L;  // guard the rounding edge case
    return r;
  }
};

}  // namespace dem

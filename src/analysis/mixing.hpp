// Mixing indices derived from the cell statistics of segregationStats (src/analysis.hpp). Host only.
#pragma once
#include <limits>

#include "analysis.hpp"

namespace dem {

/// Lacey's mixing index (Lacey, J. Appl. Chem. 4 (1954) 257), from the same cells as Li's IS:
///     M = (s0^2 - s^2) / (s0^2 - sR^2),
/// s^2 = is_li^2 (the sample variance of the cell concentrations, eq. 6.11 squared), s0^2 =
/// C(1 - C) the fully segregated variance, sR^2 = C(1 - C) random_floor^2 the variance of a
/// random mixture with the same cell contents. 0 = segregated, ~1 = random; NaN when undefined.
inline double laceyIndex(const SegregationStats& s) {
  const double s0 = s.c_global * (1 - s.c_global);
  const double sr = s0 * s.random_floor * s.random_floor;
  if (!(s0 > sr) || s.cells_used < 2) return std::numeric_limits<double>::quiet_NaN();
  return (s0 - s.is_li * s.is_li) / (s0 - sr);
}

}  // namespace dem

// Mixing indices derived from the cell statistics of segregationStats (src/analysis.hpp). Host only.
#pragma once
#include <cmath>
#include <limits>

#include "analysis.hpp"

namespace dem {

/// Lacey's mixing index (Lacey, J. Appl. Chem. 4 (1954) 257), from the same cells as the IS:
///     M = (s0^2 - s^2) / (s0^2 - sR^2),
/// s^2 = (1/N) sum (C_i - Cbar)^2 the variance of the cell concentrations, s0^2 = Cbar (1 - Cbar)
/// the fully segregated one, sR^2 = s0^2 random_floor^2 that of a random mixture with the same cell
/// contents. With the normalised IS (is^2 = s^2 / s0^2) this is M = (1 - is^2) / (1 - floor^2):
/// 0 when every cell is pure, ~1 for a random mixture; NaN when undefined.
inline double laceyIndex(const SegregationStats& s) {
  const double f2 = s.random_floor * s.random_floor;
  if (!(f2 < 1) || s.cells_used < 2 || !std::isfinite(s.is)) return std::numeric_limits<double>::quiet_NaN();
  return (1 - s.is * s.is) / (1 - f2);
}

}  // namespace dem

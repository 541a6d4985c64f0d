// Radial segregation in a tumbler (host only): the small species' concentration against distance
// from the centre of the bed's circulation, the measure of the segregated "core" (Li 2005 sec. 6.4:
// small particles gather in the core, large ones at the periphery).
//
// Centre of circulation: the midpoint of the free-surface chord (freeSurface(), src/analysis.hpp).
// In the rolling regime the bed turns about a point on its surface near the chord's middle; the
// particles below the surface line are binned by their distance from it in rings of width `bin`
// (default: one large diameter). c = volume concentration of the small species (sum r^3) per ring.
#pragma once
#include <vector>

namespace dem {

struct RadialProfile {
  bool ok = false;                 ///< false when the surface cannot be fitted
  double cx = 0, cy = 0;           ///< centre of circulation [m]
  std::vector<double> r_mid;       ///< ring centres [m]
  std::vector<double> c_small;     ///< small-species volume concentration per ring (NaN when empty)
  std::vector<int> count;          ///< particles per ring
};

/// `small_species` is the species index whose concentration is reported.
RadialProfile radialProfile(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& radius, const std::vector<int>& species,
                            double drum_radius, int small_species, double bin);

}  // namespace dem

// The tumbler's flowing layer (host only): the streamwise velocity profile across the bed along the
// line through the centre of circulation normal to the free surface, the surface velocity and the
// flowing-layer thickness, as experimentalists report them (Orpe & Khakhar, J. Fluid Mech. 571
// (2007) 1; Jain, Ottino & Lueptow, Phys. Fluids 14 (2002) 572).
//
// Definitions (the drum axis is z, the cross-section is the x-y plane):
// - Free surface: the line y = a + b x fitted by freeSurface() (src/analysis.hpp) through the tops
//   of the highest particles; centre of circulation C = the midpoint of its chord in the drum (the
//   point src/analysis/profile.hpp uses too).
// - Streamwise direction s: the unit vector along the surface pointing DOWNHILL in the sense the
//   drum drives the flow. A drum turning counter-clockwise about +z (omega > 0) lifts the bed on its
//   +x side, so the layer flows towards -x: s = -(1, b)/sqrt(1 + b^2); omega < 0 gives +(1, b)/...
//   Depth of a point p: its distance below the surface line, d = (p - C) . m with the inward
//   normal m = (b, -1)/sqrt(1 + b^2).
// - Profile: the particles whose centres lie in the strip |(p - C) . t| <= half_width about the
//   normal line through C (t = (1, b)/sqrt(1 + b^2)), at depth d >= 0 (centres above the surface
//   line, saltating particles, are left out), binned in depth bins [k bin, (k + 1) bin) of one
//   large diameter by default. Per bin: u_k = the mean over its particles of the streamwise
//   velocity v . s (each particle counts once, whatever its size) at the bins' mean depth d_k.
// - Surface velocity: u_0, the streamwise velocity of the top bin.
// - Flowing-layer thickness delta: the depth at which u changes sign, from positive (flowing
//   downhill) to non-positive (the bed below, turning with the drum, moves uphill at the
//   normal line): the first pair of consecutive non-empty bins with u_k > 0 >= u_{k+1}, linearly
//   interpolated between (d_k, u_k) and (d_{k+1}, u_{k+1}): the standard u = 0 definition of the
//   interface between the flowing layer and the solid-body region (Orpe & Khakhar 2007, sec. 3).
//   NaN when the top bin does not flow downhill (u_0 <= 0) or u never changes sign.
#pragma once
#include <vector>

#include "analysis.hpp"

namespace dem {

struct FlowProfile {
  bool ok = false;                ///< false when the surface cannot be fitted or the strip is empty
  double cx = 0, cy = 0;          ///< centre of circulation [m]
  double sx = 0, sy = 0;          ///< streamwise unit vector (downhill)
  std::vector<double> depth;      ///< mean depth of each bin's particles [m] (NaN when empty)
  std::vector<double> u;          ///< mean streamwise velocity per bin [m/s] (NaN when empty)
  std::vector<int> count;         ///< particles per bin
  double surface_velocity = 0;    ///< u of the top bin [m/s] (NaN when empty)
  double thickness = 0;           ///< flowing-layer thickness [m] (NaN when no sign change)
};

/// The profile about a given surface: the line of slope b through the centre of circulation (cx, cy).
/// `omega` is the drum's angular velocity about +z (only its sign is used; 0 counts as > 0).
/// Throws std::invalid_argument for bin <= 0, half_width <= 0 or mismatched lengths.
FlowProfile flowProfileAbout(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& vx, const std::vector<double>& vy, double b,
                             double cx, double cy, double omega, double bin, double half_width);

/// The profile of a tumbler bed: the surface from freeSurface(), C its chord midpoint. Particles
/// outside the drum are ignored by the surface fit. `bin` and `half_width`: one large diameter each
/// in the tumbler driver.
FlowProfile flowProfile(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& vx,
                        const std::vector<double>& vy, const std::vector<double>& radius, double drum_radius,
                        double omega, double bin, double half_width);

}  // namespace dem

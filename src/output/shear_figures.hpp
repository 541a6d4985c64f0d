// PNG figures of the shear cell (cairo, host only): a side view of the slab, as the source's
// photographs through the transparent outer wall (Li 2005 figs 25-27, left), and its height
// profiles (figs 25-27, right). Frame and state: src/analysis/shear.hpp.
#pragma once
#include <string>
#include <vector>

#include "analysis/shear.hpp"

namespace dem {

/// Side view PNG: x in [0, L] horizontal, y vertical, one scale for both, the picture at most
/// max_px pixels on its longer side (and 64 on its shorter). Particles are projected along z and
/// drawn as filled circles of their true radius, farthest first (the viewer sits at +z) and darkened
/// by up to 35 % with depth as drawDrumCrossSection does; bed particles (state.bed != 0) in
/// speciesColour(species), floor and lid beads in grey. x is periodic: centres are wrapped into
/// [0, L) and a sphere cut by x = 0 or x = L is drawn on both sides, clipped to the cell. The floor
/// y = 0 and the lid plane y = H are drawn as lines across the cell; `title` at the top. Needs x, y,
/// z, radius, species, bed (vx unused). Throws std::invalid_argument naming the argument (length,
/// height <= 0, max_px < 200, arrays of different lengths), std::runtime_error when cairo fails.
void drawShearCellSideView(const std::string& path, const ShearState& state, const ShearCellGeometry& cell,
                           const std::string& title, int max_px = 1200);

/// One named profile of the profile plot ("dry", "wet, small hydrophilic", "t = 30 s").
struct NamedShearProfile {
  std::string name;
  ShearProfiles profile;
};

enum class ShearProfileQuantity {
  Concentration,  ///< c_small / c_overall (horizontal) against y / H (vertical): figs 25-27 right
  Velocity,       ///< u / U (horizontal) against y / H (vertical)
  Both,           ///< the two side by side in one PNG (concentration left), under `title`
};

/// Profile plot PNG (plotSeries of src/output/images.hpp, the quantity as x and y / H as y, so that
/// height is the vertical axis as the source plots it), one curve per named profile; empty bins
/// break the curve. In a velocity plot a profile with lid_speed 0 (u/U undefined: a profile taken
/// before the lid moves) keeps its legend entry and colour but draws nothing. Both: each panel is written by plotSeries to a temporary PNG
/// beside `path` ("<path>.tmp-c.png", "<path>.tmp-u.png", removed afterwards) and the two joined by
/// writeMontage (src/output/montage.hpp). Throws std::invalid_argument: no profiles, a profile
/// (named in the message) with bins < 1, height <= 0 or arrays of different lengths, a velocity plot
/// in which no profile has lid_speed != 0; std::runtime_error when cairo fails.
void plotShearProfiles(const std::string& path, const std::string& title,
                       const std::vector<NamedShearProfile>& profiles,
                       ShearProfileQuantity quantity = ShearProfileQuantity::Both);

}  // namespace dem

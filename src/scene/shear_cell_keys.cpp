// [shear_cell] (kind = "shear_cell"): its keys, defaults and ranges, and the checks that tie them
// to the species and [run]. The frame and the meaning of every key are in src/scene.hpp
// (ShearCellSpec) and docs/scene-format.md.
#include <algorithm>
#include <cmath>
#include <string>

#include "scene.hpp"
#include "scene/reader.hpp"
#include "scene/validate.hpp"

namespace dem::scene_detail {

const Keys kShearCellKeys = {"length",       "width",         "side_walls",       "bed_height",
                             "initial",      "lid_speed",     "rps",              "mean_radius",
                             "lid_mass_per_area", "lid_pressure", "lid_damping",  "load_ramp",
                             "settle_time",  "speed_ramp",    "approach_speed",   "mold_radius",   "mold_coverage",    "profile_bins",
                             "segregation_cells", "until_stationary", "max_duration"};

namespace {

/// Exactly one of lid_speed (m/s) or rps (rev/s, with mean_radius > 0; U = 2 pi mean_radius rps).
void readLidSpeed(ShearCellSpec& sc, const Reader& r) {
  const bool speed = r.has("lid_speed"), rps = r.has("rps");
  const std::string one_of = "give exactly one of shear_cell.lid_speed (m/s) or shear_cell.rps (rev/s, with "
                             "shear_cell.mean_radius; lid_speed = 2 pi mean_radius rps)";
  if (speed && rps) r.reject("rps", "shear_cell.lid_speed is given too; " + one_of);
  if (!speed && !rps)
    r.missing("lid_speed", "a number >= 0 m/s (the lid's streamwise speed), or instead shear_cell.rps "
                           "(rev/s) with shear_cell.mean_radius (m)");
  if (speed) {
    if (r.has("mean_radius"))
      r.reject("mean_radius", "only used with shear_cell.rps (lid_speed = 2 pi mean_radius rps); remove it "
                              "when shear_cell.lid_speed is given");
    sc.lid_speed = r.real("lid_speed", kNonNegative, "m/s");
    return;
  }
  sc.rps = r.real("rps", kNonNegative, "rev/s");
  if (!r.has("mean_radius"))
    r.missing("mean_radius", "a number > 0 m when shear_cell.rps is given (lid_speed = 2 pi mean_radius rps)");
  sc.mean_radius = r.real("mean_radius", kPositive, "m");
  sc.lid_speed = 2 * kPi * sc.mean_radius * sc.rps;
}

/// run.gravity = [0, -g, 0] with g >= 0: the shear cell's vertical is y.
void checkGravity(const RunSpec& rs, const Reader& run) {
  const auto& g = rs.gravity;
  if (g[0] == 0 && g[2] == 0 && g[1] <= 0) return;
  const std::string why =
      "kind = \"shear_cell\" needs gravity along -y, [0, -g, 0] with g >= 0 and x, z exactly 0 (the shear "
      "cell's vertical is y: x is streamwise, z across the gap)";
  if (run.has("gravity")) run.reject("gravity", why);
  run.fail("gravity", why);  // not reachable: the default [0, -9.81, 0] passes
}

}  // namespace

void validateShearCell(Scene& s, const toml::table* t, const Reader& top, const Reader& run) {
  Reader r(s.source, t, "shear_cell");
  r.onlyKeys(kShearCellKeys);
  ShearCellSpec& sc = s.shear;
  sc.length = r.real("length", kPositive, "m");
  sc.width = r.real("width", kPositive, "m");
  {
    const Keys walls = {"planes", "periodic"};
    sc.side_walls = walls[r.choice("side_walls", walls, 0)];
  }
  sc.bed_height = r.real("bed_height", kPositive, "m");
  {
    const Keys modes = {"layered", "mixed"};
    sc.initial = modes[r.choice("initial", modes, 0)];
  }
  readLidSpeed(sc, r);
  sc.lid_mass_per_area = r.real("lid_mass_per_area", kNonNegative, "kg/m^2");
  sc.lid_pressure = r.real("lid_pressure", kNonNegative, "Pa", 0.0);
  sc.lid_damping = r.real("lid_damping", kNonNegative, "1/s", 0.0);
  sc.load_ramp = r.real("load_ramp", kNonNegative, "s", 0.0);
  sc.settle_time = r.real("settle_time", kNonNegative, "s", 0.0);
  sc.speed_ramp = r.real("speed_ramp", kNonNegative, "s", 0.0);
  sc.approach_speed = r.real("approach_speed", kNonNegative, "m/s (0 = the lid is dropped freely)", sc.approach_speed);
  sc.mold_radius = r.real("mold_radius", kNonNegative, "m (0 = the largest species radius)", 0.0);
  sc.mold_coverage = r.real("mold_coverage", interval(0, true, 0.9, false), "(projected area fraction)",
                            sc.mold_coverage);
  sc.profile_bins = static_cast<int>(r.integer("profile_bins", 0, 10000, 0));
  sc.segregation_cells = static_cast<int>(r.integer("segregation_cells", 0, 100000, 0));
  sc.until_stationary = r.boolean("until_stationary", false);
  const double duration = s.run.duration;
  if (sc.until_stationary) {  // the cap: required, beyond the minimum run
    if (!r.has("max_duration"))
      r.missing("max_duration", "a number > run.duration (s) when shear_cell.until_stationary = true");
    sc.max_duration = r.real("max_duration", kPositive, "s");
    if (!(sc.max_duration > duration))
      r.reject("max_duration", "must be > run.duration = " + shortestDouble(duration) +
                                   " s (the shearing goes on past run.duration until stationary, up to this cap)");
  } else if (r.has("max_duration")) {
    r.reject("max_duration", "only used with shear_cell.until_stationary = true (set it, or remove max_duration)");
  }

  checkGravity(s.run, run);
  checkSpeciesMix(s, top, "shear_cell");
  double rmax = 0;
  for (const auto& sp : s.species) rmax = std::max(rmax, sp.radius);
  const double dmax = 2 * rmax;
  if (sc.mold_radius == 0) sc.mold_radius = rmax;

  // The limits hold to within rounding: length = 0.009 passes with 3 diameters of 3 mm (0.009000000000000001).
  auto below = [](double v, double limit) { return v < limit * (1 - 1e-12); };
  const std::string cells = " (the periodic cell list needs at least 3 cells along ";
  if (below(sc.length, 3 * dmax))
    r.reject("length", "must be >= 3 largest particle diameters = " + shortestDouble(3 * dmax) + " m" + cells +
                           "x, the streamwise axis)");
  if (sc.side_walls == "periodic" && below(sc.width, 3 * dmax))
    r.reject("width", "must be >= 3 largest particle diameters = " + shortestDouble(3 * dmax) +
                          " m with shear_cell.side_walls = \"periodic\"" + cells + "z)");
  if (sc.side_walls == "planes" && below(sc.width, 2 * dmax))
    r.reject("width", "must be >= 2 largest particle diameters = " + shortestDouble(2 * dmax) +
                          " m with shear_cell.side_walls = \"planes\" (the gap between the side walls)");
  if (below(sc.bed_height, 2 * dmax))
    r.reject("bed_height", "must be >= 2 largest particle diameters = " + shortestDouble(2 * dmax) + " m");
}

}  // namespace dem::scene_detail

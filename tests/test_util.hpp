// Helpers shared by the test files: the message of an expected SceneError, and a run of the dem
// binary with its exit status and combined output.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "scene.hpp"

namespace dem::test {

/// The message of the exception E (dem::SceneError unless named) that f() throws; a test failure
/// when it throws anything else or nothing.
template <class E = dem::SceneError, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than the expected exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "the expected exception was not thrown";
  return "";
}

struct CmdResult {
  int rc;
  std::string output;
};

/// Run `DEM_BINARY args` (unpinned, passive OpenMP threads), stdout and stderr into `log`.
inline CmdResult runDem(const std::string& args, const std::string& log) {
  const std::string cmd =
      std::string("OMP_PROC_BIND=false OMP_WAIT_POLICY=passive ") + DEM_BINARY + " " + args + " > " + log + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(st), ss.str()};
}

/// A small binary shear cell (radii 1 and 0.6 mm, 10 x 10 mm, a 4 mm bed, the lid at 0.05 m/s)
/// with `sides` = "planes" or "periodic"; `species_extra` goes into both species, `extra`
/// after [model] (e.g. a cohesion list and its table).
inline std::string smallShearCell(const std::string& species_extra, const std::string& extra,
                                  const std::string& sides) {
  const std::string species = R"(
density = 2500.0
youngs_modulus = 1.0e7
poisson_ratio = 0.25
friction = 0.3
yield_stress = 3.9e5
fraction = 0.5
)" + species_extra;
  return R"(kind = "shear_cell"
[run]
dt_fraction = 0.2
duration = 1.0
max_impact_speed = 0.5
[[species]]
name = "large"
radius = 1.0e-3
)" + species + R"(
[[species]]
name = "small"
radius = 0.6e-3
)" + species + R"(
[wall]
youngs_modulus = 1.0e7
poisson_ratio = 0.25
friction = 0.5
[model]
normal = "thornton"
tangential = "mindlin"
)" + extra + R"(
[shear_cell]
length = 0.01
width = 0.01
side_walls = ")" + sides + R"("
initial = "mixed"
bed_height = 0.004
lid_mass_per_area = 149.0
lid_damping = 20.0
load_ramp = 0.01
settle_time = 0.02
approach_speed = 0.05
lid_speed = 0.05
)";
}

}  // namespace dem::test

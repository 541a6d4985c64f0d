// The shear cell as a scene (kind = "shear_cell"): set-up refusals before the run, and whole runs
// of a small cell through the dem binary: a lid at rest on the bed, and steady shear.
//   at rest:       floor normal stress = (bed weight + lid load) / A     (periodic side walls: no
//                  wall carries any of the weight)
//   steady shear:  lid shear stress = floor shear stress                 (the bed's streamwise
//                  momentum balance: with periodic side walls nothing else acts along x)
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/phase.hpp"
#include "relax_overlaps.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "test_util.hpp"

namespace t_shear_cell_scene {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using dem::test::errorOf;
using dem::test::runDem;
namespace fs = std::filesystem;

/// A small monodisperse cell: 10 x 10 mm, periodic sides, bed 4 mm of 1 mm-radius beads.
std::string cellText(const std::string& extra_shear = "", const std::string& extra_run = "") {
  return R"(kind = "shear_cell"
[run]
dt_fraction = 0.25
duration = 0.15
series_interval = 0.005
max_impact_speed = 0.5
)" + extra_run + R"(
[[species]]
name = "beads"
radius = 1.0e-3
density = 2500.0
youngs_modulus = 1.0e7
poisson_ratio = 0.25
friction = 0.3
yield_stress = 3.9e5
fraction = 1.0
[wall]
youngs_modulus = 1.0e7
poisson_ratio = 0.25
friction = 0.5
[model]
normal = "thornton"
tangential = "mindlin"
[shear_cell]
length = 0.01
width = 0.01
side_walls = "periodic"
bed_height = 0.004
lid_mass_per_area = 149.0
lid_damping = 20.0
load_ramp = 0.05
settle_time = 0.2
approach_speed = 0.05
)" + extra_shear;
}

std::string cellScene(const std::string& extra_shear, double lid_speed) {
  return cellText("lid_speed = " + std::to_string(lid_speed) + "\n" + extra_shear);
}

TEST(ShearCellScene, SetUpPlacesBedBeadsAndLid) {
  const Scene s = parseScene(cellScene("", 0.05), "cell.toml");
  const SceneSetup su = setupScene(s);
  const ShearLayout& l = su.shear;
  // 0.58 x (10 mm)^2 x 4 mm / (4/3 pi (1 mm)^3) = 55.4 beads
  EXPECT_EQ(l.n_bed, 55);
  // floor and lid: 0.5 coverage of 1e-4 m^2 by discs of 1 mm radius -> 16 beads each
  EXPECT_EQ(l.n_floor_beads, 16);
  EXPECT_EQ(l.n_lid_beads, 16);
  EXPECT_EQ(int(su.init.radius.size()), l.n_bed + l.n_floor_beads + l.n_lid_beads);
  EXPECT_NEAR(l.lid_mass, 149.0 * 1e-4, 1e-12);
  EXPECT_NEAR(l.lid_load, 149.0 * 1e-4 * 9.81, 1e-12);
  EXPECT_EQ(su.params.bodies.motion.roleOf(l.floor_species), int(kFixedBody));
  EXPECT_EQ(su.params.bodies.motion.roleOf(l.lid_species), int(kLidBody));
  EXPECT_EQ(su.params.bodies.motion.roleOf(0), int(kFree));
  // every bed particle lies between the floor beads' tops and the lid beads' bottoms
  for (int i = 0; i < l.n_bed; ++i) {
    EXPECT_GE(su.init.x[3 * i + 1] - su.init.radius[size_t(i)], l.floor_surface);
    EXPECT_LE(su.init.x[3 * i + 1] + su.init.radius[size_t(i)], l.lid_height0 - 2 * l.mold_radius);
  }
}

TEST(ShearCellScene, MixedStartIsPushedApartBetweenFloorAndLid) {
  // Two species of size ratio 1/2, mixed: the lattice start is relaxed (relaxOverlaps) until no
  // pair overlaps, and the bed lies between the floor beads' tops and the lid beads' bottoms.
  std::string t = cellScene("initial = \"mixed\"\n", 0.05);
  t.replace(t.find("fraction = 1.0"), 14, "fraction = 0.5");
  t.replace(t.find("[wall]"), 6, R"([[species]]
name = "small"
radius = 0.5e-3
density = 2500.0
youngs_modulus = 1.0e7
poisson_ratio = 0.25
friction = 0.3
yield_stress = 3.9e5
fraction = 0.5
[wall])");
  const SceneSetup su = setupScene(parseScene(t, "cell.toml"));
  const ShearLayout& l = su.shear;
  int small = 0;
  for (int i = 0; i < l.n_bed; ++i) {
    small += su.init.species[size_t(i)] == 1;
    EXPECT_GE(su.init.x[3 * i + 1] - su.init.radius[size_t(i)], l.floor_surface);
    EXPECT_LE(su.init.x[3 * i + 1] + su.init.radius[size_t(i)], l.lid_height0 - 2 * l.mold_radius);
  }
  // equal volumes: 8 x as many small beads as large ones (within the rounding of the counts)
  EXPECT_NEAR(double(small) / double(l.n_bed - small), 8.0, 0.3);
  std::vector<double> bx(su.init.x.begin(), su.init.x.begin() + 3 * l.n_bed);
  std::vector<double> br(su.init.radius.begin(), su.init.radius.begin() + l.n_bed);
  EXPECT_LT(largestPairOverlap(bx, br, su.domain).fraction, 1e-9);
}

TEST(ShearCellScene, RefusesWhatCannotRunStably) {
  // a lid faster than the skin per step
  const std::string fast = errorOf([&] { setupScene(parseScene(cellScene("", 5000.0), "cell.toml")); });
  EXPECT_NE(fast.find("shear_cell.lid_speed"), std::string::npos) << fast;
  EXPECT_NE(fast.find("skin"), std::string::npos) << fast;
  // a pressure that presses contacts beyond the overlap guard
  const std::string hard = errorOf([&] { setupScene(parseScene(cellScene("lid_pressure = 1.0e7\n", 0.05), "cell.toml")); });
  EXPECT_NE(hard.find("shear_cell.lid_pressure"), std::string::npos) << hard;
  EXPECT_NE(hard.find("overlap guard"), std::string::npos) << hard;
  // a mold thinner than a particle
  const std::string thin = errorOf([&] { setupScene(parseScene(cellScene("mold_radius = 0.4e-3\n", 0.05), "cell.toml")); });
  EXPECT_NE(thin.find("shear_cell.mold_radius"), std::string::npos) << thin;
  // a massless lid
  const std::string massless = errorOf([&] {
    std::string t = cellScene("", 0.05);
    t.replace(t.find("lid_mass_per_area = 149.0"), 25, "lid_mass_per_area = 0.0");
    setupScene(parseScene(t, "cell.toml"));
  });
  EXPECT_NE(massless.find("shear_cell.lid_mass_per_area"), std::string::npos) << massless;
  // a mold denser than random sequential adsorption reaches
  const std::string dense = errorOf([&] { setupScene(parseScene(cellScene("mold_coverage = 0.8\n", 0.05), "cell.toml")); });
  EXPECT_NE(dense.find("shear_cell.mold_coverage"), std::string::npos) << dense;
}

/// Run a cell scene with dem; summary.json.
nlohmann::json runCell(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / ("dem_shear_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scene = dir / "cell.toml";
  std::ofstream(scene) << text;
  const auto r = runDem("run " + scene.string() + " --out " + (dir / "out").string() + " --quiet", (dir / "log.txt").string());
  EXPECT_EQ(r.rc, 0) << r.output;
  std::ifstream in(dir / "out" / "summary.json");
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

TEST(ShearCellScene, LidAtRestIsCarriedByTheBedToOnePercent) {
  // No shearing: 0.2 s settling (load ramp 0.05 s, the lid lowered at 0.05 m/s onto the bed: landed
  // by ~0.12 s) then 0.15 s at rest; the last half averaged.
  const nlohmann::json j = runCell("rest", cellScene("", 0.0));
  ASSERT_TRUE(j.contains("asymptotic")) << j.dump(1);
  const double area = j["area_m2"], bed_weight = double(j["bed_mass_kg"]) * 9.81, lid = j["lid"]["load_N"];
  const double floor = j["asymptotic"]["floor_normal_stress_Pa"]["mean"];
  const double lid_n = j["asymptotic"]["lid_normal_stress_Pa"]["mean"];
  EXPECT_NEAR(floor, (bed_weight + lid) / area, 0.01 * (bed_weight + lid) / area);
  EXPECT_NEAR(lid_n, lid / area, 0.01 * lid / area);
}

TEST(ShearCellScene, SteadyShearStressIsTheSameAtLidAndFloor) {
  const nlohmann::json j = runCell("shear", cellScene("", 0.05));
  ASSERT_TRUE(j.contains("asymptotic")) << j.dump(1);
  const auto& a = j["asymptotic"];
  const double lid = a["lid_shear_stress_Pa"]["mean"], floor = a["floor_shear_stress_Pa"]["mean"];
  const double se = std::hypot(double(a["lid_shear_stress_Pa"]["standard_error"]),
                               double(a["floor_shear_stress_Pa"]["standard_error"]));
  // The bed is sheared: a friction-like stress, a sizeable fraction of the normal stress.
  const double normal = a["lid_normal_stress_Pa"]["mean"];
  EXPECT_GT(lid, 0.1 * normal);
  EXPECT_LT(lid, 1.0 * normal);
  // Momentum balance: the two agree within their uncertainty.
  EXPECT_NEAR(lid, floor, 2 * se) << "se " << se;
  // and closer: both are exact time averages, so they differ only by the change of the bed's
  // momentum over the window, ~1e-3 of the stress here; a lost load (a plane, a bead) is far more.
  EXPECT_NEAR(lid, floor, 0.03 * lid);
  EXPECT_DOUBLE_EQ(double(j["lid"]["speed_m_s"]), 0.05);
}

TEST(ShearCellScene, PhasePredictionUsesTheLidSpeedOverTheBedHeight) {
  // scenes/li2005/shear_7.6c.toml: R 0.5/1.5 mm, theta 60/60, 0.18 rps on a 9.7 cm mean radius.
  const Scene s = loadScene(std::string(DEM_TEST_DATA_DIR) + "/../../scenes/li2005/shear_7.6c.toml");
  const auto r = phase::analyse(s);
  ASSERT_EQ(r.size(), 1u);
  const double U = 2 * M_PI * 0.097 * 0.18, H = s.shear.bed_height;
  EXPECT_NEAR(r[0].shear_rate, U / H, 1e-12 * U / H);
  // W/F_coll = 4 g / (3 lambda2 shear^2 R2): at ~6 1/s the weight governs (static diagram)
  EXPECT_NEAR(r[0].weight_to_collision, 4 * 9.81 / (3 * 1.0 * (U / H) * (U / H) * 1.5e-3), 1e-9);
  EXPECT_EQ(r[0].governing, phase::Diagram::Static);
  // the source's point: the same beads are E by the dynamic (Co) diagram and M by the static one,
  // so the shear rate decides (table 5 prints R1 = 19.3 for 7.6c; eq. 7.4 gives 18.7)
  EXPECT_GT(r[0].dyn.r1, 10.0);
  EXPECT_EQ(r[0].dyn.phase(), phase::Phase::E);
  EXPECT_EQ(r[0].stat.phase(), phase::Phase::M);
  EXPECT_EQ(r[0].predicted(), phase::Phase::M);
}

}  // namespace

}  // namespace t_shear_cell_scene

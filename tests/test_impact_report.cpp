// The impact report (issue 17): an impact ends when the model says the pair no longer interacts
// (no force and beyond the law's range), not at the first geometric separation. Checked on the
// end-of-impact record itself, then end to end through the `dem` binary:
//  * elastic JKR (thornton_ning + thornton_yin, no yield, no damping) of Thornton & Ning's
//    ammonium-fluorescein sphere on silicon: captured below the sticking velocity V_s, and
//    e = sqrt(1 - (V_s/V)^2) above it (V_s from the closed form in dem/laws/restitution.hpp);
//  * a wet (capillary) impact reports the bridge's rupture, not the surfaces' separation.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dem/laws/restitution.hpp"
#include "model_factory.hpp"
#include "run_impl.hpp"
#include "scene.hpp"

namespace t_impact_report {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// The record alone.

TEST(ImpactReport, RecordEndsOnlyWithoutForceAndBeyondTheRange) {
  dem::ImpactRecord r(2e-9);  // acts down to a 2 nm gap
  r.add({1.0, -1e-9, 0.0, false});   // approaching inside the range, nothing acts yet
  EXPECT_FALSE(r.started());
  r.add({2.0, 1e-9, 5.0, true});     // contact
  r.add({3.0, -0.5e-9, -2.0, true}); // surfaces apart, neck still pulling
  r.add({3.5, -1.2e-9, -1.0, true}); // deepest point with a force
  r.add({4.0, -1.5e-9, 0.0, false}); // neck broken, but still inside the range: not over
  EXPECT_FALSE(r.ended());
  EXPECT_EQ(r.quietSince(), 4.0);
  EXPECT_TRUE(r.attached());
  r.add({5.0, -2.5e-9, 0.0, false}); // no force and beyond the range: over
  EXPECT_TRUE(r.ended());
  EXPECT_FALSE(r.attached());
  r.add({6.0, 1e-9, 9.0, true});     // after the end nothing changes
  EXPECT_EQ(r.endTime(), 4.0);              // the neck broke at t = 4 (decided at t = 5)
  EXPECT_EQ(r.attachedTime(99.0), 2.0);     // first touch (t = 2) to the end (t = 4)
  EXPECT_EQ(r.surfaceContactTime(), 1.0);   // first touch to first gap
  EXPECT_EQ(r.maxForce(), 5.0);
  EXPECT_EQ(r.minForce(), -2.0);
  EXPECT_EQ(r.minOverlap(), -1.2e-9);  // where the pair last acted, not where the record ended
  EXPECT_EQ(r.curve(), (std::vector<double>{1e-9, 5.0, -0.5e-9, -2.0, -1.2e-9, -1.0}));

  dem::ImpactRecord dry(0.0);  // a dry law: over at the first gap without force
  dry.add({1.0, 1e-9, 3.0, true});
  dry.add({2.0, 0.0, 0.0, false});
  EXPECT_TRUE(dry.ended());
  EXPECT_EQ(dry.attachedTime(9.0), 1.0);

  dem::ImpactRecord stuck(1e-9);  // still attached at the end of the run: captured
  stuck.add({1.0, 1e-9, 3.0, true});
  stuck.add({2.0, -0.5e-9, -1.0, true});
  EXPECT_TRUE(stuck.attached());
  EXPECT_EQ(stuck.attachedTime(7.0), 6.0);
}

// ---------------------------------------------------------------------------------------------
// End to end through the binary.

using Result = dem::test::CmdResult;

std::string tmpDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_impact_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

Result runDem(const std::string& args) { return dem::test::runDem(args + " --threads 1", tmpDir("log.txt")); }

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

/// /impact/force_overlap of a run: overlap, force interleaved.
std::vector<double> forceOverlap(const std::string& dir) {
  std::vector<double> out;
  const hid_t f = H5Fopen((dir + "/particles.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  if (f < 0) return out;
  const hid_t d = H5Dopen2(f, "/impact/force_overlap", H5P_DEFAULT);
  EXPECT_GE(d, 0);
  if (d >= 0) {
    const hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    EXPECT_EQ(H5Sget_simple_extent_dims(sp, dims, nullptr), 2);
    EXPECT_EQ(dims[1], hsize_t(2));
    out.resize(dims[0] * 2);
    if (!out.empty()) {
      EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0);
    }
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Fclose(f);
  return out;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream o(path);
  o << text;
}

// Thornton & Ning's (1998) elastic case, as in issue 17: R 2.45 um, E 1.2 GPa, nu 0.3, rho 1350,
// Gamma 0.2 J/m^2, yield stress 1e15 Pa (never reached), no damping; silicon wall E 182 GPa.
constexpr double kR = 2.45e-6, kE = 1.2e9, kNu = 0.3, kRho = 1350, kGamma = 0.2, kEw = 1.82e11, kNuw = 0.3;

// dt_fraction 0.01: ~390 steps per Hertz contact, so the snap-in and separation force jumps (each
// resolved to O(dt)) cost well under 1 % in e; run.duration ~ 6 Hertz contact times.
const char* kJkrScene = R"(kind = "impact"
[run]
dt_fraction = 0.01
duration = 3.0e-7
gravity = [0.0, 0.0, 0.0]
max_impact_speed = 3.0
[[species]]
name = "fluorescein"
radius = 2.45e-6
density = 1350.0
youngs_modulus = 1.2e9
poisson_ratio = 0.3
friction = 0.35
yield_stress = 1.0e15
surface_energy = 0.2
[wall]
youngs_modulus = 1.82e11
poisson_ratio = 0.3
friction = 0.35
yield_stress = 0.0
surface_energy = 0.2
[model]
normal = "thornton_ning"
tangential = "thornton_yin"
[adhesion]
damping = 0.0
[impact]
target = "plane"
speed = 1.0
angle_deg = 0.0
species = 0
)";

double starWall() { return 1.0 / ((1 - kNu * kNu) / kE + (1 - kNuw * kNuw) / kEw); }
double mass() { return 4.0 / 3.0 * M_PI * kR * kR * kR * kRho; }

TEST(ImpactReport, StickingVelocityClosedFormIsThorntonNings) {
  const double Es = starWall(), Vs = double(dem::jkrStickingVelocity(dem::real(mass()), dem::real(kR), dem::real(Es),
                                                                      dem::real(kGamma)));
  // Thornton & Ning's fit V_s = 1.84 (Gamma^5/(rho^3 E*^2 R^5))^{1/6} (1.84 to 3 digits), and the
  // 0.567 m/s quoted in issue 17 for this particle.
  const double tn = 1.84 * std::pow(std::pow(kGamma, 5) / (std::pow(kRho, 3) * Es * Es * std::pow(kR, 5)), 1.0 / 6);
  EXPECT_NEAR(Vs, tn, 3e-3 * tn);
  EXPECT_NEAR(Vs, 0.567, 0.001);
}

TEST(ImpactReport, ElasticJkrIsCapturedBelowTheStickingVelocityAndFollowsTheoryAbove) {
  const std::string dir = tmpDir("jkr");
  fs::create_directories(dir);
  const std::string scene = dir + "/jkr.toml";
  writeFile(scene, kJkrScene);
  const double Es = starWall(), m = mass();
  const double Vs = double(dem::jkrStickingVelocity(dem::real(m), dem::real(kR), dem::real(Es), dem::real(kGamma)));
  const double Fc = 1.5 * M_PI * kGamma * kR;                                    // pull-off force
  const double alpha_f = -0.75 * std::cbrt(M_PI * M_PI * kGamma * kGamma * kR / (Es * Es));  // separation
  for (double x : {0.7, 1.5, 3.0}) {
    SCOPED_TRACE("V = " + std::to_string(x) + " V_s");
    const double v = x * Vs;
    const std::string out = dir + "/run_" + std::to_string(int(10 * x));
    const Result r = runDem("run " + scene + " --quiet --out " + out + " --set impact.speed=" + std::to_string(v));
    ASSERT_EQ(r.rc, 0) << r.output;
    const auto j = summary(out);
    EXPECT_GT(j["max_overlap"].get<double>(), 0.0);
    EXPECT_TRUE(j["surface_contact_duration"].is_number());  // the surfaces did part at least once
    if (x < 1) {
      EXPECT_TRUE(j["captured"].get<bool>());
      EXPECT_FALSE(j["separated"].get<bool>());
      EXPECT_EQ(j["restitution_normal"].get<double>(), 0.0);
      // attached from first touch (within the first few steps) to the end of the (capped) run
      const double t_end = j["simulated_time"].get<double>();
      EXPECT_TRUE(j["extended"].get<bool>());
      EXPECT_NEAR(j["attached_time"].get<double>(), t_end, 0.01 * t_end);
      EXPECT_GT(j["min_overlap"].get<double>(), alpha_f);  // never stretched to separation
      EXPECT_LT(j["min_overlap"].get<double>(), 0.0);      // but beyond contact, still attached
      continue;
    }
    EXPECT_TRUE(j["separated"].get<bool>());
    EXPECT_FALSE(j["captured"].get<bool>());
    const double e = j["restitution_normal"].get<double>(), e_th = double(dem::jkrElasticRestitution(dem::real(x)));
    EXPECT_NEAR(e, e_th, 0.03 * e_th);
    // The interaction outlasts the geometric contact by the neck's stretch down to alpha_f.
    EXPECT_GT(j["contact_duration"].get<double>(), j["surface_contact_duration"].get<double>());
    EXPECT_EQ(j["attached_time"].get<double>(), j["contact_duration"].get<double>());
    // The curve covers the tensile branch: through the pull-off force -F_c to the separation
    // overlap alpha_f (the last step before the break is within one step's travel of it).
    const double dt = j["dt"].get<double>();
    EXPECT_NEAR(j["min_normal_force"].get<double>(), -Fc, 0.01 * Fc);
    EXPECT_NEAR(j["min_overlap"].get<double>(), alpha_f, 0.01 * std::abs(alpha_f) + 1.01 * v * dt);
    const std::vector<double> c = forceOverlap(out);
    ASSERT_GE(c.size(), 4u);
    double cmin = 0, fmin = 0;
    for (size_t k = 0; k + 1 < c.size(); k += 2) {
      cmin = std::min(cmin, c[k]);
      fmin = std::min(fmin, c[k + 1]);
    }
    EXPECT_EQ(cmin, j["min_overlap"].get<double>());
    EXPECT_EQ(fmin, j["min_normal_force"].get<double>());
    EXPECT_TRUE(fs::exists(out + "/force_overlap.png"));
  }
}

// scenes/impact_adhesive_capture.toml (0.6 m/s, sigma_y 35.3 MPa, damping 0.05) is captured; the
// same impact made elastic and undamped rebounds, since 0.6 m/s is above the elastic V_s: it is
// yield and damping that capture the scene's particle. Near V_s, e = sqrt(1 - (V_s/V)^2) magnifies
// the O(dt) error of the loss W by (V_s/V)^2 / (2 e^2) ~ 4, hence dt_fraction 0.01 and 5 %.
TEST(ImpactReport, CaptureSceneIsCapturedByYieldAndDampingNotByElasticAdhesion) {
  const std::string scene = std::string(DEM_SOURCE_DIR) + "/scenes/impact_adhesive_capture.toml";
  const std::string out = tmpDir("capture_scene"), el = tmpDir("capture_scene_elastic");
  Result r = runDem("run " + scene + " --quiet --out " + out);
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto j = summary(out);
  EXPECT_TRUE(j["captured"].get<bool>());
  EXPECT_FALSE(j["separated"].get<bool>());
  EXPECT_EQ(j["restitution_normal"].get<double>(), 0.0);
  EXPECT_GE(j["attached_time"].get<double>(), 0.99 * j["simulated_time"].get<double>());
  EXPECT_LT(j["min_normal_force"].get<double>(), 0.0);  // the adhesive (tensile) part is in the record
  r = runDem("run " + scene + " --quiet --out " + el +
             " --set species.0.yield_stress=1e15 --set adhesion.damping=0 --set run.dt_fraction=0.01");
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto k = summary(el);
  const double Vs = double(dem::jkrStickingVelocity(dem::real(mass()), dem::real(kR), dem::real(starWall()), dem::real(kGamma)));
  ASSERT_GT(0.6, Vs);
  EXPECT_TRUE(k["separated"].get<bool>());
  EXPECT_FALSE(k["captured"].get<bool>());
  const double e_th = double(dem::jkrElasticRestitution(dem::real(0.6 / Vs)));
  EXPECT_NEAR(k["restitution_normal"].get<double>(), e_th, 0.05 * e_th);
}

// Simulation::interactingCount() (pairs the model acts on) against contactCount() (pairs that
// overlap): two JKR spheres pulled apart from first touch at half the pair's sticking velocity
// stay joined by a neck at a gap; at three times it the neck breaks and nothing acts.
TEST(ImpactReport, InteractingCountSeesTheNeckAtAGapAndContactCountDoesNot) {
  using Exec = Kokkos::DefaultExecutionSpace;
  using TNY = dem::Model<dem::ThorntonNingNormal, dem::ThorntonYinTangential>;
  const dem::Scene sc = dem::parseScene(kJkrScene, "jkr.toml");
  const dem::SceneSetup su = dem::setupScene(sc);
  const double m = mass(), Es = 1.0 / (2 * (1 - kNu * kNu) / kE);
  const double Vs = double(dem::jkrStickingVelocity(dem::real(m / 2), dem::real(kR / 2), dem::real(Es), dem::real(kGamma)));
  for (const double x : {0.5, 3.0}) {
    SCOPED_TRACE("pulled apart at " + std::to_string(x) + " V_s");
    dem::InitialState st;
    const double v = x * Vs;
    st.x = {0, 0, 0, 2 * kR * (1 - 1e-6), 0, 0};  // first touch: the neck snaps in
    st.v = {-0.5 * v, 0, 0, 0.5 * v, 0, 0};
    st.w = std::vector<double>(6, 0.0);
    st.radius = {kR, kR};
    st.density = {kRho, kRho};
    st.species = {0, 0};
    dem::Simulation<Exec, TNY> sim(st, su.domain, dem::WallSet{}, su.materials, 1, su.params, dem::buildModel<TNY>(sc));
    ASSERT_EQ(sim.contactCount(), 1);
    ASSERT_EQ(sim.interactingCount(), 1);
    long neck_at_gap = 0, broken = -1;
    for (long k = 0; k < 1200 && broken < 0; ++k) {  // ~3 Hertz contact times
      sim.step();
      if (sim.contactCount() == 0 && sim.interactingCount() == 1) ++neck_at_gap;
      if (sim.interactingCount() == 0) broken = k;
      EXPECT_LE(sim.interactingCount(), 1);
    }
    EXPECT_GT(neck_at_gap, 0) << "the neck must act at a gap, where contactCount() sees nothing";
    if (x < 1) {
      EXPECT_EQ(broken, -1) << "broke below the sticking velocity";
    } else {
      EXPECT_GT(broken, 0) << "did not break at 3 V_s";
    }
  }
}

// A 1 mm elastic glass-like sphere on a wet plane at 0.3 m/s: the bridge (water, 0.1 % of the
// sphere's volume) holds it far beyond contact; run.duration (1e-4 s, ~8 Hertz contact times) is
// shorter than the time to reach the rupture gap, so the driver must run on to the rupture.
const char* kWetScene = R"(kind = "impact"
[run]
dt_fraction = 0.05
duration = 1.0e-4
gravity = [0.0, 0.0, 0.0]
[[species]]
name = "glass"
radius = 1.0e-3
density = 2500.0
youngs_modulus = 7.0e10
poisson_ratio = 0.25
friction = 0.3
yield_stress = 1.0e15
wet = true
contact_angle_deg = 20.0
[wall]
youngs_modulus = 7.0e10
poisson_ratio = 0.25
friction = 0.3
wet = true
contact_angle_deg = 20.0
[model]
normal = "thornton"
tangential = "mindlin"
cohesion = ["capillary"]
[capillary]
surface_tension = 0.072
bridge_volume_fraction = 1.0e-3
table_points = 64
[impact]
target = "plane"
speed = 0.3
angle_deg = 0.0
species = 0
)";

TEST(ImpactReport, WetImpactEndsAtTheBridgesRuptureNotAtSurfaceSeparation) {
  const std::string dir = tmpDir("wet");
  fs::create_directories(dir);
  const std::string scene = dir + "/wet.toml";
  writeFile(scene, kWetScene);
  // The rupture gap of this sphere-wall bridge, from the law's own Laplace-Young table.
  const dem::Scene s = dem::loadScene(scene);
  const double Sc = double(dem::buildLaw(s, dem::LawTag<dem::CapillaryBridge>{}).range(0, 1, dem::real(1e-3), dem::real(0)));
  ASSERT_GT(Sc, 1e-5);  // ~0.1 mm: about the cube root of the liquid volume
  const std::string out = dir + "/run";
  const Result r = runDem("run " + scene + " --quiet --out " + out);
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto j = summary(out);
  EXPECT_TRUE(j["separated"].get<bool>());
  EXPECT_FALSE(j["captured"].get<bool>());
  EXPECT_TRUE(j["extended"].get<bool>());  // the bridge outlived run.duration
  const double e = j["restitution_normal"].get<double>();
  EXPECT_GT(e, 0.0);
  EXPECT_LT(e, 1.0);  // the bridge took energy
  // The interaction lasted at least the travel to S_c after the surfaces parted (the rebound speed
  // is the fastest the sphere moved on the way: the bridge only decelerates it).
  const double t_surf = j["surface_contact_duration"].get<double>();
  const double v_out = e * 0.3;
  EXPECT_GT(j["contact_duration"].get<double>(), t_surf + Sc / (0.3 + 1e-9));
  EXPECT_GT(j["contact_duration"].get<double>(), 10 * t_surf);
  EXPECT_LT(j["contact_duration"].get<double>(), t_surf + 1.05 * Sc / v_out + 2 * j["dt"].get<double>());
  // The curve reaches down to the rupture gap, still attractive there.
  const double dt = j["dt"].get<double>();
  EXPECT_LT(j["min_overlap"].get<double>(), 0.0);
  EXPECT_NEAR(-j["min_overlap"].get<double>(), Sc, 0.3 * dt + 1e-3 * Sc);  // within one step's travel
  const std::vector<double> c = forceOverlap(out);
  ASSERT_GE(c.size(), 4u);
  EXPECT_EQ(c[c.size() - 2], j["min_overlap"].get<double>());  // the last point is the deepest gap
  EXPECT_LT(c.back(), 0.0);                                        // and the bridge still pulls
  EXPECT_NEAR(j["interaction_range"].get<double>(), Sc, 1e-12 * Sc);
}

}  // namespace

}  // namespace t_impact_report

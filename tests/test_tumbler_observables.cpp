// Tumbler observables beside IS (issue 11, sec. 2): the drum torque from the recorded wall loads
// (Simulation::recordWallLoads / wallLoads, kernels/forces.hpp) against closed forms, the flowing
// layer (src/analysis/flow.hpp) on synthetic velocity fields with a known answer, the scene keys
// of a run until stationary and the driver's outputs end to end.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/accuracy_report.hpp"
#include "analysis/flow.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/thornton.hpp"
#include "output/series.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_tumbler_observables {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
namespace fs = std::filesystem;
using TM = Model<ThorntonNormal, MindlinTangential>;
constexpr double kG = 9.81;

Scene smallTumbler(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35", "run.skin=0.05"};
  o.insert(o.end(), extra.begin(), extra.end());
  return loadScene(std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml", o);
}

/// The sums the closed forms need, from the particle state after a step.
struct Moments {
  double mass = 0;        ///< sum m_i
  double mass_x = 0;      ///< sum m_i x_i
  double net_torque = 0;  ///< sum_i (x_i x F_i + T_i)_z of the total forces and torques of the step
};
template <class Sim>
Moments momentsOf(const Sim& sim) {
  const auto& p = sim.particles();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.f);
  auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.t);
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.mass);
  Moments s;
  for (index_t i = 0; i < p.n; ++i) {
    s.mass += double(m(i));
    s.mass_x += double(m(i)) * x(i, 0);
    s.net_torque += x(i, 0) * double(f(i, 1)) - x(i, 1) * double(f(i, 0)) + double(t(i, 2));
  }
  return s;
}

/// Drive torque of the drum (minus the particles' torque on it), as the tumbler driver reports it.
template <class Sim>
double driveTorque(const Sim& sim) {
  return -sim.wallLoads().back().torque_z;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// A: wall loads
// ---------------------------------------------------------------------------------------------

TEST(TumblerObservables, DrumTorqueIsTheExternalMomentLessGravityAtEveryRecordedStep) {
  // Pair forces act at a common contact point, equal and opposite: they cancel from the total
  // moment about the axis, sum_i (x_i x F_i + T_i)_z = (drum's moment) + (gravity's moment), and
  // gravity's moment is -g sum m_i x_i. So the drive torque equals net_torque + g sum m_i x_i, to
  // rounding, at any step: settling, rotating, colliding (here: early in a 30 rpm run).
  const Scene sc = smallTumbler();
  const SceneSetup su = setupScene(sc);
  using Sim = Simulation<Kokkos::Serial, TM>;  // a small bed: Serial beats oversubscribed threads
  Sim sim(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
  EXPECT_FALSE(sim.wallLoadsRecorded());
  EXPECT_THROW(sim.wallLoads(), std::logic_error);
  double scale = 0;
  for (int round = 0; round < 3; ++round) {
    sim.run(700);
    sim.recordWallLoads(true);
    sim.step();
    sim.recordWallLoads(false);
    ASSERT_TRUE(sim.wallLoadsRecorded());
    const Moments mo = momentsOf(sim);
    const double R = su.drum_radius;
    scale = mo.mass * kG * R;
    const double expected = mo.net_torque + kG * mo.mass_x;
    const double tol = (sizeof(real) == 4 ? 2e-4 : 1e-9) * scale;
    EXPECT_NEAR(driveTorque(sim), expected, tol) << "round " << round;
    // The drum carries the bed's weight: the particles push it down with sum F_y = -(M g - dp/dt).
    const auto loads = sim.wallLoads();
    ASSERT_EQ(loads.size(), 1u);
    EXPECT_LT(loads[0].force[1], 0.0);
    sim.step();  // an unrecorded step: the loads are stale
    EXPECT_FALSE(sim.wallLoadsRecorded());
  }
  EXPECT_GT(scale, 0.0);
}

TEST(TumblerObservables, SlowlyTurningBedTorqueBalancesTheMomentOfItsWeight) {
  // A bed turning with a slow drum (1 rad/s: solid-body rotation, centripetal acceleration
  // 1e-3 g) is in quasi-static equilibrium: the drive torque balances gravity's moment about the
  // axis, T = g sum m_i x_i (closed form of statics), once the insertion's vibrations have died.
  const Scene sc = smallTumbler();
  SceneSetup su = setupScene(sc);
  su.walls.drum.omega = real(1.0);
  using Sim = Simulation<Kokkos::Serial, TM>;  // a small bed: Serial beats oversubscribed threads
  Sim sim(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
  const long steps = long(0.35 / sim.dt());
  sim.run(steps);
  // Average over the last 0.02 s, recorded every 10th step (the bed still rings a little).
  double t_sum = 0, g_sum = 0;
  int n = 0;
  for (long k = 0; k < long(0.02 / sim.dt()); ++k) {
    const bool rec = k % 10 == 0;
    sim.recordWallLoads(rec);
    sim.step();
    if (!rec) continue;
    t_sum += driveTorque(sim);
    g_sum += kG * momentsOf(sim).mass_x;
    ++n;
  }
  const double T = t_sum / n, Tg = g_sum / n;
  const Moments mo = momentsOf(sim);
  const double MgR = mo.mass * kG * su.drum_radius;
  // The bed has turned: its centre of mass is well to the right of the axis (not a 0 = 0 check).
  EXPECT_GT(Tg, 0.03 * MgR) << "T_gravity = " << Tg << " N m, M g R = " << MgR;
  std::printf("[ slow drum ] drive torque %.6g N m, g sum m x %.6g N m, M g R %.6g N m\n", T, Tg, MgR);
  EXPECT_NEAR(T, Tg, 0.02 * std::abs(Tg)) << "drive torque " << T << " N m vs g sum m x = " << Tg << " N m";
  // Power draw: torque x omega, positive (the drive lifts the bed).
  EXPECT_GT(T * double(sim.walls().drum.omega), 0.0);
}

TEST(TumblerObservables, RecordingChangesNothingAndIsBitwiseTheSameOnEveryBackend) {
  const Scene sc = smallTumbler({"run.reorder_every=3"});
  const SceneSetup su = setupScene(sc);
  auto run = [&](auto exec, bool record_all) {
    using Sim = Simulation<decltype(exec), TM>;
    Sim sim(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
    sim.recordWallLoads(record_all);
    sim.run(399);
    sim.recordWallLoads(true);
    sim.step();
    Checkpoint c;
    sim.save(c);
    const WallLoad w = sim.wallLoads().back();
    std::vector<double> out = {w.force[0], w.force[1], w.force[2], w.torque_z};
    out.insert(out.end(), c.f64["particles/x"].begin(), c.f64["particles/x"].end());
    out.insert(out.end(), c.f64["particles/v"].begin(), c.f64["particles/v"].end());
    out.insert(out.end(), c.f64["particles/w"].begin(), c.f64["particles/w"].end());
    return out;
  };
  const auto serial = run(Kokkos::Serial(), false);
  const auto serial_rec = run(Kokkos::Serial(), true);
  const auto host = run(Kokkos::DefaultHostExecutionSpace(), false);
  ASSERT_EQ(serial.size(), host.size());
  EXPECT_NE(serial[3], 0.0);
  EXPECT_EQ(0, std::memcmp(serial.data(), serial_rec.data(), serial.size() * sizeof(double)))
      << "recording the wall loads changed the trajectory";
  EXPECT_EQ(0, std::memcmp(serial.data(), host.data(), serial.size() * sizeof(double)))
      << "wall loads or state differ between Serial and the default host backend";
}

// ---------------------------------------------------------------------------------------------
// B: flowing layer
// ---------------------------------------------------------------------------------------------

namespace {
/// A bed of particle centres on a grid about the centre of circulation C, the surface of slope b
/// through C: depth d in `depths`, offsets l along the surface in `offsets`; velocity
/// u(d) s + noise_n(d) m (a normal component that must not count), s downhill for omega > 0.
struct Field {
  std::vector<double> x, y, vx, vy;
};
Field tiltedField(double b, double cx, double cy, const std::vector<double>& depths,
                  const std::vector<double>& offsets, double (*u)(double), double s_sign) {
  Field f;
  const double L = std::sqrt(1 + b * b), tx = 1 / L, ty = b / L, mx = b / L, my = -1 / L;
  for (double d : depths)
    for (double l : offsets) {
      f.x.push_back(cx + d * mx + l * tx);
      f.y.push_back(cy + d * my + l * ty);
      const double us = u(d), un = 0.37 * std::sin(1e3 * d + l);
      f.vx.push_back(s_sign * us * tx + un * mx);
      f.vy.push_back(s_sign * us * ty + un * my);
    }
  return f;
}
constexpr double kBin = 2e-3, kDelta = 5.3e-3, kU0 = 0.2;
double linearU(double d) { return kU0 * (1 - d / kDelta); }
}  // namespace

TEST(FlowingLayer, LinearProfileOnATiltedSurfaceGivesTheKnownThicknessAndSurfaceVelocity) {
  // u(d) = U0 (1 - d/delta) changes sign at delta = 5.3 mm; depth bins of 2 mm with particles at
  // the bin centres 1, 3, 5, 7, 9 mm: the top bin moves at U0 (1 - 1/5.3), and interpolation between
  // 5 and 7 mm is exact for a linear profile. The surface rises 30 deg to the right (counter-
  // clockwise drum), so downhill is towards -x.
  const double b = std::tan(30.0 * M_PI / 180.0), cx = 0.004, cy = -0.002;
  Field f = tiltedField(b, cx, cy, {1e-3, 3e-3, 5e-3, 7e-3, 9e-3}, {-1.5e-3, -0.5e-3, 0.5e-3, 1.5e-3}, linearU, -1.0);
  // Outside the strip (along the surface) and above the surface: ignored however fast they move.
  const double L = std::sqrt(1 + b * b);
  f.x.push_back(cx + 4e-3 / L); f.y.push_back(cy + 4e-3 * b / L); f.vx.push_back(50); f.vy.push_back(50);
  f.x.push_back(cx - 0.5e-3 * b / L); f.y.push_back(cy + 0.5e-3 / L); f.vx.push_back(-50); f.vy.push_back(9);
  const FlowProfile p = flowProfileAbout(f.x, f.y, f.vx, f.vy, b, cx, cy, /*omega=*/2.0, kBin, 2e-3);
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(p.sx, -1 / L, 1e-15);  // downhill
  ASSERT_EQ(p.u.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(p.count[k], 4) << k;
    EXPECT_NEAR(p.depth[k], (2 * k + 1) * 1e-3, 1e-15) << k;
    EXPECT_NEAR(p.u[k], linearU((2 * k + 1) * 1e-3), 1e-14) << k;
  }
  EXPECT_NEAR(p.surface_velocity, kU0 * (1 - 1.0 / 5.3), 1e-14);
  EXPECT_NEAR(p.thickness, kDelta, 1e-14);

  // The mirror image: a clockwise drum (omega < 0) drives the flow towards +x.
  const Field g = tiltedField(b, cx, cy, {1e-3, 3e-3, 5e-3, 7e-3, 9e-3}, {-1e-3, 1e-3}, linearU, +1.0);
  const FlowProfile q = flowProfileAbout(g.x, g.y, g.vx, g.vy, b, cx, cy, -2.0, kBin, 2e-3);
  EXPECT_NEAR(q.thickness, kDelta, 1e-14);
  // ... and the same field read with the wrong sense does not flow downhill: no layer.
  const FlowProfile r = flowProfileAbout(g.x, g.y, g.vx, g.vy, b, cx, cy, 2.0, kBin, 2e-3);
  EXPECT_NEAR(r.surface_velocity, -kU0 * (1 - 1.0 / 5.3), 1e-14);
  EXPECT_TRUE(std::isnan(r.thickness));
}

namespace {
double plugThenRotation(double d) {  // plug flow 0.1 m/s above 3 mm, solid-body rotation -2 d below
  return d < 3e-3 ? 0.1 : -2.0 * d;
}
}  // namespace

TEST(FlowingLayer, EmptyBinsAreSkippedAndTheCrossingIsBetweenTheBracketingBins) {
  // Particles at depths 1, 2.5, (none in the 4-6 mm bin), 7, 9 mm: the sign change is between the
  // 2.5 mm particle (0.1 m/s) and the 7 mm one (-0.014 m/s): d = 2.5 + 4.5 * 0.1 / 0.114 mm.
  const Field f = tiltedField(0.0, 0, 0, {1e-3, 2.5e-3, 7e-3, 9e-3}, {0.0}, plugThenRotation, -1.0);
  const FlowProfile p = flowProfileAbout(f.x, f.y, f.vx, f.vy, 0.0, 0, 0, 1.0, kBin, 1e-3);
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.count.size(), 5u);
  EXPECT_EQ(p.count[2], 0);
  EXPECT_TRUE(std::isnan(p.u[2]));
  EXPECT_NEAR(p.surface_velocity, 0.1, 1e-15);
  EXPECT_NEAR(p.thickness, 2.5e-3 + 4.5e-3 * 0.1 / (0.1 + 0.014), 1e-15);
}

TEST(FlowingLayer, FromTheFittedSurfaceOfAHalfFullLatticeDrum) {
  // A square lattice (spacing 2r) filling the lower half of a drum, top row touching y = 0: the
  // fitted surface is y = 0 exactly and the centre of circulation the drum centre. The streamwise
  // velocity is linear in depth, so the thickness and the top bin's velocity are known exactly.
  const double R = 0.03, r = 1e-3;
  std::vector<double> x, y, vx, vy, rad;
  for (int j = 0; j < 40; ++j)
    for (int i = -40; i <= 40; ++i) {
      const double px = 2 * r * i, py = -r - 2 * r * j;
      if (px * px + py * py > (R - r) * (R - r)) continue;
      x.push_back(px);
      y.push_back(py);
      rad.push_back(r);
      vx.push_back(-linearU(-py));  // downhill is -x for omega > 0
      vy.push_back(0.05 * std::cos(px * 1e3));
    }
  const FlowProfile p = flowProfile(x, y, vx, vy, rad, R, 1.0, 2 * r, 2 * r);
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(p.cx, 0.0, 1e-12);
  EXPECT_NEAR(p.cy, 0.0, 1e-12);
  EXPECT_EQ(p.count[0], 3);  // x = -2r, 0, 2r
  EXPECT_NEAR(p.surface_velocity, linearU(r), 1e-12);
  EXPECT_NEAR(p.thickness, kDelta, 1e-12);
  // No particles at all: not ok, NaN, no throw.
  const FlowProfile e = flowProfile({}, {}, {}, {}, {}, R, 1.0, 2 * r, 2 * r);
  EXPECT_FALSE(e.ok);
  EXPECT_TRUE(std::isnan(e.thickness));
  EXPECT_THROW(flowProfileAbout(x, y, vx, vy, 0, 0, 0, 1, 0.0, 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// D: the scene keys of a run until stationary
// ---------------------------------------------------------------------------------------------

TEST(TumblerObservables, UntilStationaryKeysAreCheckedWithFileKeyAndAllowed) {
  const std::string scene = std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml";
  auto error = [&](const std::vector<std::string>& o) -> std::string {
    try {
      loadScene(scene, o);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing = error({"tumbler.until_stationary=true"});
  EXPECT_NE(missing.find("tumbler.toml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("tumbler.max_revolutions"), std::string::npos) << missing;
  EXPECT_NE(missing.find("until_stationary = true"), std::string::npos) << missing;
  const std::string low = error({"tumbler.until_stationary=true", "tumbler.max_revolutions=1.0"});
  EXPECT_NE(low.find("tumbler.max_revolutions"), std::string::npos) << low;
  EXPECT_NE(low.find("value 1"), std::string::npos) << low;
  EXPECT_NE(low.find("> tumbler.revolutions = 1"), std::string::npos) << low;
  const std::string unused = error({"tumbler.max_revolutions=3"});
  EXPECT_NE(unused.find("only used with tumbler.until_stationary = true"), std::string::npos) << unused;
  const std::string type = error({"tumbler.until_stationary=3"});
  EXPECT_NE(type.find("true or false"), std::string::npos) << type;
  const Scene ok = loadScene(scene, {"tumbler.until_stationary=true", "tumbler.max_revolutions=4"});
  EXPECT_TRUE(ok.tumbler.until_stationary);
  EXPECT_EQ(ok.tumbler.max_revolutions, 4.0);
  EXPECT_FALSE(loadScene(scene).tumbler.until_stationary);
}

// ---------------------------------------------------------------------------------------------
// C + D end to end: series columns, summary entries, stopping
// ---------------------------------------------------------------------------------------------

namespace {
std::string outDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dem_obs_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d.string();
}
int runDem(const std::string& args) {
  const std::string cmd = std::string("OMP_PROC_BIND=false OMP_WAIT_POLICY=passive ") + DEM_BINARY + " " + args +
                          " --quiet --threads 1 > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
nlohmann::json summaryOf(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(TumblerObservables, DriverWritesTheObservablesAndStopsAtTheCapOrWhenStationary) {
  const std::string scene = std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml ";
  const std::string small = " --set tumbler.diameter=0.03 --set tumbler.fill_fraction=0.35 --set run.series_interval=0.001";
  const std::string plain = outDir("plain");
  ASSERT_EQ(runDem("run " + scene + small + " --set tumbler.revolutions=0.01 --out " + plain), 0);
  const nlohmann::json a = summaryOf(plain);
  EXPECT_EQ(a["stopped_because"], "revolutions");
  EXPECT_NEAR(a["revolutions"].get<double>(), 0.01, 1e-3);
  for (const char* k : {"final_drum_torque_Nm", "final_power_W", "final_interacting_pairs"})
    EXPECT_TRUE(a[k].is_number()) << k;
  EXPECT_GT(a["final_interacting_pairs"].get<double>(), 0.0);
  ASSERT_TRUE(a.contains("asymptotic"));
  EXPECT_TRUE(a["asymptotic"].contains("drum_torque_Nm"));
  EXPECT_TRUE(a["asymptotic"]["power_W"]["mean"].is_number());
  const CsvTable t = readCsv(plain + "/series.csv");
  const std::vector<std::string> want = {"drum_torque_Nm", "power_W", "flowing_layer_thickness_m",
                                         "surface_velocity_m_s", "interacting_pairs"};
  std::vector<int> col;
  for (const auto& w : want) {
    const auto it = std::find(t.columns.begin(), t.columns.end(), w);
    ASSERT_NE(it, t.columns.end()) << w;
    col.push_back(int(it - t.columns.begin()));
  }
  ASSERT_GT(t.rows.size(), 5u);
  EXPECT_TRUE(std::isnan(t.rows[0][col[0]]));  // the first row's forces were not recorded
  const double omega = a["drum_omega_rad_s"].get<double>();
  EXPECT_NEAR(omega, 30.0 * 2 * M_PI / 60.0, 1e-6);
  for (size_t k = 1; k < t.rows.size(); ++k) {
    EXPECT_TRUE(std::isfinite(t.rows[k][col[0]])) << k;
    EXPECT_DOUBLE_EQ(t.rows[k][col[1]], t.rows[k][col[0]] * omega) << k;
  }
  EXPECT_GT(t.rows.back()[col[4]], 0.0);  // (the first rows may have none: the inserted bed starts with gaps)
  EXPECT_EQ(a["final_drum_torque_Nm"].get<double>(), t.rows.back()[col[0]]);
  // The accuracy settings it ran with (issue 14; the answers themselves: test_accuracy_report.cpp).
  ASSERT_TRUE(a.contains("accuracy"));
  EXPECT_DOUBLE_EQ(a["accuracy"]["settings"]["dt_fraction"].get<double>(), 0.25);
  EXPECT_EQ(a["accuracy"]["settings"]["normal"], "thornton");
  if (!dem::accuracyTable().empty()) {
    EXPECT_EQ(a["accuracy"]["expected_error"]["dt_fraction"]["status"], "default");
  }
  // Where the stepping time went (issue 18): every phase present and non-negative; the phases lie
  // inside the timed steps, so they sum to no more than the loop's time, and to most of it (the
  // rest is the step timer's own fence and call).
  const auto& tm = a["timing"];
  ASSERT_TRUE(tm.contains("phases"));
  double sum = 0;
  for (const char* ph : {"integrate", "detection", "remap", "pair_pass", "gather", "liquid", "guards", "communication", "migration"}) {
    ASSERT_TRUE(tm["phases"].contains(ph)) << ph;
    EXPECT_GE(tm["phases"][ph]["seconds"].get<double>(), 0.0) << ph;
    sum += tm["phases"][ph]["seconds"].get<double>();
  }
  EXPECT_GT(tm["phases"]["pair_pass"]["seconds"].get<double>(), 0.0);
  EXPECT_GT(tm["phases"]["detection"]["seconds"].get<double>(), 0.0);
  EXPECT_NEAR(tm["phases_total_seconds"].get<double>(), sum, 1e-9 * (1 + sum));
  EXPECT_LE(sum, tm["loop_seconds"].get<double>());
  EXPECT_GE(sum, 0.5 * tm["loop_seconds"].get<double>());
  EXPECT_GE(tm["outside_steps_seconds"].get<double>(), 0.0);

  // Until stationary, capped at 0.03 rev: checks at 0.01 rev and at the cap (every 1/2 revolution
  // otherwise); whichever stops it, the summary says so and the revolutions agree.
  const std::string until = outDir("until");
  ASSERT_EQ(runDem("run " + scene + small +
                   " --set tumbler.revolutions=0.01 --set tumbler.until_stationary=true --set tumbler.max_revolutions=0.03"
                   " --out " + until),
            0);
  const nlohmann::json b = summaryOf(until);
  const std::string why = b["stopped_because"];
  const double rev = b["revolutions"].get<double>();
  if (why == "stationary") {
    EXPECT_NEAR(rev, 0.01, 1e-3);
    EXPECT_TRUE(b["asymptotic"]["intensity_of_segregation_li"]["stationary"].get<bool>());
  } else {
    EXPECT_EQ(why, "max_revolutions");
    EXPECT_NEAR(rev, 0.03, 1e-3);
  }
  fs::remove_all(fs::path(plain).parent_path());
}

}  // namespace t_tumbler_observables

// The pair probe (kind = "probe", src/drivers/probe.hpp): published force laws reproduced through
// the probe, each against its own closed form written out here (not the engine's helpers):
//  * Thornton-Ning (JKR, elastic): the force-overlap curve, snap-in -(8/9) F_c, pull-off
//    F_c = 1.5 pi Gamma R* (Gamma = work of adhesion), neck rupture at the gap
//    (3/4)(pi^2 Gamma^2 R*/E*^2)^(1/3);
//  * a capillary bridge between equal spheres: F(S) against a direct Laplace-Young solve, the
//    zero-gap force against 2 pi R gamma cos(theta), the rupture gap against Lian et al. (1993);
//  * Mindlin-Deresiewicz: the tangential loop at constant normal force (partial slip, and from
//    full slip, where the engine's Walton-Braun form and the classical unloading curve coincide);
// plus the pure path and analysis logic, the example scenes and the bad-input refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/probe.hpp"
#include "cohesion/laplace_young.hpp"
#include "dem/types.hpp"
#include "output/series.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "test_util.hpp"

namespace t_probe {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr bool kDouble = sizeof(dem::real) == 8;

std::string tmpDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_probe_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

struct ProbeRun {
  nlohmann::json summary;
  std::vector<dem::ProbeSample> rows;  ///< every step (the scenes ask for samples >= steps)
  std::string dir;
};

ProbeRun runProbe(const std::string& toml, const std::string& name, const std::vector<std::string>& sets = {}) {
  const dem::Scene sc = dem::parseScene(toml, name + ".toml", sets);
  dem::RunOptions opt;
  opt.out_dir = tmpDir(name);
  opt.quiet = true;
  opt.backend = dem::defaultBackend();
  dem::runScene(sc, opt);
  ProbeRun r;
  r.dir = opt.out_dir;
  std::ifstream in(opt.out_dir + "/summary.json");
  r.summary = nlohmann::json::parse(in);
  const dem::CsvTable t = dem::readCsv(opt.out_dir + "/probe.csv");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"time", "phase", "gap", "tangential_displacement", "normal_force",
                                                 "tangential_force"}));
  for (const auto& row : t.rows)
    r.rows.push_back({row[0], dem::ProbePhase(int(row[1])), row[2], row[3], row[4], row[5], row[4] != 0 || row[5] != 0});
  EXPECT_EQ(long(r.rows.size()), r.summary["steps"].get<long>()) << "every step is a row in these scenes";
  return r;
}

// ---- Thornton-Ning (JKR) ----------------------------------------------------------------------
// Two equal 10 um spheres, E = 1 GPa, nu = 0.3, Gamma = 0.1 J/m^2, elastic (yield 1e12 Pa).
constexpr double kJR = 1e-5, kJE = 1e9, kJNu = 0.3, kJGamma = 0.1;
const char* kJkrScene = R"(kind = "probe"
[run]
dt_fraction = 0.2
[model]
normal = "thornton_ning"
tangential = "thornton_yin"
[[species]]
name = "adhesive"
radius = 1.0e-5
density = 2500.0
youngs_modulus = 1.0e9
poisson_ratio = 0.3
friction = 0.3
yield_stress = 1.0e12
surface_energy = 0.1
[probe]
max_overlap = 2.0e-8
approach_speed = 1.0e-3
hold_time = 1.0e-6
retract_gap = 2.0e-8
samples = 10000000
)";

/// JKR on radius R: with a_f^3 = pi Gamma R^2/(8 E*), tau = sqrt(a/a_f):
///   alpha = (a_f^2/R)(tau^4 - 4 tau),  F = F_c (tau^6/9 - 2 tau^3/3),  F_c = 1.5 pi Gamma R
/// (Johnson, Kendall & Roberts 1971 in the parametric form of docs/cohesion-adhesion.md); the
/// stable branch tau >= 1 solved here by bisection.
double jkrForce(double alpha, double R, double E, double G) {
  const double af = std::cbrt(kPi * G * R * R / (8 * E)), l = af * af / R, Fc = 1.5 * kPi * G * R;
  double lo = 1, hi = 2;
  while (hi * hi * hi * hi - 4 * hi < alpha / l) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid * mid * mid * mid - 4 * mid < alpha / l ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi), t3 = t * t * t;
  return Fc * (t3 * t3 / 9 - 2 * t3 / 3);
}

TEST(Probe, ThorntonNingPullOffIsOneAndAHalfPiGammaRStar) {
  const ProbeRun r = runProbe(kJkrScene, "jkr");
  const auto& j = r.summary;
  const double Rs = kJR / 2, Es = 1.0 / (2 * (1 - kJNu * kJNu) / kJE);
  const double Fc = 1.5 * kPi * kJGamma * Rs;
  const double gap_f = 0.75 * std::cbrt(kPi * kPi * kJGamma * kJGamma * Rs / (Es * Es));  // -alpha_f
  const double step = j["resolution"]["retract_step"].get<double>();
  EXPECT_EQ(j["model"], "thornton_ning+thornton_yin");
  // Sampling a smooth minimum at steps of v dt (~1.7e-11 m against the JKR length a_f^2/R ~ 3e-9 m)
  // misses it by ~ (1/2) F'' (v dt)^2 ~ 1e-6 F_c; float laws are good to ~1e-5.
  const double tol = kDouble ? 1e-4 : 1e-3;
  ASSERT_FALSE(j["pull_off_force"].is_null());
  EXPECT_NEAR(j["pull_off_force"].get<double>(), Fc, tol * Fc);
  EXPECT_NEAR(j["max_attraction"].get<double>(), -Fc, tol * Fc);
  // The pull-off point lies at tau^3 = 3: gap = -(a_f^2/R)(3^(4/3) - 4 3^(1/3)), within a step or two
  // (the force is flat there, so the gap of the sampled minimum is the loose part).
  const double l = std::pow(std::cbrt(kPi * kJGamma * Rs * Rs / (8 * Es)), 2) / Rs;
  EXPECT_NEAR(j["pull_off_gap"].get<double>(), -l * (std::pow(3.0, 4.0 / 3) - 4 * std::cbrt(3.0)), 0.02 * l);
  // Displacement control: the neck breaks at alpha_f, force -(5/9) F_c just before; the reported
  // rupture gap is the first force-free step, at most one step beyond.
  ASSERT_FALSE(j["rupture_gap"].is_null());
  EXPECT_GE(j["rupture_gap"].get<double>(), gap_f * (1 - 1e-6));
  EXPECT_LE(j["rupture_gap"].get<double>(), gap_f + step * (1 + 1e-6) + 1e-6 * gap_f);
  EXPECT_LE(j["rupture_gap_last_acting"].get<double>(), gap_f * (1 + 1e-6));

  // The whole loading-unloading curve is the JKR curve (elastic: unloading retraces loading).
  int approach = 0, retract = 0;
  bool snapped = false;
  for (const dem::ProbeSample& s : r.rows) {
    if (!s.acting) continue;
    const double alpha = -s.gap;
    if (s.phase == dem::ProbePhase::Approach && !snapped) {  // snap-in at alpha = 0+: -(8/9) F_c
      snapped = true;
      EXPECT_GT(alpha, 0.0);
      EXPECT_NEAR(s.Fn, -8.0 / 9 * Fc, 2e-3 * Fc) << "first contact at alpha = " << alpha;
    }
    EXPECT_NEAR(s.Fn, jkrForce(alpha, Rs, Es, kJGamma), (kDouble ? 1e-6 : 1e-3) * Fc) << "alpha = " << alpha;
    approach += s.phase == dem::ProbePhase::Approach;
    retract += s.phase == dem::ProbePhase::Retract;
  }
  EXPECT_TRUE(snapped);
  EXPECT_GT(approach, 500);
  EXPECT_GT(retract, 1000);
  for (const char* f : {"probe.csv", "particles.h5", "normal_force.png", "summary.json"})
    EXPECT_TRUE(fs::exists(r.dir + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(r.dir + "/tangential_force.png")) << "no tangential loop, no loop figure";
}

// ---- Capillary bridge ---------------------------------------------------------------------------
// Two equal 1 mm spheres, water (gamma = 0.072 N/m), theta = 0, bridge volume 1e-6 of a sphere.
constexpr double kCR = 1e-3, kCGamma = 0.072, kCFrac = 1e-6;
const char* kCapScene = R"(kind = "probe"
[run]
dt_fraction = 0.2
[model]
normal = "thornton"
tangential = "mindlin"
cohesion = ["capillary"]
[capillary]
surface_tension = 0.072
bridge_volume_fraction = 1.0e-6
[[species]]
name = "glass"
radius = 1.0e-3
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.3
friction = 0.3
yield_stress = 1.0e9
contact_angle_deg = 0.0
[probe]
start_gap = 1.0e-6
max_overlap = 3.0e-6
approach_speed = 2.0e-3
retract_gap = 2.0e-5
samples = 10000000
)";

TEST(Probe, CapillaryBridgeForceAndRuptureGap) {
  const ProbeRun r = runProbe(kCapScene, "capillary");
  const auto& j = r.summary;
  const double V = kCFrac * 4.0 / 3 * kPi * kCR * kCR * kCR, theta = 0.0;
  dem::cohesion::BridgeParams bp;
  bp.R1 = kCR;
  bp.R2 = kCR;
  bp.V = V;
  bp.theta = theta;
  bp.gamma = kCGamma;
  dem::cohesion::LaplaceYoungSolver ly(bp);
  const double Sc = ly.ruptureDistance();
  const double step = j["resolution"]["retract_step"].get<double>();

  // A bridge forms only on contact: nothing acts while the spheres approach from 1 um.
  for (const dem::ProbeSample& s : r.rows)
    if (s.phase == dem::ProbePhase::Approach && s.gap > 0) {
      EXPECT_FALSE(s.acting) << "gap " << s.gap;
    }

  // Rupture: at S_c of the Laplace-Young branch, within one step; Lian, Thornton & Adams (1993)
  // S_c = (1 + theta/2) V^(1/3) is a fit good to ~2 % up to 40 deg (docs/cohesion-capillary.md
  // measures +0.4 % at this volume and theta = 0).
  ASSERT_FALSE(j["rupture_gap"].is_null());
  const double rupture = j["rupture_gap"].get<double>();
  EXPECT_GE(rupture, Sc * (1 - 1e-5));
  EXPECT_LE(rupture, Sc * (1 + 1e-5) + step);
  EXPECT_NEAR(rupture / ((1 + theta / 2) * std::cbrt(V)), 1.0, 0.02);
  EXPECT_NEAR(j["interaction_range"].get<double>(), Sc, 1e-5 * Sc);

  // F(S) on the retraction against the direct Laplace-Young solution at a few gaps (the table's
  // interpolation error is below 2e-4 at N = 64, docs/cohesion-capillary.md).
  int checked = 0;
  for (double frac : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98}) {
    const dem::ProbeSample* best = nullptr;
    for (const dem::ProbeSample& s : r.rows)
      if (s.phase == dem::ProbePhase::Retract && s.gap > 0 &&
          (!best || std::abs(s.gap - frac * Sc) < std::abs(best->gap - frac * Sc)))
        best = &s;
    ASSERT_NE(best, nullptr);
    const dem::cohesion::BridgeSolution sol = ly.solve(best->gap);
    ASSERT_TRUE(sol.ok) << best->gap;
    EXPECT_NEAR(-best->Fn, sol.F, 3e-4 * sol.F) << "S = " << best->gap << " = " << best->gap / Sc << " S_c";
    ++checked;
  }
  EXPECT_EQ(checked, 7);

  // Zero gap: F(0) -> 2 pi R_e gamma cos(theta) (R_e = R for equal spheres) as V -> 0; at V = 1e-6
  // of the sphere the Laplace-Young force is 1-3 % below it (docs/cohesion-capillary.md), and the
  // first sampled gap (~1e-8 m = 6e-4 S_c) lowers it by less than 0.1 %.
  const dem::ProbeSample* first = nullptr;
  for (const dem::ProbeSample& s : r.rows)
    if (s.phase == dem::ProbePhase::Retract && s.gap > 0) { first = &s; break; }
  ASSERT_NE(first, nullptr);
  const double F0 = 2 * kPi * kCR * kCGamma * std::cos(theta);
  EXPECT_LT(-first->Fn, F0);
  EXPECT_GT(-first->Fn, 0.965 * F0);
  // Pull-off (the largest tension while retracting) is F(0) less the last, nearly vanished Hertz
  // repulsion of the closing contact (it is met a step or two before the gap opens): below F0 too.
  EXPECT_LT(j["pull_off_force"].get<double>(), F0);
  EXPECT_GT(j["pull_off_force"].get<double>(), 0.965 * F0);
}

// ---- Mindlin-Deresiewicz ------------------------------------------------------------------------
// A 1 mm sphere on a plane of the same material (E = 1e8 Pa, nu = 0.3, mu = 0.3), Hertz at 1 um.
constexpr double kMR = 1e-3, kME = 1e8, kMNu = 0.3, kMMu = 0.3, kMAlpha = 1e-6;
const char* kMindlinScene = R"(kind = "probe"
[run]
dt_fraction = 0.2
[model]
normal = "hertz"
tangential = "mindlin"
[[species]]
name = "sphere"
radius = 1.0e-3
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.3
friction = 0.3
[wall]
youngs_modulus = 1.0e8
poisson_ratio = 0.3
friction = 0.3
[probe]
partner = "plane"
max_overlap = 1.0e-6
approach_speed = 5.0e-4
tangential_displacement = 2.0e-7
tangential_speed = 1.0e-4
retract_gap = 1.0e-7
samples = 10000000
)";

/// The loop at constant Fn. Mindlin (1949) virgin loading T = mu Fn [1 - (1 - u/delta_s)^{3/2}],
/// delta_s = 3 mu Fn/(2 k0), k0 = 8 G* a. After a reversal at (u_r, T_r), moving in the sense d
/// (sign of du), the engine's law (mindlin.hpp: the Walton & Braun 1986 incremental form,
/// k_t = k0 (1 - d (T - T_r)/(mu Fn - d T_r))^{1/3}) integrates to
///   T = T_r + d D [1 - (1 - 2 k0 |u - u_r| / (3 D))^{3/2}],  D = mu Fn - d T_r;
/// Mindlin & Deresiewicz (1953) have D = 2 mu Fn: the two agree when the reversal is at full slip.
double branchForce(double muN, double k0, double Tr, double d, double du, double D) {
  const double w = 1 - 2 * k0 * du / (3 * D);
  return w <= 0 ? d * muN : Tr + d * D * (1 - std::pow(w, 1.5));
}

struct LoopCheck {
  int samples[3] = {0, 0, 0};  ///< loading, unloading, reloading samples compared
  int reversals = 0;
  double largest_md_gap = 0;   ///< max |Walton-Braun - classical MD| seen after a reversal [N]
  double mu_fn = 0;
};

/// Compare every loop sample with the closed form; `classical`: use D = 2 mu Fn after reversals.
LoopCheck checkLoop(const ProbeRun& r, bool classical) {
  const double Es = 1.0 / (2 * (1 - kMNu * kMNu) / kME), G = kME / (2 * (1 + kMNu));
  const double Gs = 1.0 / (2 * (2 - kMNu) / G);
  const double Fn = 4.0 / 3 * Es * std::sqrt(kMR) * std::pow(kMAlpha, 1.5);
  const double muN = kMMu * Fn, k0 = 8 * Gs * std::sqrt(kMR * kMAlpha);
  // The law integrates each step exactly, so the only error is rounding (double); single
  // precision loses ~1e-7 mu Fn per step to cancellation in 1 - w^{3/2}, over ~1e3 steps.
  const double tol = (kDouble ? 1e-6 : 2e-3) * muN;
  LoopCheck c;
  c.mu_fn = muN;
  double u_r = 0, T_r = 0, d = 1;
  bool virgin = true;
  const dem::ProbeSample* prev = nullptr;
  for (const dem::ProbeSample& s : r.rows) {
    const int k = int(s.phase) - int(dem::ProbePhase::Loading);
    if (k < 0 || k > 2) {
      prev = &s;
      continue;
    }
    EXPECT_NEAR(s.Fn, Fn, (kDouble ? 1e-6 : 1e-3) * Fn) << "the Hertz force is constant during the loop";
    const double du = s.u - prev->u;
    if (du != 0 && (du > 0) != (d > 0)) {  // the sense changed: a reversal at the previous sample
      u_r = prev->u;
      T_r = prev->Ft;
      d = -d;
      virgin = false;
      ++c.reversals;
    }
    double expect;
    if (virgin) {
      expect = branchForce(muN, k0, 0, 1, s.u, muN);
    } else {
      const double wb = branchForce(muN, k0, T_r, d, std::abs(s.u - u_r), muN - d * T_r);
      const double md = branchForce(muN, k0, T_r, d, std::abs(s.u - u_r), 2 * muN);
      c.largest_md_gap = std::max(c.largest_md_gap, std::abs(wb - md));
      expect = classical ? md : wb;
    }
    EXPECT_NEAR(s.Ft, expect, tol) << dem::probePhaseName(s.phase) << " u = " << s.u;
    ++c.samples[k];
    prev = &s;
  }
  return c;
}

}  // namespace

TEST(Probe, MindlinPartialSlipLoopFollowsTheIntegratedWaltonBraunForm) {
  // A = 0.2 um is 0.55 delta_s: partial slip, turning points below mu Fn.
  const ProbeRun r = runProbe(kMindlinScene, "mindlin_partial");
  EXPECT_EQ(r.summary["model"], "hertz+mindlin");
  const LoopCheck c = checkLoop(r, /*classical=*/false);
  EXPECT_EQ(c.reversals, 2);
  for (int k = 0; k < 3; ++k) EXPECT_GT(c.samples[k], 300) << k;
  // The engine's variant is not the classical unloading curve here: the comparison can tell them apart.
  EXPECT_GT(c.largest_md_gap, 0.02 * c.mu_fn);
  EXPECT_TRUE(fs::exists(r.dir + "/tangential_force.png"));
  EXPECT_TRUE(fs::exists(r.dir + "/normal_force.png"));
}

TEST(Probe, MindlinLoopFromFullSlipIsTheMindlinDeresiewiczCurve) {
  // A = 0.6 um is 1.65 delta_s: full slip (T = mu Fn) before each reversal, where D = mu Fn + |T_r|
  // = 2 mu Fn and the unloading/reloading curves are Mindlin-Deresiewicz's.
  const ProbeRun r = runProbe(kMindlinScene, "mindlin_full",
                              {"probe.tangential_displacement=6.0e-7", "probe.tangential_speed=3.0e-4"});
  const LoopCheck c = checkLoop(r, /*classical=*/true);
  EXPECT_EQ(c.reversals, 2);
  for (int k = 0; k < 3; ++k) EXPECT_GT(c.samples[k], 300) << k;
}

// ---- The path and the analysis (pure host logic) -----------------------------------------------

TEST(Probe, PathPhasesFollowTheEquationsOfDocsProbe) {
  dem::ProbeSpec p;
  p.start_gap = 2e-6;
  p.max_overlap = 1e-6;
  p.min_gap = -1;
  p.approach_speed = 1e-3;
  p.hold_time = 1e-3;
  p.tangential_displacement = 1e-7;
  p.tangential_speed = 1e-4;
  p.retract_speed = 2e-3;
  p.retract_gap = 5e-6;
  const dem::ProbePath path(p);
  const double T1 = 3e-6 / 1e-3, T2 = T1 + 1e-3, T3 = T2 + 1e-3, T4 = T3 + 2e-3, T5 = T4 + 2e-3, T6 = T5 + 6e-6 / 2e-3;
  EXPECT_DOUBLE_EQ(path.duration(), T6);
  EXPECT_NEAR(path.at(0.5 * T1).gap, 2e-6 - 1e-3 * 0.5 * T1, 1e-18);
  EXPECT_EQ(path.at(0.5 * (T1 + T2)).phase, dem::ProbePhase::Hold);
  EXPECT_DOUBLE_EQ(path.at(0.5 * (T1 + T2)).gap, -1e-6);
  EXPECT_NEAR(path.at(T2 + 0.5e-3).u, 0.5e-7, 1e-20);
  EXPECT_EQ(path.at(T3 + 1e-3).phase, dem::ProbePhase::Unloading);
  EXPECT_NEAR(path.at(T3 + 1e-3).u, 0.0, 1e-20);
  EXPECT_NEAR(path.at(T4 + 0.5e-3).u, -0.5e-7, 1e-20);
  EXPECT_EQ(path.at(T5 + 1e-3).phase, dem::ProbePhase::Retract);
  EXPECT_NEAR(path.at(T5 + 1e-3).gap, -1e-6 + 2e-3 * 1e-3, 1e-18);  // t - T5 rounds
  EXPECT_DOUBLE_EQ(path.at(2 * T6).gap, 5e-6) << "the path stays at the retract gap after its end";
  EXPECT_DOUBLE_EQ(path.at(2 * T6).u, 1e-7);
}

TEST(Probe, AnalysisFindsPullOffAndRuptureAndSaysNullWhenThereIsNone) {
  using P = dem::ProbePhase;
  std::vector<dem::ProbeSample> s = {
      {1, P::Approach, 1e-9, 0, 0, 0, false},   {2, P::Approach, -1e-9, 0, -3, 0, true},
      {3, P::Approach, -2e-9, 0, 5, 0, true},   {4, P::Retract, -1e-9, 0, -2, 0, true},
      {5, P::Retract, 1e-9, 0, -4, 0, true},    {6, P::Retract, 2e-9, 0, -1, 0, true},
      {7, P::Retract, 3e-9, 0, 0, 0, false},    {8, P::Retract, 4e-9, 0, 0, 0, false}};
  dem::ProbeAnalysis a = dem::analyzeProbe(s);
  EXPECT_EQ(*a.max_attraction, -4);
  EXPECT_EQ(*a.max_attraction_gap, 1e-9);
  EXPECT_EQ(*a.pull_off_force, 4);
  EXPECT_EQ(*a.rupture_gap, 3e-9);
  EXPECT_EQ(*a.rupture_gap_last_acting, 2e-9);
  EXPECT_EQ(a.max_normal_force, 5);
  EXPECT_EQ(a.max_overlap, 2e-9);
  s.resize(6);  // still acting at the end of the retraction: the force never vanished
  a = dem::analyzeProbe(s);
  EXPECT_FALSE(a.rupture_gap.has_value());
  for (auto& x : s) x.Fn = std::abs(x.Fn);  // never attractive
  a = dem::analyzeProbe(s);
  EXPECT_FALSE(a.max_attraction.has_value());
  EXPECT_FALSE(a.pull_off_force.has_value());
}

// ---- The example scenes run through the CLI ----------------------------------------------------

TEST(Probe, ExampleScenesRunAndReportTheirHeadlineFigures) {
  const std::string dir = std::string(DEM_SOURCE_DIR) + "/scenes/probe/";
  for (const char* name : {"jkr_pulloff", "capillary_bridge", "mindlin_loop"}) {
    SCOPED_TRACE(name);
    const std::string out = tmpDir(std::string("example_") + name);
    const dem::test::CmdResult r = dem::test::runDem("run " + dir + name + ".toml --quiet --out " + out, out + ".log");
    ASSERT_EQ(r.rc, 0) << r.output;
    std::ifstream in(out + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["kind"], "probe");
    EXPECT_GT(j["steps"].get<long>(), 100);
    EXPECT_LE(j["rows"].get<long>(), 2000) << "samples defaults to 2000 rows";
    for (const char* f : {"probe.csv", "particles.h5", "particles.xdmf", "normal_force.png", "final.data"})
      EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    const std::string n(name);
    if (n == "mindlin_loop") {
      EXPECT_TRUE(fs::exists(out + "/tangential_force.png"));
      EXPECT_TRUE(j["pull_off_force"].is_null()) << "a dry contact never pulls";
      EXPECT_EQ(j["rupture_gap"].get<double>() >= 0, true);
    } else {
      EXPECT_GT(j["pull_off_force"].get<double>(), 0.0);
      EXPECT_GT(j["rupture_gap"].get<double>(), 0.0);
    }
  }
}

// ---- Bad input -----------------------------------------------------------------------------------

namespace {
const char* kHead = R"(kind = "probe"
[model]
normal = "hertz"
tangential = "mindlin"
[[species]]
name = "s"
radius = 1.0e-3
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.3
friction = 0.3
)";
std::string probeScene(const std::string& probe, const std::string& extra = "") {
  return std::string(kHead) + extra + "[probe]\n" + probe;
}
std::string refusal(const std::string& toml) {
  return dem::test::errorOf([&] { dem::parseScene(toml, "bad.toml"); });
}
void expectAll(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}
const std::string kOk = "max_overlap = 1.0e-6\napproach_speed = 1.0e-4\nretract_gap = 1.0e-6\n";
}  // namespace

TEST(Probe, BadInputIsRefusedWithFileKeyValueAndWhatIsAllowed) {
  EXPECT_NO_THROW(dem::parseScene(probeScene(kOk), "ok.toml"));
  expectAll(refusal(probeScene(kOk + "retract_speeed = 1.0\n")),
            {"bad.toml", "key 'probe.retract_speeed'", "did you mean 'retract_speed'", "allowed keys in [probe]"});
  expectAll(refusal(probeScene("approach_speed = 1.0e-4\nretract_gap = 1.0e-6\n")),
            {"key 'probe.max_overlap'", "required key is missing", "probe.min_gap"});
  expectAll(refusal(probeScene(kOk + "min_gap = 0.0\n")), {"key 'probe.min_gap'", "exactly one of"});
  expectAll(refusal(probeScene("max_overlap = 4.0e-4\napproach_speed = 1.0e-4\nretract_gap = 1.0e-6\n")),
            {"key 'probe.max_overlap'", "value 0.0004", "< 0.3 x the smaller radius", "0.0003 m"});
  expectAll(refusal(probeScene("max_overlap = -1.0e-6\napproach_speed = 1.0e-4\nretract_gap = 1.0e-6\n")),
            {"key 'probe.max_overlap'", "value -1e-06", "> 0 m"});
  expectAll(refusal(probeScene("min_gap = 1.0e-6\napproach_speed = 1.0e-4\nretract_gap = 2.0e-6\n")),
            {"key 'probe.min_gap'", "must be < probe.start_gap = 0 m"});
  expectAll(refusal(probeScene("min_gap = 1.0e-6\nstart_gap = 2.0e-6\napproach_speed = 1.0e-4\nretract_gap = 5.0e-7\n")),
            {"key 'probe.retract_gap'", "must be > the turning point's gap = 1e-06 m"});
  expectAll(refusal(probeScene("max_overlap = 1.0e-6\nretract_gap = 1.0e-6\n")),
            {"key 'probe.approach_speed'", "required key is missing", "> 0 m/s"});
  expectAll(refusal(probeScene(kOk + "tangential_displacement = 1.0e-7\n")),
            {"key 'probe.tangential_speed'", "required key is missing", "tangential_displacement > 0"});
  expectAll(refusal(probeScene(kOk + "tangential_speed = 1.0e-4\n")),
            {"key 'probe.tangential_speed'", "only used with probe.tangential_displacement > 0"});
  expectAll(refusal(probeScene(kOk + "partner = \"wall\"\n")),
            {"key 'probe.partner'", "value \"wall\"", "\"particle\" | \"plane\""});
  expectAll(refusal(probeScene(kOk + "species = 1\n")), {"key 'probe.species'", "an integer in [0, 0]"});
  expectAll(refusal(probeScene(kOk + "samples = 1\n")), {"key 'probe.samples'", "an integer in [2, 10000000]"});
  const std::string wall = "[wall]\nyoungs_modulus = 1.0e8\npoisson_ratio = 0.3\nfriction = 0.3\n";
  expectAll(refusal(probeScene(kOk + "partner = \"plane\"\npartner_species = 0\n", wall)),
            {"key 'probe.partner_species'", "only used when probe.partner = \"particle\""});
  expectAll(refusal(probeScene(kOk + "partner = \"plane\"\n")), {"key 'wall'", "required key is missing", "partner plane"});
  EXPECT_NO_THROW(dem::parseScene(probeScene(kOk + "partner = \"plane\"\n", wall), "ok.toml"));
  expectAll(refusal(probeScene(kOk, "[run]\ngravity = [0.0, -9.81, 0.0]\n")),
            {"key 'run.gravity'", "switches gravity off"});
  expectAll(refusal(probeScene(kOk, "[run]\nduration = 1.0\n")), {"key 'run.duration'", "length of its path"});
  expectAll(refusal(std::string(kHead)), {"key 'probe'", "required key is missing", "kind = \"probe\""});
  expectAll(refusal(std::string(kHead) + "[impact]\ntarget = \"plane\"\nspeed = 1.0\n"),
            {"key 'impact'", "not allowed when kind = \"probe\""});
  // --set reaches [probe] (the schema knows the table), and names the nearest keys otherwise.
  const dem::Scene s = dem::parseScene(probeScene(kOk), "ok.toml", {"probe.approach_speed=2.0e-4"});
  EXPECT_EQ(s.probe.approach_speed, 2e-4);
  EXPECT_EQ(s.run.gravity[1], 0.0) << "gravity is off in a probe";
  expectAll(dem::test::errorOf([&] { dem::parseScene(probeScene(kOk), "ok.toml", {"probe.speed=1"}); }),
            {"--set key 'probe.speed'", "approach_speed"});
}

TEST(Probe, APathTooFastForTheLawsResolutionIsRefusedBeforeAnyOutput) {
  // Hertz at 1 um: the resolution is max_overlap / 200 = 5 nm per step; dt ~ 5.5 us allows
  // <= ~9e-4 m/s. 1 m/s is refused naming the key, the value and the largest allowed speed.
  const dem::Scene sc = dem::parseScene(probeScene("max_overlap = 1.0e-6\napproach_speed = 1.0\nretract_gap = 1.0e-6\n"),
                                        "fast.toml");
  dem::RunOptions opt;
  opt.out_dir = tmpDir("too_fast");
  opt.quiet = true;
  opt.backend = dem::defaultBackend();
  const std::string msg = dem::test::errorOf([&] { dem::runScene(sc, opt); });
  expectAll(msg, {"fast.toml", "key 'probe.approach_speed'", "value 1 m/s", "probe.max_overlap 1e-06 m / 200",
                  "quasi-static", "probe.approach_speed <= "});
  EXPECT_FALSE(fs::exists(opt.out_dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(opt.out_dir + "/particles.h5"));
  // Slow enough but far too long a hold: refused on the step count.
  const dem::Scene slow = dem::parseScene(probeScene(kOk + "hold_time = 1.0e3\n"), "long.toml");
  expectAll(dem::test::errorOf([&] { dem::runScene(slow, opt); }), {"long.toml", "key 'probe'", "steps", "at most"});
}

}  // namespace t_probe

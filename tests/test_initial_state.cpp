// The initial state at load (issue 17): overlaps checked before step 0 with the pair named, the
// opt-in relaxation initial.relax_overlaps, wall contacts of a settled state accepted up to the
// guard's overlap limit, and a "mixed" tumbler start that is a random mixture.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "insertion.hpp"
#include "io/lammps_data.hpp"
#include "relax_overlaps.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"

namespace t_initial_state {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

using dem::test::errorOf;

fs::path tmpDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_initial_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// A soft Hertz tumbler reading atoms.data next to the scene.
std::string tumblerScene(double diameter, double depth, const std::string& extra_initial = "") {
  char b[2000];
  std::snprintf(b, sizeof b, R"(kind = "tumbler"
[run]
dt_fraction = 0.25
max_impact_speed = 0.5
[[species]]
name = "glass"
youngs_modulus = 5.0e7
poisson_ratio = 0.25
friction = 0.3
[wall]
youngs_modulus = 5.0e7
poisson_ratio = 0.25
friction = 0.4
[model]
normal = "hertz"
tangential = "mindlin"
[initial]
lammps_data = "atoms.data"
%s
[tumbler]
diameter = %.17g
depth = %.17g
rpm = 30.0
revolutions = 0.05
)",
                extra_initial.c_str(), diameter, depth);
  return b;
}

std::string writeScene(const std::string& name, const std::string& text, const dem::LammpsData& d) {
  const fs::path dir = tmpDir(name);
  dem::writeLammpsData((dir / "atoms.data").string(), d, "test");
  std::ofstream((dir / "scene.toml").string()) << text;
  return (dir / "scene.toml").string();
}

dem::LammpsData emptyData(double half_width, double depth) {
  dem::LammpsData d;
  d.n_types = 1;
  d.lo = {-half_width, -half_width, 0};
  d.hi = {half_width, half_width, depth};
  return d;
}
void addAtom(dem::LammpsData& d, long long id, double r, double x, double y, double z) {
  d.id.push_back(id);
  d.type.push_back(1);
  d.radius.push_back(r);
  d.density.push_back(2500);
  d.x.insert(d.x.end(), {x, y, z});
  d.v.insert(d.v.end(), {0.0, 0.0, 0.0});
  d.w.insert(d.w.end(), {0.0, 0.0, 0.0});
}

/// Brute force: deepest pair overlap / smaller radius (periodic z of length depth), with the pair.
struct Deepest { double fraction = -1e300; std::size_t a = 0, b = 0; };
Deepest deepestPair(const std::vector<double>& x, const std::vector<double>& r, double depth) {
  Deepest best;
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = i + 1; j < r.size(); ++j) {
      double dz = x[3 * j + 2] - x[3 * i + 2];
      dz -= depth * std::round(dz / depth);
      const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1];
      const double f = (r[i] + r[j] - std::sqrt(dx * dx + dy * dy + dz * dz)) / std::min(r[i], r[j]);
      if (f > best.fraction) best = {f, i, j};
    }
  return best;
}

// A "packing generator's output" that overlaps by up to ~40 % of the radius: a jittered simple
// cubic lattice of spacing 2.05 mm holding spheres of radius 1.25 mm (nominal overlap 0.36 r),
// in the bottom of a 50 mm drum, 4 layers over the periodic depth of 8.2 mm. Ids start at 101.
constexpr double kR40 = 1.25e-3, kA40 = 2.05e-3, kDrum40 = 0.05, kDepth40 = 4 * kA40;
dem::LammpsData fortyPercentFile() {
  const double R = 0.5 * kDrum40;
  dem::LammpsData d = emptyData(R, kDepth40);
  std::mt19937_64 g(17);
  auto u = [&] { return double(g() >> 11) * 0x1.0p-53 * 2 - 1; };
  long long id = 101;
  const int m = int(R / kA40) + 1;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = 0; k < 4; ++k) {
        const double x = i * kA40 + 0.02e-3 * u(), y = j * kA40 + 0.02e-3 * u(), z = (k + 0.5) * kA40 + 0.02e-3 * u();
        if (std::hypot(x, y) + kR40 > R - 0.1e-3 || y > -0.4 * R) continue;
        addAtom(d, id++, kR40, x, y, z);
      }
  return d;
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

}  // namespace

// ------------------------------------------------------------------ overlaps at load
TEST(InitialState, FortyPercentOverlapIsRefusedBeforeStepZeroNamingThePairAndTheLimit) {
  const dem::LammpsData d = fortyPercentFile();
  ASSERT_GT(d.size(), 300u);
  const Deepest deep = deepestPair(d.x, d.radius, kDepth40);
  EXPECT_GT(deep.fraction, 0.35);
  EXPECT_LT(deep.fraction, 0.45);
  const std::string path = writeScene("forty", tumblerScene(kDrum40, kDepth40), d);
  const std::string msg = errorOf([&] { dem::setupScene(dem::loadScene(path)); });
  EXPECT_EQ(msg.rfind(path + ": key 'initial.lammps_data': ", 0), 0u) << msg;
  EXPECT_TRUE(contains(msg, "atom ids " + std::to_string(d.id[deep.a]) + " and " + std::to_string(d.id[deep.b]))) << msg;
  char frac[40];
  std::snprintf(frac, sizeof frac, "= %.6g x the smaller radius", deep.fraction);
  EXPECT_TRUE(contains(msg, frac)) << msg;
  EXPECT_TRUE(contains(msg, "beyond the limit 0.3")) << msg;
  EXPECT_TRUE(contains(msg, "initial.relax_overlaps = true")) << msg;
  EXPECT_FALSE(contains(msg, "too soft")) << msg;
  // The library measure agrees with the brute force.
  const dem::PairOverlap p = dem::largestPairOverlap(d.x, d.radius, [] {
    dem::Domain dom;
    dom.lo[0] = dom.lo[1] = -0.03, dom.hi[0] = dom.hi[1] = 0.03, dom.hi[2] = kDepth40, dom.periodic[2] = true;
    return dom;
  }());
  EXPECT_NEAR(p.fraction, deep.fraction, 1e-12);
  EXPECT_EQ(std::size_t(p.a), deep.a);
  EXPECT_EQ(std::size_t(p.b), deep.b);
}

TEST(InitialState, RelaxOverlapsBringsTheFortyPercentFileToAFiniteStateInsideTheDrum) {
  const dem::LammpsData d = fortyPercentFile();
  const std::string path = writeScene("forty_relax", tumblerScene(kDrum40, kDepth40), d);
  const dem::Scene s = dem::loadScene(path, {"initial.relax_overlaps=true"});
  EXPECT_TRUE(s.initial.relax_overlaps);
  EXPECT_DOUBLE_EQ(s.initial.relax_target, 0.01);
  const dem::SceneSetup su = dem::setupScene(s);
  const double R = 0.5 * kDrum40;
  ASSERT_EQ(su.init.radius.size(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(su.init.x[3 * i + k]));
    EXPECT_LE(std::hypot(su.init.x[3 * i], su.init.x[3 * i + 1]) + su.init.radius[i], R * (1 + 1e-12)) << i;
    EXPECT_GE(su.init.x[3 * i + 2], 0.0);
    EXPECT_LT(su.init.x[3 * i + 2], kDepth40);
  }
  EXPECT_EQ(su.init.v, d.v);  // dynamics frozen: velocities untouched
  EXPECT_EQ(su.init.radius, d.radius);
  const Deepest after = deepestPair(su.init.x, su.init.radius, kDepth40);
  EXPECT_LE(after.fraction, 0.01);
  EXPECT_GT(after.fraction, -0.5);  // still a packed bed, not blown apart
  const std::string notes = joined(su.notes);
  EXPECT_TRUE(contains(notes, "initial.relax_overlaps: largest overlap")) << notes;
  // Deterministic.
  const dem::SceneSetup again = dem::setupScene(s);
  EXPECT_EQ(again.init.x, su.init.x);
  // A tighter target needs more sweeps and is met too.
  const dem::SceneSetup tight = dem::setupScene(dem::loadScene(path, {"initial.relax_overlaps=true", "initial.relax_target=1e-4"}));
  EXPECT_LE(deepestPair(tight.init.x, tight.init.radius, kDepth40).fraction, 1e-4);
  // Too few sweeps: refused with the key, the figures and what to change.
  const std::string msg = errorOf(
      [&] { dem::setupScene(dem::loadScene(path, {"initial.relax_overlaps=true", "initial.relax_max_iterations=2"})); });
  EXPECT_EQ(msg.rfind(path + ": key 'initial.relax_overlaps': ", 0), 0u) << msg;
  EXPECT_TRUE(contains(msg, "initial.relax_max_iterations = 2")) << msg;
  EXPECT_TRUE(contains(msg, "did not bring the largest overlap below initial.relax_target = 0.01")) << msg;
}

TEST(InitialState, RelaxedFortyPercentFileRunsWithoutLeavingTheDrum) {
  // End to end: refused before step 0 without the relaxation (exit 2, the pair named, no step
  // run); with it, 0.05 revolutions run and every particle of final.data is inside the drum.
  const dem::LammpsData d = fortyPercentFile();
  const std::string path = writeScene("forty_run", tumblerScene(kDrum40, kDepth40), d);
  const fs::path dir = fs::path(path).parent_path();
  auto run = [&](const std::string& args, const std::string& log) {
    const std::string cmd = std::string("OMP_PROC_BIND=false OMP_WAIT_POLICY=passive ") + DEM_BINARY + " run " + path +
                            " --threads 2 --out " + (dir / args).string() + (args == "relaxed" ? " --set initial.relax_overlaps=true" : "") +
                            " > " + (dir / log).string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    std::ifstream in(dir / log);
    std::stringstream ss;
    ss << in.rdbuf();
    return std::make_pair(WEXITSTATUS(st), ss.str());
  };
  const auto refused = run("plain", "plain.log");
  EXPECT_EQ(refused.first, 2) << refused.second;
  EXPECT_TRUE(contains(refused.second, "initial.relax_overlaps")) << refused.second;
  EXPECT_FALSE(contains(refused.second, "too soft")) << refused.second;
  const auto relaxed = run("relaxed", "relaxed.log");
  ASSERT_EQ(relaxed.first, 0) << relaxed.second;
  EXPECT_TRUE(contains(relaxed.second, "initial.relax_overlaps: largest overlap")) << relaxed.second;
  const dem::LammpsData f = dem::readLammpsData((dir / "relaxed" / "final.data").string());
  ASSERT_EQ(f.size(), d.size());
  const double R = 0.5 * kDrum40;
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(f.x[3 * i + k]) && std::isfinite(f.v[3 * i + k]));
    // Inside the drum up to a resting contact's overlap.
    EXPECT_LE(std::hypot(f.x[3 * i], f.x[3 * i + 1]) + f.radius[i], R + 0.05 * f.radius[i]) << f.id[i];
  }
}

// ------------------------------------------------------------------ settled states against walls
TEST(InitialState, SettledDrumTouchingTheWallIsAcceptedAndItsLargestWallOverlapReported) {
  // A settled layer: particles resting on the lower half of an 80 mm drum wall, overlapping it by
  // 0.3 % of the radius, one (id 7) by 0.43 % (the LAMMPS drum of issue 17), plus a second layer.
  const double R = 0.04, r = 1e-3, depth = 8e-3;
  dem::LammpsData d = emptyData(R, depth);
  long long id = 1;
  for (double rho : {R - r + 0.003 * r, R - 3.2 * r}) {
    const int n = int(kPi * rho / (2.2 * r));
    for (int q = 0; q < n; ++q) {
      const double a = kPi + (q + 0.5) * kPi / n;  // lower half
      const double rr = id == 7 ? R - r + 0.0043 * r : rho;
      addAtom(d, id++, r, rr * std::cos(a), rr * std::sin(a), 0.5 * depth);
    }
  }
  const std::string text = tumblerScene(2 * R, depth);
  const dem::SceneSetup su = dem::setupScene(dem::loadScene(writeScene("settled", text, d)));
  EXPECT_EQ(su.init.x, d.x);  // accepted as it is
  const std::string notes = joined(su.notes);
  EXPECT_TRUE(contains(notes, "largest particle-wall overlap 4.3e-06 m = 0.0043 x the radius, atom id 7 ")) << notes;
  EXPECT_TRUE(contains(notes, "accepted")) << notes;
  // Beyond the guard's limit (0.3 r): refused with the atom named.
  dem::LammpsData deep = d;
  const double a5 = std::atan2(d.x[3 * 4 + 1], d.x[3 * 4]);
  deep.x[3 * 4] = (R - 0.65 * r) * std::cos(a5), deep.x[3 * 4 + 1] = (R - 0.65 * r) * std::sin(a5);
  std::string msg = errorOf([&] { dem::setupScene(dem::loadScene(writeScene("settled_deep", text, deep))); });
  EXPECT_TRUE(contains(msg, "key 'initial.lammps_data'")) << msg;
  EXPECT_TRUE(contains(msg, "atom id 5 ")) << msg;
  EXPECT_TRUE(contains(msg, "overlaps the drum wall")) << msg;
  EXPECT_TRUE(contains(msg, "= 0.35 x its radius, beyond the limit 0.3")) << msg;
  // ... unless relaxed: then pushed inside.
  const dem::SceneSetup rel =
      dem::setupScene(dem::loadScene(writeScene("settled_deep_relax", text, deep), {"initial.relax_overlaps=true"}));
  EXPECT_LE(std::hypot(rel.init.x[3 * 4], rel.init.x[3 * 4 + 1]) + r, R * (1 + 1e-12));
  // A centre outside the drum is refused whatever the overlap limit.
  dem::LammpsData outside = d;
  outside.x[3 * 2] = (R + 0.1 * r) * std::cos(std::atan2(d.x[3 * 2 + 1], d.x[3 * 2]));
  outside.x[3 * 2 + 1] = (R + 0.1 * r) * std::sin(std::atan2(d.x[3 * 2 + 1], d.x[3 * 2]));
  msg = errorOf([&] {
    dem::setupScene(dem::loadScene(writeScene("settled_out", text, outside), {"initial.relax_overlaps=true"}));
  });
  EXPECT_TRUE(contains(msg, "atom id 3 ")) << msg;
  EXPECT_TRUE(contains(msg, "centre lies at r = ")) << msg;
  EXPECT_TRUE(contains(msg, "outside the drum")) << msg;
}

TEST(InitialState, SettledBoxBedOnItsPlaneWallsIsAccepted) {
  // A walled box (z: planes at 0 and 10 mm): a layer resting on the floor at 0.43 % overlap,
  // one particle touching the ceiling at 0.2 %.
  const double L = 0.01, r = 1e-3;
  dem::LammpsData d;
  d.n_types = 1;
  d.lo = {0, 0, 0};
  d.hi = {L, L, L};
  long long id = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) addAtom(d, id++, r, (i + 0.5) * 2.4e-3, (j + 0.5) * 2.4e-3, r - 0.0043 * r);
  addAtom(d, id++, r, 5e-3, 5e-3, L - r + 0.002 * r);
  const std::string text = R"(kind = "box"
[initial]
lammps_data = "atoms.data"
[box]
periodic = [true, true, false]
steps = 10
[run]
gravity = [0.0, 0.0, -9.81]
[[species]]
name = "glass"
youngs_modulus = 5e7
poisson_ratio = 0.25
friction = 0.3
[wall]
youngs_modulus = 5e7
poisson_ratio = 0.25
friction = 0.3
[model]
normal = "hertz"
tangential = "none"
)";
  const dem::SceneSetup su = dem::setupScene(dem::loadScene(writeScene("box_settled", text, d)));
  EXPECT_EQ(su.init.x, d.x);
  const std::string notes = joined(su.notes);
  EXPECT_TRUE(contains(notes, "largest particle-wall overlap 4.3e-06 m = 0.0043 x the radius, atom id 1 ")) << notes;
  EXPECT_TRUE(contains(notes, "plane wall at z = 0 m")) << notes;
  dem::LammpsData deep = d;
  deep.x[3 * 16 + 2] = L - 0.5 * r;  // id 17 half a radius into the ceiling
  const std::string msg = errorOf([&] { dem::setupScene(dem::loadScene(writeScene("box_deep", text, deep))); });
  EXPECT_TRUE(contains(msg, "atom id 17 ")) << msg;
  EXPECT_TRUE(contains(msg, "overlaps the plane wall at z = 0.01 m by 0.0005 m = 0.5 x its radius, beyond the limit 0.3")) << msg;
}

TEST(InitialState, RelaxKeysAreValidated) {
  const dem::LammpsData d = fortyPercentFile();
  const std::string path = writeScene("keys", tumblerScene(kDrum40, kDepth40), d);
  std::string msg = errorOf([&] { dem::loadScene(path, {"initial.relax_target=0.3"}); });
  EXPECT_TRUE(contains(msg, path + ": key 'initial.relax_target': value 0.3 is not allowed: must be ")) << msg;
  msg = errorOf([&] { dem::loadScene(path, {"initial.relax_target=0"}); });
  EXPECT_TRUE(contains(msg, "key 'initial.relax_target': value 0 is not allowed")) << msg;
  msg = errorOf([&] { dem::loadScene(path, {"initial.relax_max_iterations=10.0"}); });
  EXPECT_TRUE(contains(msg, "key 'initial.relax_max_iterations': value 10.0 is not allowed: must be an integer")) << msg;
  msg = errorOf([&] { dem::loadScene(path, {"initial.relax_overlaps=1"}); });
  EXPECT_TRUE(contains(msg, "key 'initial.relax_overlaps': value 1 is not allowed: must be true or false")) << msg;
}

// ------------------------------------------------------------------ a "mixed" start is mixed
namespace {
/// Moments of C = k v0 / (k v0 + (n - k) v1), k ~ Binomial(n, q): the volume concentration of a
/// cell of n particles whose species are drawn independently (number fraction q of species 0).
struct Moments { double mean = 0, var = 0, m4 = 0; };
Moments binomialConcentration(int n, double q, double v0, double v1) {
  std::vector<double> pk(std::size_t(n) + 1), c(std::size_t(n) + 1);
  for (int k = 0; k <= n; ++k) {
    pk[std::size_t(k)] = std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                                  k * std::log(q) + (n - k) * std::log1p(-q));
    c[std::size_t(k)] = k * v0 / (k * v0 + (n - k) * v1);
  }
  Moments m;
  for (int k = 0; k <= n; ++k) m.mean += pk[std::size_t(k)] * c[std::size_t(k)];
  for (int k = 0; k <= n; ++k) {
    const double d = c[std::size_t(k)] - m.mean;
    m.var += pk[std::size_t(k)] * d * d;
    m.m4 += pk[std::size_t(k)] * d * d * d * d;
  }
  return m;
}

/// IS^2 expected for a random mixture in the fill's own cells (same cells and rule as
/// dem::segregationStats: squares of side cs, edges at multiples of cs, >= 10 particles), with
/// its standard deviation. E[sum (C_i - Cbar)^2] = (1 - 1/N) sum Var_i + sum (m_i - mbar)^2.
struct Expectation { double is2 = 0, sd = 0, measured_is = 0; int cells = 0; };
Expectation expectedIS2(const dem::TumblerFill& f, double R, double cs) {
  const int m = int(std::ceil(R / cs)), side = 2 * m;
  std::vector<int> n(std::size_t(side * side), 0), n0(std::size_t(side * side), 0);
  for (std::size_t p = 0; p < f.size(); ++p) {
    const int i = int(std::floor(f.x[p] / cs)) + m, j = int(std::floor(f.y[p] / cs)) + m;
    ++n[std::size_t(j * side + i)];
    n0[std::size_t(j * side + i)] += f.species[p] == 0;
  }
  long tot = 0, tot0 = 0;
  for (std::size_t c = 0; c < n.size(); ++c)
    if (n[c] >= 10) tot += n[c], tot0 += n0[c];
  const double q = double(tot0) / double(tot);
  double v[2] = {0, 0};
  for (std::size_t p = 0; p < f.size(); ++p) v[f.species[p]] = std::pow(f.radius[p], 3);
  std::vector<Moments> mo;
  for (std::size_t c = 0; c < n.size(); ++c)
    if (n[c] >= 10) mo.push_back(binomialConcentration(n[c], q, v[0], v[1]));
  const double N = double(mo.size());
  double mbar = 0, svar = 0, sm4 = 0, sdev = 0;
  for (const Moments& x : mo) mbar += x.mean / N;
  for (const Moments& x : mo) svar += x.var, sm4 += x.m4 - x.var * x.var, sdev += (x.mean - mbar) * (x.mean - mbar);
  const dem::SegregationStats st = dem::segregationStats(f.x, f.y, f.radius, f.species, R, cs);
  const double norm = N * st.c_mean * (1 - st.c_mean);
  Expectation e;
  e.is2 = ((1 - 1 / N) * svar + sdev) / norm;
  e.sd = std::sqrt(sm4) / norm;
  e.measured_is = st.is;
  e.cells = st.cells_used;
  return e;
}
}  // namespace

TEST(InitialState, MixedStartIsWithinTheBinomialExpectationOfItsCells) {
  // The 0.75 / 1.0 mm bed of issue 17 (50/50 by volume), cells of 3 large diameters.
  const std::vector<dem::SpeciesSpec> sp = [] {
    std::vector<dem::SpeciesSpec> s(2);
    s[0].name = "small", s[0].radius = 0.375e-3, s[0].density = 2500, s[0].fraction = 0.5;
    s[1].name = "large", s[1].radius = 0.5e-3, s[1].density = 2500, s[1].fraction = 0.5;
    return s;
  }();
  dem::TumblerSpec t;
  t.diameter = 0.05, t.depth = 3e-3, t.fill_fraction = 0.4, t.initial = "mixed";
  const double R = 0.025, cs = 3e-3;
  for (unsigned long long seed : {1ull, 2ull, 3ull}) {
    const dem::TumblerFill f = dem::fillTumbler(t, sp, seed);
    const Expectation e = expectedIS2(f, R, cs);
    ASSERT_GT(e.cells, 50);
    // 3 standard deviations of IS^2 for a random mixture of these cells.
    EXPECT_NEAR(e.measured_is * e.measured_is, e.is2, 3 * e.sd)
        << "seed " << seed << ": IS " << e.measured_is << ", binomial sqrt(E IS^2) " << std::sqrt(e.is2) << " +- "
        << e.sd / (2 * std::sqrt(e.is2)) << " (" << e.cells << " cells, " << f.relax_sweeps << " sweeps)";
    std::printf("[ mixed    ] seed %llu: IS %.4f, binomial %.4f (sd of IS ~%.4f), %d cells, %zu particles, %ld sweeps\n",
                seed, e.measured_is, std::sqrt(e.is2), e.sd / (2 * std::sqrt(e.is2)), e.cells, f.size(), f.relax_sweeps);
  }
  // The old patchwork (now "blocks") is far outside it: the test can tell them apart.
  t.initial = "blocks";
  const dem::TumblerFill b = dem::fillTumbler(t, sp, 1);
  const Expectation eb = expectedIS2(b, R, cs);
  std::printf("[ blocks   ] IS %.4f, binomial %.4f (sd ~%.4f), %d cells\n", eb.measured_is, std::sqrt(eb.is2),
              eb.sd / (2 * std::sqrt(eb.is2)), eb.cells);
  EXPECT_GT(eb.measured_is * eb.measured_is, eb.is2 + 3 * eb.sd);
}

}  // namespace t_initial_state

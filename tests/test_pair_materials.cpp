// Per-pair materials (issue 13 part 1): [[pair]] tables override the combining rules of friction,
// yield stress, work of adhesion, Hamaker constant and rolling coefficients for one species pair
// or species-wall pair. Parsing and every refusal, the override reaching the pair tables (in both
// orders, and only for its pair), and a sliding sphere decelerating at mu_pair g.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "dem/laws/hertz.hpp"
#include "dem/laws/mindlin.hpp"
#include "model_factory.hpp"
#include "scene.hpp"
#include "scene/shear_cell_setup.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"
#include "test_util.hpp"

namespace t_pair_materials {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using dem::test::errorOf;

constexpr double kR = 1e-3, kRho = 2500, kE = 1e8, kNu = 0.3, kG = 9.81;

struct Model_ {
  std::string normal = "hertz", tangential = "mindlin", cohesion, rolling = "none";
};

/// An impact on the plane with two species, "glass" (mu 0.5, p_y 5 MPa, Gamma 0.05, A 6.5e-20,
/// mu_r 0.05) and "steel" (mu 0.5, p_y 8 MPa, Gamma 0.08, A 8e-20, mu_r 0.1), and a wall (mu 0.6,
/// p_y 0, Gamma 0.02, A 1e-19, mu_r 0.15); every material key given (inert when its effect is off).
/// `pairs` follows the tables; a leading "TOP:" puts it at the top level instead (a bare key).
std::string sceneText(const std::string& pairs, const Model_& m = {}) {
  const bool top = pairs.rfind("TOP:", 0) == 0;
  std::string s = (top ? pairs.substr(4) : "") + "kind = \"impact\"\n[run]\nduration = 1e-4\ndt_fraction = 0.05\n";
  const char* names[] = {"glass", "steel"};
  const char* yield[] = {"5e6", "8e6"};
  const char* gamma[] = {"0.05", "0.08"};
  const char* hamaker[] = {"6.5e-20", "8e-20"};
  const char* mu_r[] = {"0.05", "0.1"};
  for (int k = 0; k < 2; ++k)
    s += std::string("[[species]]\nname = \"") + names[k] + "\"\nradius = 1e-3\ndensity = 2500\nyoungs_modulus = 1e8\n" +
         "poisson_ratio = 0.3\nfriction = 0.5\nyield_stress = " + yield[k] + "\nsurface_energy = " + gamma[k] +
         "\nhamaker = " + hamaker[k] + "\nrolling_friction = " + mu_r[k] + "\n";
  s += "[wall]\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nfriction = 0.6\nsurface_energy = 0.02\nhamaker = 1e-19\n"
       "rolling_friction = 0.15\n";
  s += "[model]\nnormal = \"" + m.normal + "\"\ntangential = \"" + m.tangential + "\"\ncohesion = [" + m.cohesion +
       "]\nrolling = \"" + m.rolling + "\"\n";
  s += "[impact]\ntarget = \"plane\"\nspeed = 0.5\n";
  return top ? s : s + pairs;
}

const Model_ kThornton{"thornton", "mindlin", "", "none"};
const Model_ kNing{"thornton_ning", "thornton_yin", "", "epsd"};
const Model_ kVdw{"hertz", "mindlin", "\"van_der_waals\"", "constant_torque"};

const std::string kTwoPairs =
    "[[pair]]\nspecies = [\"steel\", \"glass\"]\nfriction = 0.2\nyield_stress = 3e6\n"
    "[[pair]]\nspecies = [\"wall\", \"steel\"]\nfriction = 0.05\nrolling_friction = 0.3\n";

/// Entry (a, b) of materialTable's (n+1) x (n+1) layout.
const PairMaterial& at(const std::vector<PairMaterial>& t, int n, int a, int b) { return t[size_t(a) * (n + 1) + b]; }

}  // namespace

TEST(PairMaterials, ParseInEitherOrderRoundTripAndSet) {
  const Scene s = parseScene(sceneText(kTwoPairs, kThornton), "x.toml");
  ASSERT_EQ(s.pairs.size(), 2u);
  EXPECT_EQ(s.pairs[0].a, 0);  // glass
  EXPECT_EQ(s.pairs[0].b, 1);  // steel
  EXPECT_EQ(s.pairs[0].friction, 0.2);
  EXPECT_EQ(s.pairs[0].yield_stress, 3e6);
  EXPECT_FALSE(s.pairs[0].surface_energy || s.pairs[0].hamaker || s.pairs[0].rolling_friction ||
               s.pairs[0].rolling_damping);
  EXPECT_EQ(s.pairs[1].a, 1);  // steel
  EXPECT_EQ(s.pairs[1].b, 2);  // the wall = species.size()
  EXPECT_EQ(s.pairs[1].friction, 0.05);
  EXPECT_EQ(s.pairs[1].rolling_friction, 0.3);
  EXPECT_FALSE(s.pairs[1].yield_stress);
  // The stored text parses to the same pairs; --set reaches pair.<index>.<key>.
  const Scene again = parseScene(s.text, "again.toml");
  ASSERT_EQ(again.pairs.size(), 2u);
  EXPECT_EQ(again.pairs[1].b, 2);
  EXPECT_EQ(again.pairs[0].yield_stress, 3e6);
  const Scene set = parseScene(sceneText(kTwoPairs, kThornton), "x.toml",
                               {"pair.0.friction=0.25", "pair.1.rolling_damping=0.5", "pair.1.species=[\"glass\", \"wall\"]"});
  EXPECT_EQ(set.pairs[0].friction, 0.25);
  EXPECT_EQ(set.pairs[1].rolling_damping, 0.5);
  EXPECT_EQ(set.pairs[1].a, 0);
  EXPECT_EQ(set.pairs[1].b, 2);
  // No [[pair]]: no overrides.
  EXPECT_TRUE(parseScene(sceneText(""), "x.toml").pairs.empty());
}

TEST(PairMaterials, EveryBadPairIsRefusedNamingFileKeyValueAndWhatIsAllowed) {
  const std::string p = "[[pair]]\nspecies = [\"glass\", \"steel\"]\n";
  struct Case {
    std::string text;
    Model_ model;
    std::vector<std::string> overrides;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"[[pair]]\nspecies = [\"glass\", \"sand\"]\nfriction = 0.2\n", {}, {},
       {"key 'pair.0.species'", "value [\"glass\", \"sand\"]", "\"sand\" is not a species name",
        "\"glass\" | \"steel\"", "\"wall\""}},
      {p + "friction = 0.2\n[[pair]]\nspecies = [\"steel\", \"glass\"]\nfriction = 0.3\n", {}, {},
       {"key 'pair.1.species'", "(\"glass\", \"steel\") is already given by pair.0", "once"}},
      {"[[pair]]\nspecies = [\"wall\", \"wall\"]\nfriction = 0.2\n", {}, {}, {"key 'pair.0.species'", "walls never touch"}},
      {"[[pair]]\nspecies = [\"glass\"]\nfriction = 0.2\n", {}, {}, {"key 'pair.0.species'", "1 element(s) given"}},
      {"[[pair]]\nspecies = [0, 1]\nfriction = 0.2\n", {}, {}, {"key 'pair.0.species'", "element 0 is an integer"}},
      {"[[pair]]\nspecies = \"glass\"\nfriction = 0.2\n", {}, {}, {"key 'pair.0.species'", "got a string"}},
      {"[[pair]]\nfriction = 0.2\n", {}, {}, {"key 'pair.0.species'", "required key is missing", "two names"}},
      {p, {}, {}, {"key 'pair.0'", "no override key", "friction, yield_stress, surface_energy, hamaker"}},
      {p + "friction = -0.1\n", {}, {}, {"key 'pair.0.friction': value -0.1 is not allowed: must be >= 0"}},
      {p + "yield_stress = 0\n", kThornton, {}, {"key 'pair.0.yield_stress': value 0 is not allowed: must be > 0 Pa"}},
      {p + "yield_stress = -1.0\n", {}, {}, {"key 'pair.0.yield_stress': value -1.0 is not allowed: must be >= 0 Pa"}},
      {p + "surface_energy = 0\n", kNing, {}, {"key 'pair.0.surface_energy'", "value 0", "> 0 J/m^2"}},
      {p + "hamaker = 0.0\n", kVdw, {}, {"key 'pair.0.hamaker'", "value 0.0", "> 0 J"}},
      {p + "rolling_friction = 1.5\n", {}, {}, {"key 'pair.0.rolling_friction'", "value 1.5", "in [0, 1]"}},
      {p + "rolling_damping = -0.1\n", {}, {}, {"key 'pair.0.rolling_damping'", "value -0.1", "in [0, 1]"}},
      {p + "friction = \"high\"\n", {}, {}, {"key 'pair.0.friction'", "\"high\"", "a string"}},
      {p + "frictoin = 0.2\n", {}, {}, {"key 'pair.0.frictoin'", "did you mean 'friction'", "in [[pair]]"}},
      {"[pair]\nspecies = [\"glass\", \"steel\"]\nfriction = 0.2\n", {}, {}, {"key 'pair'", "array of tables [[pair]]"}},
      {"TOP:pair = [1]\n", {}, {}, {"key 'pair.0'", "must be a table ([[pair]])"}},
      {"[[pair]]\nspecies = [\"wall\", \"glass\"]\nfriction = 0.2\n", {}, {"species.1.name=\"wall\""},
       {"key 'pair.0.species'", "\"wall\" is ambiguous"}},
      {p + "friction = 0.2\n", {}, {"pair.2.friction=0.1"}, {"--set key 'pair.2.friction'", "no pair 2", "indices 0-0"}},
      {p + "friction = 0.2\n", {}, {"pair.0.frict=0.1"}, {"--set key 'pair.0.frict'", "of [[pair]]", "friction"}},
      {p + "friction = 0.2\n", {}, {"pair.friction=0.1"}, {"--set key 'pair.friction'", "pair.<index>.<key>"}},
      {p + "friction = 0.2\n", {}, {"pair.0.friction=-1"}, {"key 'pair.0.friction': value -1 is not allowed"}},
      {"", {}, {"pair.0.friction=0.1"}, {"--set key 'pair.0.friction'", "0 [[pair]] table(s)"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text + (c.overrides.empty() ? "" : " --set " + c.overrides[0]));
    const std::string msg = errorOf([&] { parseScene(sceneText(c.text, c.model), "bad.toml", c.overrides); });
    EXPECT_EQ(msg.rfind("bad.toml: ", 0), 0u) << msg;
    for (const auto& part : c.parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

// A key whose effect is off is accepted (and range-checked), like the species' keys, and inert:
// hertz does not yield, no van der Waals, no adhesion, no rolling law.
TEST(PairMaterials, KeysOfAnEffectThatIsOffAreAcceptedAndInert) {
  const Scene s = parseScene(sceneText("[[pair]]\nspecies = [\"glass\", \"wall\"]\nyield_stress = 0\nsurface_energy = 0.3\n"
                                       "hamaker = 0\nrolling_friction = 0.9\nrolling_damping = 0\n"),
                             "x.toml");
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_EQ(s.pairs[0].surface_energy, 0.3);
  const auto t = materialTable(s);
  for (const auto& m : t) EXPECT_EQ(m.yield_stress, real(0));  // hertz: no yield anywhere
  EXPECT_EQ(at(t, 2, 0, 2).mu, real(0.5));                        // the rule: min(0.5, 0.6)
  EXPECT_EQ(buildRolling(s).kind, RollingSet::None);
}

TEST(PairMaterials, MaterialTableTakesTheOverrideInBothOrdersAndOnlyThere) {
  const Scene s = parseScene(sceneText(kTwoPairs, kThornton), "x.toml");
  const Scene plain = parseScene(sceneText("", kThornton), "x.toml");
  const auto t = materialTable(s), r = materialTable(plain);
  const int n = 2;
  ASSERT_EQ(t.size(), 9u);
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}) {  // glass-steel
    EXPECT_EQ(at(t, n, a, b).mu, real(0.2));
    EXPECT_EQ(at(t, n, a, b).yield_stress, real(3e6));
  }
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{1, 2}, {2, 1}}) {  // steel-wall
    EXPECT_EQ(at(t, n, a, b).mu, real(0.05));
    EXPECT_EQ(at(t, n, a, b).yield_stress, real(8e6));  // not overridden: the rule (the wall never yields)
  }
  EXPECT_EQ(at(r, n, 0, 1).mu, real(0.5));  // the rules the overrides replace
  EXPECT_EQ(at(r, n, 0, 1).yield_stress, real(5e6));
  EXPECT_EQ(at(r, n, 1, 2).mu, real(0.5));
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, 0}, {1, 1}, {0, 2}, {2, 0}, {2, 2}}) {
    EXPECT_EQ(at(t, n, a, b).mu, at(r, n, a, b).mu) << a << "," << b;
    EXPECT_EQ(at(t, n, a, b).yield_stress, at(r, n, a, b).yield_stress) << a << "," << b;
  }
  for (size_t k = 0; k < t.size(); ++k) {  // the elastic constants are never overridden
    EXPECT_EQ(t[k].E_star, r[k].E_star);
    EXPECT_EQ(t[k].G_star, r[k].G_star);
  }
  EXPECT_EQ(setupScene(s).materials[1].mu, real(0.2));  // setupScene uses the same table
}

TEST(PairMaterials, AdhesionAndRollingTablesTakeTheOverrideInBothOrders) {
  const Scene s = parseScene(sceneText("[[pair]]\nspecies = [\"glass\", \"steel\"]\nsurface_energy = 0.3\n"
                                       "rolling_friction = 0.2\nrolling_damping = 0.7\n"
                                       "[[pair]]\nspecies = [\"glass\", \"wall\"]\nsurface_energy = 0.01\n",
                                       kNing),
                             "x.toml");
  const ThorntonNingNormal ning = buildLaw(s, LawTag<ThorntonNingNormal>{});
  const ThorntonYinTangential yin = buildLaw(s, LawTag<ThorntonYinTangential>{});
  for (const auto* g : {&ning.gamma, &yin.gamma}) {
    EXPECT_EQ((*g)[0][1], real(0.3));
    EXPECT_EQ((*g)[1][0], real(0.3));
    EXPECT_EQ((*g)[0][2], real(0.01));
    EXPECT_EQ((*g)[2][0], real(0.01));
    EXPECT_NEAR(double((*g)[1][1]), 0.08, 1e-6);                      // sqrt(G_i G_j) elsewhere
    EXPECT_NEAR(double((*g)[1][2]), std::sqrt(0.08 * 0.02), 1e-6);
    EXPECT_NEAR(double((*g)[0][0]), 0.05, 1e-6);
  }
  const RollingSet roll = buildRolling(s);
  ASSERT_EQ(roll.kind, RollingSet::Epsd);
  EXPECT_EQ(roll.epsd.mu_r[0][1], real(0.2));
  EXPECT_EQ(roll.epsd.mu_r[1][0], real(0.2));
  EXPECT_EQ(roll.epsd.eta_r[0][1], real(0.7));
  EXPECT_EQ(roll.epsd.eta_r[1][0], real(0.7));
  EXPECT_NEAR(double(roll.epsd.mu_r[0][2]), 0.5 * (0.05 + 0.15), 1e-7);  // arithmetic mean elsewhere
  EXPECT_NEAR(double(roll.epsd.eta_r[0][2]), 0.3, 1e-7);

  const Scene v = parseScene(sceneText("[[pair]]\nspecies = [\"wall\", \"steel\"]\nhamaker = 2e-19\n"
                                       "rolling_friction = 0.4\n",
                                       kVdw),
                             "x.toml");
  const VanDerWaals vdw = buildLaw(v, LawTag<VanDerWaals>{});
  EXPECT_EQ(vdw.hamaker[1][2], real(2e-19));
  EXPECT_EQ(vdw.hamaker[2][1], real(2e-19));
  EXPECT_NEAR(double(vdw.hamaker[0][1]) / std::sqrt(6.5e-20 * 8e-20), 1.0, 1e-6);
  EXPECT_NEAR(double(vdw.hamaker[0][2]) / std::sqrt(6.5e-20 * 1e-19), 1.0, 1e-6);
  const RollingSet ct = buildRolling(v);
  ASSERT_EQ(ct.kind, RollingSet::Constant);
  EXPECT_EQ(ct.constant.mu_r[1][2], real(0.4));
  EXPECT_EQ(ct.constant.mu_r[2][1], real(0.4));
  EXPECT_NEAR(double(ct.constant.mu_r[0][1]), 0.075, 1e-7);
}

// The shear cell runs with its floor and lid beads as two extra species of wall material: a
// (species, wall) override holds against the beads too, and the wall index moves past them.
TEST(PairMaterials, ShearCellBeadsAreWallMaterialForTheOverride) {
  Scene s = parseScene(sceneText("[[pair]]\nspecies = [\"steel\", \"wall\"]\nfriction = 0.1\n"
                                 "[[pair]]\nspecies = [\"glass\", \"steel\"]\nfriction = 0.3\n"),
                       "x.toml");
  s.shear.mold_radius = kR;
  const Scene e = withMoldSpecies(s);
  ASSERT_EQ(e.species.size(), 4u);
  const auto t = materialTable(e);
  const int n = 4;
  for (int w : {2, 3, 4}) {  // floor beads, lid beads, wall
    EXPECT_EQ(at(t, n, 1, w).mu, real(0.1)) << w;
    EXPECT_EQ(at(t, n, w, 1).mu, real(0.1)) << w;
    EXPECT_EQ(at(t, n, 0, w).mu, real(0.5)) << w;  // glass keeps the rule
  }
  EXPECT_EQ(at(t, n, 0, 1).mu, real(0.3));
}

// A sphere launched without spin slides on the plane, decelerating at a = mu g while friction
// spins it up at 5 mu g / (2R); the slip v - (-w R) vanishes at t = 2 v0 / (7 mu g), and it rolls
// on at 5/7 v0. The glass-wall pair's friction 0.2 replaces the rule min(0.5, 0.6) = 0.5, which
// the steel sphere (no override) still follows.
TEST(PairMaterials, PairFrictionSetsTheSlidingDecelerationOfASphereOnThePlane) {
  const Scene s = parseScene(sceneText("[[pair]]\nspecies = [\"glass\", \"wall\"]\nfriction = 0.2\n"), "x.toml");
  const std::vector<PairMaterial> table = materialTable(s);
  const double v0 = 0.1;
  for (const auto& [species, mu] : std::vector<std::pair<int, double>>{{0, 0.2}, {1, 0.5}}) {
    SCOPED_TRACE(species);
    const double m = 4.0 / 3.0 * M_PI * kR * kR * kR * kRho;
    const double E_star = double(at(table, 2, species, 2).E_star);
    const double delta = std::pow(m * kG / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);  // static Hertz overlap
    InitialState init;
    init.x = {0.0, kR - delta, 0.0};
    init.v = {v0, 0.0, 0.0};
    init.w = {0.0, 0.0, 0.0};
    init.radius = {kR};
    init.density = {kRho};
    init.species = {species};
    Domain dom;
    for (int k = 0; k < 3; ++k) { dom.lo[k] = -0.1; dom.hi[k] = 0.1; }
    WallSet walls;
    walls.n_planes = 1;
    walls.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
    SimulationParams prm;
    prm.dt = 2e-6;
    prm.skin = 0.2 * kR;
    prm.gravity = {0, -real(kG), 0};
    using HM = Model<HertzNormal, MindlinTangential>;
    Simulation<Kokkos::DefaultHostExecutionSpace, HM> sim(init, dom, walls, table, 2, prm);
    const double t_roll = 2 * v0 / (7 * mu * kG), t_half = 0.5 * t_roll;
    double v_half = 0, t_stick = -1, v = 0, wz = 0;
    bool half_seen = false;
    while (sim.time() < 1.3 * t_roll) {
      sim.step();
      auto vh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
      auto wh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().w);
      v = double(vh(0, 0));
      wz = double(wh(0, 2));
      if (!half_seen && sim.time() >= t_half) {  // the error against v0 - mu g t
        v_half = v - (v0 - mu * kG * sim.time());
        half_seen = true;
      }
      if (t_stick < 0 && v + wz * kR <= 1e-3 * v0) t_stick = sim.time();
    }
    std::printf("species %d, mu %.2f: velocity error at t_roll/2 %.3g m/s (mu g t = %.4g m/s); slip ends at %.6g s "
                "(analytic %.6g s); v = %.5f v0\n",
                species, mu, v_half, mu * kG * t_half, t_stick, t_roll, v / v0);
    ASSERT_TRUE(half_seen);
    EXPECT_LT(std::abs(v_half), 0.02 * mu * kG * t_half);  // the rule (or the override) would miss by 150 % (60 %)
    EXPECT_NEAR(t_stick, t_roll, 0.02 * t_roll);
    EXPECT_NEAR(v / v0, 5.0 / 7.0, 0.005);
  }
}

}  // namespace t_pair_materials

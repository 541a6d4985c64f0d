// Scene parsing and validation (src/scene.cpp): every shipped scene parses and keeps the promises
// its comments make; every bad input is refused with a SceneError naming the file and the key;
// --set overrides apply before validation.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "scene.hpp"
#include "timestep.hpp"

namespace fs = std::filesystem;
using dem::SceneError;

namespace {

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes";
const std::string kBad = std::string(DEM_TEST_DATA_DIR) + "/bad_scenes";
constexpr double kPi = 3.14159265358979323846;

/// The SceneError message of `f()`, or a test failure if it does not throw one.
using dem::test::errorOf;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Effective Young's modulus of a pair, 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 (eq. 4.6).
double effectiveModulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}
/// Hertz contact duration t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson, Contact Mechanics 11.2).
double hertzContactTime(double mstar, double rstar, double estar, double v) {
  return 2.87 * std::pow(mstar * mstar / (rstar * estar * estar * v), 0.2);
}
double sphereMass(const dem::SpeciesSpec& s) { return 4.0 / 3.0 * kPi * std::pow(s.radius, 3) * s.density; }

}  // namespace

TEST(Scene, EveryShippedSceneParsesAndItsTextRoundTrips) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    ++count;
    const dem::Scene s = dem::loadScene(entry.path().string());
    EXPECT_EQ(s.source, entry.path().string());
    ASSERT_FALSE(s.text.empty());
    // The stored text is the scene: parsing it again gives the same values, bit for bit.
    const dem::Scene again = dem::parseScene(s.text, "roundtrip.toml");
    EXPECT_EQ(again.text, s.text);
    ASSERT_EQ(again.species.size(), s.species.size());
    for (std::size_t i = 0; i < s.species.size(); ++i) {
      EXPECT_EQ(again.species[i].radius, s.species[i].radius);
      EXPECT_EQ(again.species[i].yield_stress, s.species[i].yield_stress);
      EXPECT_EQ(again.species[i].contact_angle_deg, s.species[i].contact_angle_deg);
      EXPECT_EQ(again.species[i].surface_energy, s.species[i].surface_energy);
    }
    EXPECT_EQ(again.cohesion.capillary, s.cohesion.capillary);
    EXPECT_EQ(again.cohesion.surface_tension, s.cohesion.surface_tension);
    EXPECT_EQ(again.cohesion.adhesion_damping, s.cohesion.adhesion_damping);
    EXPECT_EQ(again.normal, s.normal);
    EXPECT_EQ(again.tangential, s.tangential);
    // Every shipped scene also passes the run's time-step check (>= 10 steps per Hertz
    // collision at run.max_impact_speed, src/timestep.cpp).
    EXPECT_NO_THROW(dem::chooseTimeStep(s));
    EXPECT_EQ(again.run.dt_fraction, s.run.dt_fraction);
    EXPECT_EQ(again.run.duration, s.run.duration);
    EXPECT_EQ(again.tumbler.rpm, s.tumbler.rpm);
    EXPECT_EQ(again.impact.speed, s.impact.speed);
  }
  EXPECT_GE(count, 9);
}

TEST(Scene, DefaultTumblerHoldsAbout1500To3000Particles) {
  const dem::Scene s = dem::loadScene(kScenes + "/tumbler.toml");
  ASSERT_EQ(s.kind, dem::SceneKind::Tumbler);
  ASSERT_EQ(s.species.size(), 2u);
  EXPECT_EQ(s.normal, "thornton");
  EXPECT_EQ(s.tangential, "mindlin");
  EXPECT_EQ(s.tumbler.initial, "segregated");
  const auto& t = s.tumbler;
  // Solids volume = bed area * depth * solid fraction; random packings span 0.55-0.64.
  const double bed = kPi * t.diameter * t.diameter / 4 * t.fill_fraction * t.depth;
  for (double phi : {0.55, 0.64}) {
    double n = 0;
    for (const auto& sp : s.species) n += phi * bed * sp.fraction / (4.0 / 3.0 * kPi * std::pow(sp.radius, 3));
    EXPECT_GT(n, 1500) << "phi " << phi;
    EXPECT_LT(n, 3000) << "phi " << phi;
  }
  // A snapshot every 1/8 revolution.
  EXPECT_NEAR(s.run.snapshot_interval, 60.0 / t.rpm / 8, 1e-12);
}

TEST(Scene, ImpactScenesLastLongerThanTheirContactAndMatchTheirRegime) {
  {  // elastic sphere on plane: Hertz, head-on, the run covers >= 2 contact times
    const dem::Scene s = dem::loadScene(kScenes + "/impact_plane_elastic.toml");
    const auto& p = s.species[0];
    EXPECT_EQ(s.normal, "hertz");
    EXPECT_EQ(s.impact.angle_deg, 0.0);
    const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, s.wall.youngs_modulus, s.wall.poisson_ratio);
    const double tc = hertzContactTime(sphereMass(p), p.radius, es, s.impact.speed);
    EXPECT_GT(s.run.duration, 2 * tc);
    EXPECT_LT(s.run.duration, 10 * tc);  // "short": contact time plus a margin
  }
  {  // plastic: Thornton, impact speed several times the yield velocity
    const dem::Scene s = dem::loadScene(kScenes + "/impact_plane_plastic.toml");
    const auto& p = s.species[0];
    EXPECT_EQ(s.normal, "thornton");
    const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, s.wall.youngs_modulus, s.wall.poisson_ratio);
    // Thornton (1997) eq. 13: V_y = 1.56 (py^5 / (E*^4 rho))^(1/2).
    const double vy = 1.56 * std::sqrt(std::pow(p.yield_stress, 5) / (std::pow(es, 4) * p.density));
    EXPECT_GT(s.impact.speed, 3 * vy);
    const double tc = hertzContactTime(sphereMass(p), p.radius, es, s.impact.speed);
    EXPECT_GT(s.run.duration, 2 * tc);
    EXPECT_LT(s.run.duration, 10 * tc);
  }
  {  // oblique: starts in gross sliding (psi_1 > 1), Maw et al. (1976)
    const dem::Scene s = dem::loadScene(kScenes + "/impact_oblique.toml");
    const auto& p = s.species[0];
    EXPECT_EQ(s.impact.angle_deg, 45.0);
    const double mu = std::min(p.friction, s.wall.friction);
    const double psi1 = 2 * (1 - p.poisson_ratio) * std::tan(s.impact.angle_deg * kPi / 180) /
                        ((2 - p.poisson_ratio) * mu);
    EXPECT_GT(psi1, 1.0);
  }
  {  // two spheres: both species in range, no wall needed
    const dem::Scene s = dem::loadScene(kScenes + "/impact_spheres.toml");
    EXPECT_EQ(s.impact.target, "sphere");
    EXPECT_NE(s.impact.species, s.impact.target_species);
    const auto &a = s.species[s.impact.species], &b = s.species[s.impact.target_species];
    const double ms = sphereMass(a) * sphereMass(b) / (sphereMass(a) + sphereMass(b));
    const double rs = a.radius * b.radius / (a.radius + b.radius);
    const double tc = hertzContactTime(ms, rs, effectiveModulus(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus, b.poisson_ratio), s.impact.speed);
    EXPECT_GT(s.run.duration, 2 * tc);
    // max_impact_speed defaults to the impact speed when not given.
    EXPECT_EQ(s.run.max_impact_speed, s.impact.speed);
  }
}

// Each file in tests/data/bad_scenes/ with the key (or phrase) its error must name.
TEST(Scene, EveryBadSceneIsRefusedNamingFileAndKey) {
  const std::map<std::string, std::vector<std::string>> expect = {
      {"empty", {"key 'kind'", "empty"}},
      {"truncated", {"TOML parse error"}},
      {"binary", {"UTF-8"}},
      {"duplicate_key", {"'rpm'", "duplicate"}},
      {"duplicate_table", {"'tumbler'", "duplicate"}},
      {"unknown_key", {"key 'colour'", "unknown key"}},
      {"unknown_nested_key", {"key 'tumbler.rmp'", "did you mean 'rpm'"}},
      {"unknown_species_key", {"key 'species.0.restitution'", "unknown key"}},
      {"wrong_type", {"key 'tumbler.rpm'", "\"fast\"", "a string"}},
      {"wrong_type_integer", {"key 'run.seed'", "value 1.5", "an integer"}},
      {"missing_required", {"key 'tumbler.diameter'", "missing"}},
      {"nan", {"key 'species.0.density'", "value nan", "finite"}},
      {"inf", {"key 'tumbler.diameter'", "value inf", "finite"}},
      {"negative_radius", {"key 'species.1.radius'", "value -0.0008"}},
      {"negative_rpm", {"key 'tumbler.rpm'", "value -3"}},
      {"zero_density", {"key 'species.0.density'", "value 0.0 is not allowed"}},
      {"poisson_half", {"key 'species.0.poisson_ratio'", "in [0, 0.5)"}},
      {"fractions_sum", {"key 'species.1.fraction'", "sum to 1.2"}},
      {"particle_too_large", {"key 'species.0.radius'", "diameter/4"}},
      {"depth_too_small", {"key 'tumbler.depth'", "3 largest particle diameters"}},
      {"fill_too_high", {"key 'tumbler.fill_fraction'", "in (0, 0.9]"}},
      {"three_species", {"key 'species'", "1 or 2"}},
      {"unknown_model", {"key 'model.normal'", "\"jkr\"", "\"hertz\" | \"thornton\""}},
      {"unknown_model_effect", {"key 'model.cohesion'", "\"liquid_bridge\"", "an array", "a string",
                                "\"capillary\" | \"lubrication\" | \"van_der_waals\" | \"coulomb\""}},
      {"cohesion_unknown_effect", {"key 'model.cohesion'", "\"liquid_bridge\" is not an effect",
                                   "\"capillary\" | \"lubrication\" | \"van_der_waals\" | \"coulomb\""}},
      {"cohesion_duplicate", {"key 'model.cohesion'", "\"capillary\" is listed twice", "distinct"}},
      {"capillary_not_enabled", {"key 'capillary'", "[capillary] given but model.cohesion does not enable 'capillary'"}},
      {"capillary_missing_surface_tension", {"key 'capillary.surface_tension'", "missing", "> 0 N/m"}},
      {"capillary_bad_bridge_volume", {"key 'capillary.bridge_volume_fraction'", "value 0.2", "in (0, 0.1]"}},
      {"capillary_bad_table_points", {"key 'capillary.table_points'", "value 4", "[8, 4096]"}},
      {"capillary_unknown_key", {"key 'capillary.surface_tensoin'", "did you mean 'surface_tension'"}},
      {"contact_angle_90", {"key 'species.1.contact_angle_deg'", "value 90.0", "in [0, 90) deg"}},
      {"wet_not_boolean", {"key 'species.0.wet'", "value 1", "true or false"}},
      {"lubrication_missing_viscosity", {"key 'lubrication.viscosity'", "missing", "Pa s"}},
      {"lubrication_gap_order", {"key 'lubrication.max_gap'", "value 0.02", "must exceed lubrication.min_gap"}},
      {"vdw_missing_hamaker", {"key 'species.1.hamaker'", "missing", "van_der_waals"}},
      {"vdw_missing_wall_hamaker", {"key 'wall.hamaker'", "missing", "van_der_waals"}},
      {"vdw_cutoff_below_min_separation", {"key 'van_der_waals.cutoff'", "value 1e-10", "min_separation = 4e-10"}},
      {"coulomb_missing_cutoff", {"key 'coulomb.cutoff'", "missing"}},
      {"coulomb_cutoff_too_small", {"key 'coulomb.cutoff'", "value 0.002", "2 x the largest radius = 0.0024 m"}},
      {"coulomb_bad_permittivity", {"key 'coulomb.relative_permittivity'", "value 0.5", ">= 1"}},
      {"charge_inf", {"key 'species.0.charge'", "value inf", "finite"}},
      {"thornton_ning_without_surface_energy", {"key 'species.0.surface_energy'", "missing", "thornton_ning"}},
      {"thornton_ning_without_wall_surface_energy", {"key 'wall.surface_energy'", "missing", "thornton_ning"}},
      {"thornton_ning_without_yield", {"key 'species.0.yield_stress'", "missing", "thornton_ning"}},
      {"thornton_yin_without_ning", {"key 'model.tangential'", "\"thornton_yin\"", "requires model.normal = \"thornton_ning\""}},
      {"adhesion_not_enabled", {"key 'adhesion'", "model.normal is not \"thornton_ning\""}},
      {"negative_adhesion_damping", {"key 'adhesion.damping'", "value -0.1", ">= 0"}},
      {"thornton_without_yield", {"key 'species.0.yield_stress'", "thornton"}},
      {"bad_impact_angle", {"key 'impact.angle_deg'", "value 90", "in [0, 90)"}},
      {"impact_species_out_of_range", {"key 'impact.species'", "in [0, 0]"}},
      {"impact_missing_duration", {"key 'run.duration'", "missing"}},
      {"species_not_table", {"key 'species'", "value 3"}},
  };
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(kBad)) {
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    auto it = expect.find(stem);
    ASSERT_NE(it, expect.end()) << "bad scene without an expectation in this test";
    seen.insert(stem);
    const std::string path = entry.path().string();
    const std::string msg = errorOf([&] { dem::loadScene(path); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;  // starts with the file name
    for (const auto& part : it->second) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  EXPECT_EQ(seen.size(), expect.size()) << "an expected bad scene file is missing";
}

TEST(Scene, MessageFormatIsFileKeyValueAllowed) {
  const std::string path = kBad + "/negative_rpm.toml";
  EXPECT_EQ(errorOf([&] { dem::loadScene(path); }),
            path + ": key 'tumbler.rpm': value -3 is not allowed: must be > 0 rev/min");
}

TEST(Scene, ParseErrorsCarryLineAndColumn) {
  {  // the second `rpm = 15.0` follows `rpm = 20.0`: find its line in the file itself
    const std::string path = kBad + "/duplicate_key.toml";
    const std::string text = readFile(path);
    const auto pos = text.find("rpm = 15.0");
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n');
    const std::string msg = errorOf([&] { dem::loadScene(path); });
    EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
  }
  {  // truncated mid-array: the error is on the last line
    const std::string path = kBad + "/truncated.toml";
    const std::string text = readFile(path);
    const auto lines = 1 + std::count(text.begin(), text.end(), '\n');
    const std::string msg = errorOf([&] { dem::loadScene(path); });
    EXPECT_NE(msg.find(path + ":" + std::to_string(lines) + ":"), std::string::npos) << msg;
  }
}

TEST(Scene, DeepHugeAndMissingInputsAreRefusedWithoutCrashing) {
  const int depth = 10000;
  std::vector<std::pair<std::string, std::string>> deep;
  std::string arrays = "v = ", tables = "v = ", dotted = "a", header = "[a";
  for (int i = 0; i < depth; ++i) {
    arrays += "[";
    tables += "{a = ";
    dotted += ".a";
    header += ".a";
  }
  deep.push_back({"arrays", arrays});   // unterminated 10000-deep array
  deep.push_back({"tables", tables});   // unterminated 10000-deep inline table
  deep.push_back({"dotted", dotted + " = 1\n"});   // valid TOML, unknown key 'a'
  deep.push_back({"header", header + "]\nx = 1\n"});
  for (const auto& [name, text] : deep) {
    SCOPED_TRACE(name);
    const std::string msg = errorOf([&] { dem::parseScene(text, "deep.toml"); });
    EXPECT_EQ(msg.rfind("deep.toml:", 0), 0u) << msg;
  }
  // A 2 MiB file is refused before parsing, from disk and from memory.
  const std::string big(2u << 20, '#');
  const fs::path tmp = fs::temp_directory_path() / "dem_test_scene_2mib.toml";
  { std::ofstream(tmp, std::ios::binary) << big; }
  std::string msg = errorOf([&] { dem::loadScene(tmp.string()); });
  EXPECT_NE(msg.find(tmp.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 MiB"), std::string::npos) << msg;
  fs::remove(tmp);
  msg = errorOf([&] { dem::parseScene(big, "big.toml"); });
  EXPECT_NE(msg.find("big.toml: file is 2097152 bytes"), std::string::npos) << msg;
  msg = errorOf([&] { dem::loadScene(kBad + "/no_such_file.toml"); });
  EXPECT_NE(msg.find("no_such_file.toml"), std::string::npos) << msg;
  // Valid UTF-8 is accepted in comments and strings; a lone continuation byte is not.
  const std::string base = readFile(kScenes + "/impact_spheres.toml");
  EXPECT_NO_THROW(dem::parseScene("# Größe – ø\n" + base, "utf8.toml"));
  msg = errorOf([&] { dem::parseScene("# x\n# \x80\n" + base, "latin.toml"); });
  EXPECT_NE(msg.find("latin.toml:2:3: not a text file"), std::string::npos) << msg;
}

TEST(Scene, OverridesApplyBeforeValidation) {
  const std::string path = kScenes + "/tumbler.toml";
  const dem::Scene s = dem::loadScene(
      path, {"tumbler.rpm=15", "tumbler.initial=\"mixed\"", "run.gravity = [0, -1.62, 0.5]",
             "species.1.radius=0.7e-3", "model.normal=\"hertz\"", "run.png_each_snapshot=true",
             "run.seed=42", "tumbler.rpm=12.5"});
  EXPECT_EQ(s.tumbler.rpm, 12.5);  // later overrides win
  EXPECT_EQ(s.tumbler.initial, "mixed");
  EXPECT_EQ(s.run.gravity[0], 0.0);
  EXPECT_EQ(s.run.gravity[1], -1.62);
  EXPECT_EQ(s.run.gravity[2], 0.5);
  EXPECT_EQ(s.species[1].radius, 0.7e-3);
  EXPECT_EQ(s.species[0].radius, 1.2e-3);
  EXPECT_EQ(s.normal, "hertz");
  EXPECT_TRUE(s.run.png_each_snapshot);
  EXPECT_EQ(s.run.seed, 42u);
  // The stored text carries the overrides.
  const dem::Scene again = dem::parseScene(s.text, "again.toml");
  EXPECT_EQ(again.tumbler.rpm, 12.5);
  EXPECT_EQ(again.species[1].radius, 0.7e-3);
  EXPECT_EQ(again.tumbler.initial, "mixed");
  // An override may add a key the file leaves at its default, and a table the file lacks.
  const dem::Scene imp = dem::loadScene(kScenes + "/impact_spheres.toml",
                                        {"impact.spin=3", "wall.youngs_modulus=1e9",
                                         "wall.poisson_ratio=0.3", "wall.friction=0.5"});
  EXPECT_EQ(imp.impact.spin, 3.0);
  EXPECT_EQ(imp.wall.friction, 0.5);
}

TEST(Scene, BadOverridesAreRefusedNamingTheKey) {
  const std::string path = kScenes + "/tumbler.toml";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"tumbler.rmp=15", {"'tumbler.rmp'", "nearest allowed keys of [tumbler]: rpm"}},
      {"tumblr.rpm=15", {"'tumblr.rpm'", "nearest allowed keys at top level: tumbler"}},
      {"species.5.radius=1e-3", {"'species.5.radius'", "indices 0-1"}},
      {"species.0.raduis=1e-3", {"'species.0.raduis'", "radius"}},
      {"species.radius=1e-3", {"'species.radius'", "species.<index>.<key>"}},
      {"tumbler.initial=mixed", {"'tumbler.initial'", "not a TOML value"}},
      {"tumbler.rpm=", {"'tumbler.rpm'", "not a TOML value"}},
      {"tumbler.rpm=1\nfoo = 2", {"'tumbler.rpm'", "single TOML value"}},
      {"tumbler.rpm=-3", {"key 'tumbler.rpm': value -3 is not allowed"}},
      {"species.1.radius=\"big\"", {"key 'species.1.radius'", "a string"}},
      {"model.normal=\"jkr\"", {"key 'model.normal'", "\"thornton\""}},
      {"run.gravity=[0, 1]", {"key 'run.gravity'", "3 finite numbers"}},
      {"tumbler.rpm", {"'tumbler.rpm'", "dotted.key=value"}},
      {"kind=\"impact\"", {"key 'tumbler'", "not allowed when kind = \"impact\""}},
      // critical speed of the 60 mm drum: sqrt(2 g / D) * 60 / (2 pi) = 172.68 rev/min
      {"tumbler.rpm=173", {"key 'tumbler.rpm'", "critical (centrifuging) speed 172 rev/min"}},
  };
  for (const auto& [ov, parts] : cases) {
    SCOPED_TRACE(ov);
    const std::string msg = errorOf([&] { dem::loadScene(path, {ov}); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(Scene, IntegerIsAcceptedForFloatButNotTheReverse) {
  const std::string base = readFile(kScenes + "/impact_spheres.toml");
  EXPECT_EQ(dem::parseScene(base, "x.toml", {"impact.speed=2"}).impact.speed, 2.0);
  const std::string msg = errorOf([&] { dem::parseScene(base, "x.toml", {"run.reorder_every=20.0"}); });
  EXPECT_NE(msg.find("key 'run.reorder_every': value 20.0 is not allowed: must be an integer"),
            std::string::npos) << msg;
}

// ---- cohesion keys ------------------------------------------------------------------------

TEST(Scene, WetTumblerIsTheDryOnePlusWaterBridgesWithBondNumbersAboveOne) {
  const dem::Scene dry = dem::loadScene(kScenes + "/tumbler.toml");
  const dem::Scene wet = dem::loadScene(kScenes + "/tumbler_wet.toml");
  EXPECT_FALSE(dry.cohesion.any());
  EXPECT_TRUE(wet.cohesion.capillary);
  EXPECT_TRUE(wet.cohesion.lubrication);
  EXPECT_FALSE(wet.cohesion.van_der_waals);
  EXPECT_FALSE(wet.cohesion.coulomb);
  EXPECT_EQ(wet.cohesion.surface_tension, 0.072);
  EXPECT_EQ(wet.cohesion.viscosity, 1e-3);
  EXPECT_EQ(wet.cohesion.bridge_volume_fraction, 1e-3);
  // Same drum, species and run as the dry scene: the two compare dry against wet.
  EXPECT_EQ(wet.tumbler.diameter, dry.tumbler.diameter);
  EXPECT_EQ(wet.tumbler.fill_fraction, dry.tumbler.fill_fraction);
  EXPECT_EQ(wet.tumbler.rpm, dry.tumbler.rpm);
  ASSERT_EQ(wet.species.size(), dry.species.size());
  const double g = std::sqrt(wet.run.gravity[0] * wet.run.gravity[0] + wet.run.gravity[1] * wet.run.gravity[1] +
                             wet.run.gravity[2] * wet.run.gravity[2]);
  // Bo_g = 3 gamma cos(theta) / (2 R^2 rho g) (eq. 5.1 with the contact angle); the comment of
  // the scene quotes 2.87 and 5.27 (to the 3 digits printed there).
  const double quoted[] = {2.87, 5.27};
  for (std::size_t i = 0; i < wet.species.size(); ++i) {
    const auto& sp = wet.species[i];
    EXPECT_EQ(sp.radius, dry.species[i].radius);
    EXPECT_TRUE(sp.wet);
    EXPECT_GE(sp.contact_angle_deg, 20.0);  // the experiments' range, 20-70 deg
    EXPECT_LE(sp.contact_angle_deg, 70.0);
    const double bo = 3 * wet.cohesion.surface_tension * std::cos(sp.contact_angle_deg * kPi / 180) /
                      (2 * sp.radius * sp.radius * sp.density * g);
    EXPECT_GT(bo, 1.0);
    EXPECT_NEAR(bo, quoted[i], 0.005);
  }
  EXPECT_NE(wet.species[0].contact_angle_deg, wet.species[1].contact_angle_deg);
}

namespace {
/// Elastic JKR capture-velocity scale V_s = sqrt(2 F_c delta_c / m), F_c = 3/2 pi R* Gamma
/// (eq. 8.4), delta_c = (F_c^2 / (R* E*^2))^(1/3): the kinetic energy that the work of breaking
/// the bond can absorb (order of magnitude, cf. Thornton & Ning 1998).
double captureScale(const dem::Scene& s) {
  const auto& p = s.species[0];
  const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, s.wall.youngs_modulus, s.wall.poisson_ratio);
  const double fc = 1.5 * kPi * p.radius * p.surface_energy;
  const double dc = std::cbrt(fc * fc / (p.radius * es * es));
  return std::sqrt(2 * fc * dc / sphereMass(p));
}
}  // namespace

TEST(Scene, AdhesiveImpactScenesFollowTheSourceAndStraddleTheCaptureVelocity) {
  const dem::Scene cap = dem::loadScene(kScenes + "/impact_adhesive_capture.toml");
  const dem::Scene reb = dem::loadScene(kScenes + "/impact_adhesive_rebound.toml");
  for (const dem::Scene* s : {&cap, &reb}) {
    SCOPED_TRACE(s->source);
    EXPECT_EQ(s->normal, "thornton_ning");
    EXPECT_EQ(s->tangential, "thornton_yin");
    EXPECT_EQ(s->impact.target, "plane");
    const auto& p = s->species[0];
    // Dissertation sec. 8.3 (Thornton & Ning's particle): R = 2.45 um, rho = 1350, E = 1.2 GPa,
    // Gamma = 0.2 J/m^2, sigma_y = 35.3 MPa; wall E = 182 GPa.
    EXPECT_EQ(p.radius, 2.45e-6);
    EXPECT_EQ(p.density, 1350.0);
    EXPECT_EQ(p.youngs_modulus, 1.2e9);
    EXPECT_EQ(p.surface_energy, 0.2);
    EXPECT_EQ(p.yield_stress, 35.3e6);
    EXPECT_EQ(s->wall.youngs_modulus, 1.82e11);
    EXPECT_GT(s->wall.surface_energy, 0.0);
    EXPECT_GT(s->cohesion.adhesion_damping, 0.0);
    const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, s->wall.youngs_modulus, s->wall.poisson_ratio);
    const double tc = hertzContactTime(sphereMass(p), p.radius, es, s->impact.speed);
    EXPECT_GT(s->run.duration, 3 * tc);
  }
  // Both speeds are among those the source runs (figs. 31 and 34).
  EXPECT_EQ(cap.impact.speed, 0.6);
  EXPECT_EQ(reb.impact.speed, 10.0);
  // Capture below the elastic capture scale (plasticity only raises the true capture velocity);
  // rebound far above it (x5 covers the O(1) factor of the scale and the plastic increase).
  EXPECT_NEAR(captureScale(cap), 0.77, 0.01);  // the value quoted in the scene comments (~0.8)
  EXPECT_LT(cap.impact.speed, captureScale(cap));
  EXPECT_GT(reb.impact.speed, 5 * captureScale(reb));
  // The captured particle must have time to settle: many contact times.
  const auto& p = cap.species[0];
  const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, cap.wall.youngs_modulus, cap.wall.poisson_ratio);
  EXPECT_GT(cap.run.duration, 30 * hertzContactTime(sphereMass(p), p.radius, es, cap.impact.speed));
}

TEST(Scene, PlasticSteelImpactIsTheSourcesFastestNonAdhesiveTest) {
  const dem::Scene s = dem::loadScene(kScenes + "/impact_plastic_steel.toml");
  const auto& p = s.species[0];
  EXPECT_EQ(s.normal, "thornton");
  EXPECT_EQ(s.tangential, "mindlin");
  EXPECT_FALSE(s.cohesion.any());
  EXPECT_EQ(p.radius, 1e-5);
  EXPECT_EQ(p.youngs_modulus, 2.15e11);
  EXPECT_EQ(p.yield_stress, 3.04e9);
  EXPECT_EQ(p.density, 8300.0);
  EXPECT_EQ(s.impact.speed, 20.0);
  const double es = effectiveModulus(p.youngs_modulus, p.poisson_ratio, s.wall.youngs_modulus, s.wall.poisson_ratio);
  const double vy = 1.56 * std::sqrt(std::pow(p.yield_stress, 5) / (std::pow(es, 4) * p.density));
  EXPECT_GT(s.impact.speed, 10 * vy);
  const double tc = hertzContactTime(sphereMass(p), p.radius, es, s.impact.speed);
  EXPECT_GT(s.run.duration, 2 * tc);
  EXPECT_LT(s.run.duration, 10 * tc);
}

TEST(Scene, CohesionDefaultsAndEveryEffectTogetherParse) {
  const std::string path = kScenes + "/tumbler.toml";
  {  // nothing enabled: every cohesion field keeps the header's default
    const dem::Scene s = dem::loadScene(path);
    const dem::CohesionSpec d;
    EXPECT_FALSE(s.cohesion.any());
    EXPECT_EQ(s.cohesion.bridge_volume_fraction, d.bridge_volume_fraction);
    EXPECT_TRUE(s.species[0].wet);
    EXPECT_EQ(s.species[0].contact_angle_deg, 0.0);
    EXPECT_EQ(s.species[0].charge, 0.0);
  }
  {  // only the required keys: the documented defaults fill the rest
    const dem::Scene s = dem::loadScene(
        path, {"model.cohesion=[\"capillary\", \"lubrication\", \"van_der_waals\", \"coulomb\"]",
               "capillary.surface_tension=0.05", "lubrication.viscosity=0.01",
               "species.0.hamaker=6.5e-20", "species.1.hamaker=6.5e-20", "wall.hamaker=1e-19",
               "coulomb.cutoff=0.01"});
    EXPECT_TRUE(s.cohesion.capillary && s.cohesion.lubrication && s.cohesion.van_der_waals &&
                s.cohesion.coulomb);
    EXPECT_EQ(s.cohesion.surface_tension, 0.05);
    EXPECT_EQ(s.cohesion.bridge_volume_fraction, 1e-3);
    EXPECT_EQ(s.cohesion.table_points, 64);
    EXPECT_EQ(s.cohesion.viscosity, 0.01);
    EXPECT_EQ(s.cohesion.lub_min_gap, 1e-3);
    EXPECT_EQ(s.cohesion.lub_max_gap, 0.1);
    EXPECT_EQ(s.cohesion.vdw_min_separation, 4e-10);
    EXPECT_EQ(s.cohesion.vdw_cutoff, 0.0);
    EXPECT_EQ(s.cohesion.relative_permittivity, 1.0);
    EXPECT_EQ(s.cohesion.coulomb_cutoff, 0.01);
    EXPECT_EQ(s.species[1].hamaker, 6.5e-20);
    EXPECT_EQ(s.wall.hamaker, 1e-19);
  }
  {  // every key given, including the boundaries of the allowed ranges
    const dem::Scene s = dem::loadScene(
        path, {"model.cohesion=[\"coulomb\", \"capillary\"]", "capillary.surface_tension=0.072",
               "capillary.bridge_volume_fraction=0.1", "capillary.table_points=4096",
               "species.0.contact_angle_deg=0", "species.1.contact_angle_deg=89.5",
               "species.1.wet=false", "wall.wet=false", "wall.contact_angle_deg=30",
               "species.0.charge=-1e-12", "species.1.charge=2e-12", "coulomb.relative_permittivity=1",
               "coulomb.cutoff=0.0024000000000000002"});  // just above 2 x 1.2 mm
    EXPECT_FALSE(s.species[1].wet);
    EXPECT_TRUE(s.species[0].wet);
    EXPECT_FALSE(s.wall.wet);
    EXPECT_EQ(s.wall.contact_angle_deg, 30.0);
    EXPECT_EQ(s.species[1].contact_angle_deg, 89.5);
    EXPECT_EQ(s.species[0].charge, -1e-12);
    EXPECT_EQ(s.cohesion.table_points, 4096);
    EXPECT_EQ(s.cohesion.bridge_volume_fraction, 0.1);
    EXPECT_FALSE(s.cohesion.lubrication);
  }
  {  // [] is "no cohesion"; the adhesive models on the dry scene
    const dem::Scene s = dem::loadScene(
        path, {"model.cohesion=[]", "model.normal=\"thornton_ning\"", "model.tangential=\"thornton_yin\"",
               "species.0.surface_energy=0.1", "species.1.surface_energy=0.1", "wall.surface_energy=0.05",
               "adhesion.damping=0.2", "lubrication.viscosity=1e-3", "model.cohesion=[\"lubrication\"]"});
    EXPECT_EQ(s.normal, "thornton_ning");
    EXPECT_EQ(s.tangential, "thornton_yin");
    EXPECT_EQ(s.cohesion.adhesion_damping, 0.2);
    EXPECT_EQ(s.wall.surface_energy, 0.05);
    EXPECT_TRUE(s.cohesion.lubrication);  // the later model.cohesion override won
    EXPECT_FALSE(s.cohesion.capillary);
  }
  {  // the other tangential models stay available with thornton_ning
    for (const char* t : {"mindlin", "linear_coulomb", "none"}) {
      SCOPED_TRACE(t);
      const dem::Scene s = dem::loadScene(kScenes + "/impact_adhesive_rebound.toml",
                                          {std::string("model.tangential=\"") + t + "\""});
      EXPECT_EQ(s.normal, "thornton_ning");
    }
  }
}

TEST(Scene, CohesionRulesAreEnforcedThroughSetToo) {
  const std::string path = kScenes + "/tumbler.toml";
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      // a table whose effect is off, one per effect (the file enables none)
      {{"capillary.surface_tension=0.07"}, {"key 'capillary'", "does not enable 'capillary'"}},
      {{"lubrication.viscosity=1e-3"}, {"key 'lubrication'", "does not enable 'lubrication'"}},
      {{"van_der_waals.cutoff=1e-6"}, {"key 'van_der_waals'", "does not enable 'van_der_waals'"}},
      {{"coulomb.cutoff=0.01"}, {"key 'coulomb'", "does not enable 'coulomb'"}},
      {{"adhesion.damping=0.1"}, {"key 'adhesion'", "not \"thornton_ning\""}},
      {{"model.cohesion=\"capillary\""}, {"key 'model.cohesion'", "an array"}},
      {{"model.cohesion=[1]"}, {"key 'model.cohesion'", "an element is an integer"}},
      {{"model.cohesion=[\"vdw\"]"}, {"key 'model.cohesion'", "\"vdw\" is not an effect", "\"van_der_waals\""}},
      {{"model.cohesion=[\"coulomb\"]", "coulomb.cutoff=0.0024"},  // = 2 r_max: touching, refused
       {"key 'coulomb.cutoff'", "2 x the largest radius"}},
      {{"model.cohesion=[\"lubrication\"]", "lubrication.viscosity=1e-3", "lubrication.min_gap=0.2"},
       {"key 'lubrication.min_gap'", "in (0, 0.1]"}},
      {{"model.cohesion=[\"lubrication\"]", "lubrication.viscosity=1e-3", "lubrication.max_gap=1e-3"},
       {"key 'lubrication.max_gap'", "must exceed lubrication.min_gap"}},
      {{"model.cohesion=[\"lubrication\"]", "lubrication.viscosity=1e-3", "lubrication.max_gap=1.5"},
       {"key 'lubrication.max_gap'", "in (0, 1]"}},
      {{"model.cohesion=[\"lubrication\"]", "lubrication.viscosity=0"}, {"key 'lubrication.viscosity'", "> 0 Pa s"}},
      {{"model.cohesion=[\"capillary\"]", "capillary.surface_tension=-0.07"},
       {"key 'capillary.surface_tension'", "value -0.07", "> 0 N/m"}},
      {{"model.cohesion=[\"capillary\"]", "capillary.surface_tension=0.07", "capillary.table_points=64.0"},
       {"key 'capillary.table_points'", "an integer"}},
      {{"model.cohesion=[\"van_der_waals\"]", "species.0.hamaker=1e-19", "species.1.hamaker=0",
        "wall.hamaker=1e-19"},
       {"key 'species.1.hamaker'", "value 0", "> 0 J"}},
      {{"model.cohesion=[\"van_der_waals\"]", "species.0.hamaker=1e-19", "species.1.hamaker=1e-19",
        "wall.hamaker=1e-19", "van_der_waals.min_separation=0"},
       {"key 'van_der_waals.min_separation'", "> 0 m"}},
      {{"species.0.hamaker=-1e-20"}, {"key 'species.0.hamaker'", ">= 0 J"}},
      {{"species.0.surface_energy=-1"}, {"key 'species.0.surface_energy'", ">= 0 J/m^2"}},
      {{"wall.contact_angle_deg=-5"}, {"key 'wall.contact_angle_deg'", "in [0, 90)"}},
      {{"wall.wet=\"yes\""}, {"key 'wall.wet'", "true or false"}},
      {{"model.normal=\"thornton_ning\"", "species.0.surface_energy=0.1", "species.1.surface_energy=0.0"},
       {"key 'species.1.surface_energy'", "value 0", "> 0 J/m^2"}},
      {{"model.normal=\"thornton_ning\"", "species.0.surface_energy=0.1", "species.1.surface_energy=0.1",
        "species.0.yield_stress=0"},
       {"key 'species.0.yield_stress'", "> 0 Pa"}},
      {{"model.tangential=\"thornton_yin\""}, {"key 'model.tangential'", "requires model.normal = \"thornton_ning\""}},
      {{"model.tangential=\"yin\""}, {"key 'model.tangential'", "\"thornton_yin\""}},
      {{"capillary.surface_tenson=0.07"}, {"'capillary.surface_tenson'", "nearest allowed keys of [capillary]: surface_tension"}},
      {{"species.0.contact_angle=20"}, {"'species.0.contact_angle'", "contact_angle_deg"}},
      {{"model.cohesions=[]"}, {"'model.cohesions'", "cohesion"}},
  };
  for (const auto& [ovs, parts] : cases) {
    SCOPED_TRACE(ovs.back());
    const std::string msg = errorOf([&] { dem::loadScene(path, ovs); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  // An unknown key in [model] is answered with every available effect, cohesion included.
  std::string text = readFile(path);
  text.insert(text.find("[model]\n") + 8, "capilary = true\n");
  const std::string msg = errorOf([&] { dem::parseScene(text, "m.toml"); });
  for (const char* part : {"m.toml: key 'model.capilary': unknown key", "available effects",
                           "\"thornton_ning\"", "\"thornton_yin\"", "cohesion = [any of \"capillary\""})
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
}

// --- [initial] lammps_data, kind = "box", run.dt (src/io/lammps_data.hpp) ---
#include "io/lammps_data.hpp"
#include "setup_scene.hpp"

namespace t_scene {  // one namespace per file: the tests compile in unity batches

namespace {

/// A fresh directory with `scene.toml` (text) and `atoms.data` (a LAMMPS data file of `d`).
std::string dataSceneDir(const std::string& name, const std::string& scene, const dem::LammpsData& d) {
  const fs::path dir = fs::temp_directory_path() / ("dem_scene_data_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  dem::writeLammpsData((dir / "atoms.data").string(), d);
  std::ofstream(dir / "scene.toml") << scene;
  return (dir / "scene.toml").string();
}

dem::LammpsData twoAtoms(double r1, double r2, double L) {
  dem::LammpsData d;
  d.n_types = 1;
  d.lo = {0, 0, 0};
  d.hi = {L, L, L};
  d.id = {10, 20};
  d.type = {1, 1};
  d.radius = {r1, r2};
  d.density = {2500, 2600};
  d.x = {0.3 * L, 0.5 * L, 0.5 * L, 0.7 * L, 0.5 * L, 0.5 * L};
  d.v.assign(6, 0.0);
  d.w.assign(6, 0.0);
  return d;
}

const char* kBoxScene = R"(kind = "box"
[initial]
lammps_data = "atoms.data"
[box]
periodic = [true, true, false]
steps = 10
[run]
gravity = [0.0, 0.0, 0.0]
[[species]]
name = "glass"
radius = 2e-3       # inconsistent with the file: the file wins
youngs_modulus = 1e8
poisson_ratio = 0.3
friction = 0.3
[wall]
youngs_modulus = 1e8
poisson_ratio = 0.3
friction = 0.3
[model]
normal = "hertz"
tangential = "none"
)";

}  // namespace

TEST(SceneData, ShippedBoxSceneReadsItsDataFileAndRoundTrips) {
  const dem::Scene s = dem::loadScene(kScenes + "/box_bed_example.toml");
  ASSERT_EQ(s.kind, dem::SceneKind::Box);
  ASSERT_TRUE(s.data);
  const dem::LammpsData d = dem::readLammpsData(kScenes + "/data/bed_small.data");
  ASSERT_EQ(s.data->size(), d.size());
  EXPECT_GE(d.size(), 100u);
  EXPECT_EQ(s.box.periodic, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(s.box.lo, d.lo);
  EXPECT_EQ(s.box.hi, d.hi);
  // The stored path is absolute, so the stored text works from anywhere.
  EXPECT_TRUE(fs::path(s.initial.lammps_data).is_absolute()) << s.initial.lammps_data;
  EXPECT_TRUE(fs::equivalent(s.initial.lammps_data, kScenes + "/data/bed_small.data"));
  const dem::Scene again = dem::parseScene(s.text, "elsewhere.toml");
  EXPECT_EQ(again.text, s.text);
  EXPECT_EQ(again.data->size(), d.size());
  // Species radius/density (not given in the scene) are the file's largest radius / mean density.
  double rmax = 0;
  for (double r : d.radius) rmax = std::max(rmax, r);
  EXPECT_EQ(s.species[0].radius, rmax);
  EXPECT_EQ(s.species[0].density, 2500.0);
  const dem::SceneSetup su = dem::setupScene(s);
  EXPECT_EQ(su.walls.count(), 0);  // fully periodic
  EXPECT_EQ(su.init.x, d.x);
  EXPECT_EQ(su.steps, s.box.steps);
}

TEST(SceneData, BoxWallsTimeStepAndRunDtUseTheFile) {
  const double L = 0.02;
  const std::string path = dataSceneDir("box", kBoxScene, twoAtoms(1e-3, 0.5e-3, L));
  const dem::Scene s = dem::loadScene(path);
  EXPECT_EQ(s.species[0].radius, 1e-3);  // the file wins over radius = 2e-3
  // The Rayleigh step and collision check use the smallest radius (and density) present.
  dem::SpeciesSpec small = s.species[0];
  small.radius = 0.5e-3;
  small.density = 2500;
  const dem::TimeStepReport ts = dem::chooseTimeStep(s);
  EXPECT_DOUBLE_EQ(ts.rayleigh, dem::rayleighStep(small));
  EXPECT_DOUBLE_EQ(ts.dt, 0.2 * ts.rayleigh);
  // z is not periodic: plane walls at lo and hi with normals into the box.
  const dem::SceneSetup su = dem::setupScene(s);
  ASSERT_EQ(su.walls.n_planes, 2);
  EXPECT_EQ(su.walls.planes[0].point[2], 0.0);
  EXPECT_EQ(su.walls.planes[0].normal[2], 1.0);
  EXPECT_EQ(su.walls.planes[1].point[2], L);
  EXPECT_EQ(su.walls.planes[1].normal[2], -1.0);
  EXPECT_TRUE(su.domain.periodic[0] && su.domain.periodic[1] && !su.domain.periodic[2]);
  EXPECT_EQ(su.params.skin, 0.05 * 2 * 0.5e-3);  // the default run.skin, times the smallest diameter
  EXPECT_EQ(su.ids, (std::vector<long long>{10, 20}));
  // run.dt overrides dt_fraction and is checked the same way.
  const dem::Scene a = dem::loadScene(path, {"run.dt=1e-7", "run.dt_fraction=0.9"});
  EXPECT_EQ(dem::chooseTimeStep(a).dt, 1e-7);
  std::string msg = errorOf([&] { dem::chooseTimeStep(dem::loadScene(path, {"run.dt=1.0"})); });
  EXPECT_NE(msg.find("key 'run.dt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exceeds the Rayleigh step"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Safe: run.dt <="), std::string::npos) << msg;
  msg = errorOf([&] { dem::chooseTimeStep(dem::loadScene(path, {"run.dt=0.9e-5", "run.max_impact_speed=50"})); });
  EXPECT_NE(msg.find("key 'run.dt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("steps; at least 10"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Safe: run.dt <="), std::string::npos) << msg;
  msg = errorOf([&] { dem::loadScene(path, {"run.dt=-1"}); });
  EXPECT_NE(msg.find("key 'run.dt': value -1 is not allowed"), std::string::npos) << msg;
}

TEST(SceneData, BadDataScenesAreRefusedNamingTheKey) {
  const double L = 0.02;
  const std::string path = dataSceneDir("bad", kBoxScene, twoAtoms(1e-3, 1e-3, L));
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"box.steps=0"}, {"key 'box.steps'", "[1, "}},
      {{"box.steps=1.5"}, {"key 'box.steps'", "an integer"}},
      {{"box.periodic=[true, false]"}, {"key 'box.periodic'", "3 booleans"}},
      {{"box.periodic=[1, 0, 0]"}, {"key 'box.periodic'", "3 booleans"}},
      {{"box.hi=[0.02, 0.02, -1]"}, {"key 'box.hi'", "must exceed box.lo", "along z"}},
      {{"box.speed=1"}, {"'box.speed'", "nearest allowed keys of [box]"}},
      {{"initial.lammps_data=\"nope.data\""}, {"key 'initial.lammps_data'", "nope.data: cannot open"}},
      {{"initial.lammps_data=3"}, {"key 'initial.lammps_data'", "non-empty string"}},
      {{"run.duration=1"}, {"key 'run.duration'", "box.steps"}},
      {{"kind=\"impact\""}, {"key 'box'", "table [box] is not allowed when kind = \"impact\""}},
  };
  for (const auto& [ovs, parts] : cases) {
    SCOPED_TRACE(ovs.back());
    const std::string msg = errorOf([&] { dem::loadScene(path, ovs); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  // A box needs a data file; [box] only with kind = "box".
  std::string text = kBoxScene;
  text.replace(text.find("[initial]"), std::string("[initial]\nlammps_data = \"atoms.data\"\n").size(), "");
  std::string msg = errorOf([&] { dem::parseScene(text, "nodata.toml"); });
  EXPECT_NE(msg.find("nodata.toml: key 'initial': required key is missing"), std::string::npos) << msg;
  // [initial] is refused for impacts (they place their own spheres).
  msg = errorOf([&] {
    dem::parseScene(readFile(kScenes + "/impact_spheres.toml") + "\n[initial]\nlammps_data = \"" +
                        fs::path(path).parent_path().string() + "/atoms.data\"\n", "imp.toml");
  });
  EXPECT_NE(msg.find("imp.toml: key 'initial': table [initial] is not allowed when kind = \"impact\""),
            std::string::npos) << msg;
  // A type beyond the species, and a file error keeps the data file's name and line.
  dem::LammpsData three = twoAtoms(1e-3, 1e-3, L);
  three.n_types = 2;
  three.type = {1, 2};
  const std::string p2 = dataSceneDir("type", kBoxScene, three);
  msg = errorOf([&] { dem::loadScene(p2); });
  EXPECT_NE(msg.find("key 'initial.lammps_data'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("atom id 20"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has type 2 but the scene has 1 [[species]]"), std::string::npos) << msg;
  {
    std::ofstream(fs::path(p2).parent_path() / "atoms.data") << "t\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n"
                                                                "0 1 zlo zhi\nAtoms # atomic\n1 1 0.5 0.5 0.5\n";
  }
  msg = errorOf([&] { dem::loadScene(p2); });
  EXPECT_EQ(msg.rfind(p2 + ": key 'initial.lammps_data': LAMMPS data file refused: ", 0), 0u) << msg;
  EXPECT_NE(msg.find((fs::path(p2).parent_path() / "atoms.data").string() + ":7: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("only atom_style sphere"), std::string::npos) << msg;
  // Centres outside the non-periodic bounds are refused by the set-up, naming the atom.
  dem::LammpsData out = twoAtoms(1e-3, 1e-3, L);
  out.x[5] = 1.5 * L;
  msg = errorOf([&] { dem::setupScene(dem::loadScene(dataSceneDir("outside", kBoxScene, out))); });
  EXPECT_NE(msg.find("atom id 20"), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-periodic axis z"), std::string::npos) << msg;
  // A periodic axis shorter than 3 cells.
  msg = errorOf([&] { dem::setupScene(dem::loadScene(path, {"box.hi=[0.005, 0.02, 0.02]"})); });
  EXPECT_NE(msg.find("key 'box.periodic': periodic axis x"), std::string::npos) << msg;
}

TEST(SceneData, TumblerFromADataFileStartsFromExactlyThosePositions) {
  // Three atoms of two types inside the default drum (R = 30 mm), one given in the file with an
  // image flag along z (periodic depth).
  dem::LammpsData d;
  d.n_types = 2;
  d.lo = {-0.03, -0.03, 0};
  d.hi = {0.03, 0.03, 0.0096};
  d.id = {1, 2, 5};
  d.type = {1, 2, 2};
  d.radius = {1.2e-3, 0.8e-3, 0.8e-3};
  d.density = {2500, 2500, 2400};
  d.x = {0.001, -0.02, 0.004, -0.01, -0.025, 0.005, 0.0123, -0.0201, 0.009};
  d.v = {0.1, 0, 0, 0, 0, 0, 0, 0, 0};
  d.w.assign(9, 0.0);
  std::string text = readFile(kScenes + "/tumbler.toml");
  text.insert(text.find("[tumbler]"), "[initial]\nlammps_data = \"atoms.data\"\n\n");
  const std::string path = dataSceneDir("tumbler", text, d);
  const dem::Scene s = dem::loadScene(path);
  const dem::SceneSetup su = dem::setupScene(s);
  EXPECT_EQ(su.init.x, d.x);
  EXPECT_EQ(su.init.v, d.v);
  EXPECT_EQ(su.init.radius, d.radius);
  EXPECT_EQ(su.init.density, d.density);
  EXPECT_EQ(su.init.species, (std::vector<int>{0, 1, 1}));
  EXPECT_TRUE(su.walls.has_drum);
  // One atom poking through the drum wall by more than the guard's overlap limit (0.58 of its
  // radius > 0.3) is refused (a resting contact below the limit is accepted: test_initial_state.cpp).
  d.x[0] = 0.0295;
  d.x[1] = 0.0;
  const std::string msg = errorOf([&] { dem::setupScene(dem::loadScene(dataSceneDir("tumbler_out", text, d))); });
  EXPECT_NE(msg.find("atom id 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("overlaps the drum wall"), std::string::npos) << msg;
  EXPECT_NE(msg.find("beyond the limit 0.3"), std::string::npos) << msg;
}

// ---- kind = "shear_cell" ---------------------------------------------------------------------

namespace {

// The smallest valid shear cell: every optional [shear_cell] key left out. Species radii 1.5 and
// 1 mm, so the largest diameter is 3 mm.
const char* kShearScene = R"(kind = "shear_cell"
[run]
duration = 0.5
[[species]]
name = "large"
radius = 1.5e-3
density = 2500
youngs_modulus = 1e8
poisson_ratio = 0.3
friction = 0.3
fraction = 0.4
[[species]]
name = "small"
radius = 1.0e-3
density = 2500
youngs_modulus = 1e8
poisson_ratio = 0.3
friction = 0.3
fraction = 0.6
[wall]
youngs_modulus = 2e8
poisson_ratio = 0.25
friction = 0.4
[model]
normal = "hertz"
tangential = "mindlin"
[shear_cell]
length = 0.03
width = 0.01
bed_height = 0.02
lid_speed = 0.2
lid_mass_per_area = 149
)";

/// `text` without its (unique) line `line` (given without the newline).
std::string withoutLine(std::string text, const std::string& line) {
  const auto pos = text.find(line + "\n");
  EXPECT_NE(pos, std::string::npos) << line;
  if (pos != std::string::npos) text.erase(pos, line.size() + 1);
  return text;
}

/// The error of parsing `text` with `overrides`, checked to start with the file name and to
/// contain every one of `parts`.
void expectShearError(const std::string& text, const std::vector<std::string>& overrides,
                      const std::vector<std::string>& parts) {
  const std::string msg = errorOf([&] { dem::parseScene(text, "shear.toml", overrides); });
  EXPECT_EQ(msg.rfind("shear.toml: ", 0), 0u) << msg;
  for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
}

}  // namespace

TEST(SceneShearCell, MinimalSceneParsesWithEveryDefault) {
  const dem::Scene s = dem::parseScene(kShearScene, "shear.toml");
  ASSERT_EQ(s.kind, dem::SceneKind::ShearCell);
  ASSERT_EQ(s.species.size(), 2u);
  EXPECT_EQ(s.species[0].fraction, 0.4);
  EXPECT_EQ(s.species[1].fraction, 0.6);
  EXPECT_EQ(s.run.duration, 0.5);
  EXPECT_EQ(s.run.gravity, (std::array<double, 3>{0.0, -9.81, 0.0}));
  EXPECT_EQ(s.wall.youngs_modulus, 2e8);
  EXPECT_EQ(s.wall.friction, 0.4);
  const dem::ShearCellSpec& c = s.shear;
  // Required keys as given.
  EXPECT_EQ(c.length, 0.03);
  EXPECT_EQ(c.width, 0.01);
  EXPECT_EQ(c.bed_height, 0.02);
  EXPECT_EQ(c.lid_speed, 0.2);
  EXPECT_EQ(c.lid_mass_per_area, 149.0);
  // Every default as docs/scene-format.md states it.
  EXPECT_EQ(c.side_walls, "planes");
  EXPECT_EQ(c.initial, "layered");
  EXPECT_EQ(c.rps, 0.0);
  EXPECT_EQ(c.mean_radius, 0.0);
  EXPECT_EQ(c.lid_pressure, 0.0);
  EXPECT_EQ(c.lid_damping, 0.0);
  EXPECT_EQ(c.load_ramp, 0.0);
  EXPECT_EQ(c.settle_time, 0.0);
  EXPECT_EQ(c.mold_radius, 1.5e-3);  // 0 = the largest species radius, resolved
  EXPECT_EQ(c.mold_coverage, 0.5);
  EXPECT_EQ(c.profile_bins, 0);
  EXPECT_EQ(c.segregation_cells, 0);
  EXPECT_FALSE(c.until_stationary);
  EXPECT_EQ(c.max_duration, 0.0);
  // The other kinds' tables keep their defaults; the time-step check accepts the scene.
  EXPECT_EQ(s.tumbler.diameter, 0.0);
  EXPECT_NO_THROW(dem::chooseTimeStep(s));
  // The stored text is the scene.
  const dem::Scene again = dem::parseScene(s.text, "again.toml");
  EXPECT_EQ(again.text, s.text);
  EXPECT_EQ(again.shear.lid_speed, c.lid_speed);
  EXPECT_EQ(again.shear.mold_radius, c.mold_radius);
}

TEST(SceneShearCell, EveryOptionalKeyIsReadAsGiven) {
  const dem::Scene s = dem::parseScene(
      kShearScene, "shear.toml",
      {"shear_cell.side_walls=\"periodic\"", "shear_cell.initial=\"mixed\"", "shear_cell.lid_pressure=1460",
       "shear_cell.lid_damping=20", "shear_cell.load_ramp=0.05", "shear_cell.settle_time=0.1",
       "shear_cell.mold_radius=0.4e-3", "shear_cell.mold_coverage=0.9", "shear_cell.profile_bins=10000",
       "shear_cell.segregation_cells=7", "run.gravity=[0, -1.62, 0]", "shear_cell.lid_mass_per_area=0"});
  const dem::ShearCellSpec& c = s.shear;
  EXPECT_EQ(c.side_walls, "periodic");
  EXPECT_EQ(c.initial, "mixed");
  EXPECT_EQ(c.lid_pressure, 1460.0);
  EXPECT_EQ(c.lid_damping, 20.0);
  EXPECT_EQ(c.load_ramp, 0.05);
  EXPECT_EQ(c.settle_time, 0.1);
  EXPECT_EQ(c.mold_radius, 0.4e-3);
  EXPECT_EQ(c.mold_coverage, 0.9);
  EXPECT_EQ(c.profile_bins, 10000);
  EXPECT_EQ(c.segregation_cells, 7);
  EXPECT_EQ(c.lid_mass_per_area, 0.0);
  EXPECT_EQ(s.run.gravity[1], -1.62);
  // A zero gravity is along -y too (g = 0).
  EXPECT_NO_THROW(dem::parseScene(kShearScene, "shear.toml", {"run.gravity=[0, 0, 0]"}));
}

TEST(SceneShearCell, RpsAndMeanRadiusGiveTheLidSpeed) {
  const std::string text = withoutLine(kShearScene, "lid_speed = 0.2");
  const dem::Scene s =
      dem::parseScene(text, "shear.toml", {"shear_cell.rps=0.37", "shear_cell.mean_radius=0.0825"});
  EXPECT_EQ(s.shear.rps, 0.37);
  EXPECT_EQ(s.shear.mean_radius, 0.0825);
  EXPECT_DOUBLE_EQ(s.shear.lid_speed, 2 * kPi * 0.0825 * 0.37);
  // rps needs mean_radius; mean_radius is only for rps.
  expectShearError(text, {"shear_cell.rps=0.37"}, {"key 'shear_cell.mean_radius'", "missing", "> 0 m"});
  expectShearError(text, {"shear_cell.rps=0.37", "shear_cell.mean_radius=0"},
                   {"key 'shear_cell.mean_radius'", "value 0 is not allowed", "> 0 m"});
  expectShearError(kShearScene, {"shear_cell.mean_radius=0.0825"},
                   {"key 'shear_cell.mean_radius'", "only used with shear_cell.rps"});
  expectShearError(text, {"shear_cell.rps=-1", "shear_cell.mean_radius=0.1"},
                   {"key 'shear_cell.rps'", "value -1", ">= 0 rev/s"});
}

TEST(SceneShearCell, LidSpeedAndRpsTogetherOrNeitherAreRefusedNamingBoth) {
  expectShearError(kShearScene, {"shear_cell.rps=0.37", "shear_cell.mean_radius=0.0825"},
                   {"key 'shear_cell.rps'", "value 0.37", "shear_cell.lid_speed", "exactly one of"});
  expectShearError(withoutLine(kShearScene, "lid_speed = 0.2"), {},
                   {"key 'shear_cell.lid_speed'", "missing", "shear_cell.rps", "shear_cell.mean_radius"});
  expectShearError(kShearScene, {"shear_cell.lid_speed=-0.1"},
                   {"key 'shear_cell.lid_speed'", "value -0.1", ">= 0 m/s"});
}

TEST(SceneShearCell, RunDurationIsRequiredAndPositive) {
  expectShearError(withoutLine(kShearScene, "duration = 0.5"), {},
                   {"key 'run.duration'", "required key is missing", "> 0 s", "shear_cell"});
  expectShearError(kShearScene, {"run.duration=0"}, {"key 'run.duration'", "value 0 is not allowed", "> 0 s"});
}

TEST(SceneShearCell, GravityMustPointAlongMinusY) {
  for (const std::string g : {"[0, 0, -9.81]", "[0.1, -9.81, 0]", "[0, -9.81, 1e-3]", "[0, 9.81, 0]"}) {
    SCOPED_TRACE(g);
    expectShearError(kShearScene, {"run.gravity=" + g}, {"key 'run.gravity'", "vertical is y", "[0, -g, 0]"});
  }
  // A tumbler scene keeps any gravity.
  EXPECT_NO_THROW(dem::loadScene(kScenes + "/tumbler.toml", {"run.gravity=[0.5, -9.81, 0]"}));
}

TEST(SceneShearCell, UntilStationaryNeedsAMaxDurationBeyondTheRun) {
  expectShearError(kShearScene, {"shear_cell.until_stationary=true"},
                   {"key 'shear_cell.max_duration'", "missing", "> run.duration", "until_stationary = true"});
  expectShearError(kShearScene, {"shear_cell.until_stationary=true", "shear_cell.max_duration=0.5"},
                   {"key 'shear_cell.max_duration'", "value 0.5", "must be > run.duration = 0.5 s"});
  expectShearError(kShearScene, {"shear_cell.max_duration=2"},
                   {"key 'shear_cell.max_duration'", "only used with shear_cell.until_stationary = true"});
  const dem::Scene s =
      dem::parseScene(kShearScene, "shear.toml", {"shear_cell.until_stationary=true", "shear_cell.max_duration=2"});
  EXPECT_TRUE(s.shear.until_stationary);
  EXPECT_EQ(s.shear.max_duration, 2.0);
}

TEST(SceneShearCell, MoldRadiusDefaultIsTheLargestSpeciesRadius) {
  // The larger species second this time: the default follows the largest radius, not species 0.
  const dem::Scene s = dem::parseScene(kShearScene, "shear.toml", {"species.1.radius=1.7e-3"});
  double rmax = 0;
  for (const auto& sp : s.species) rmax = std::max(rmax, sp.radius);
  EXPECT_EQ(rmax, 1.7e-3);
  EXPECT_EQ(s.shear.mold_radius, rmax);
  // An explicit 0 is the default too; a given radius is kept; a negative one is refused.
  EXPECT_EQ(dem::parseScene(kShearScene, "shear.toml", {"shear_cell.mold_radius=0"}).shear.mold_radius, 1.5e-3);
  EXPECT_EQ(dem::parseScene(kShearScene, "shear.toml", {"shear_cell.mold_radius=2e-3"}).shear.mold_radius, 2e-3);
  expectShearError(kShearScene, {"shear_cell.mold_radius=-1e-3"},
                   {"key 'shear_cell.mold_radius'", "value -0.001", ">= 0 m"});
}

TEST(SceneShearCell, OtherKindsTablesAreRefusedAndTheReverse) {
  const std::string text = kShearScene;
  expectShearError(text + "[tumbler]\ndiameter = 0.06\n", {},
                   {"key 'tumbler'", "table [tumbler] is not allowed when kind = \"shear_cell\""});
  expectShearError(text + "[impact]\nspeed = 1\n", {},
                   {"key 'impact'", "table [impact] is not allowed when kind = \"shear_cell\""});
  expectShearError(text + "[box]\nsteps = 1\n", {},
                   {"key 'box'", "table [box] is not allowed when kind = \"shear_cell\""});
  // [shear_cell] with another kind.
  const std::string tumbler = kScenes + "/tumbler.toml";
  std::string msg = errorOf([&] { dem::loadScene(tumbler, {"shear_cell.length=0.03"}); });
  EXPECT_NE(msg.find(tumbler + ": key 'shear_cell': table [shear_cell] is not allowed when kind = \"tumbler\""),
            std::string::npos) << msg;
  // kind = "shear_cell" without its table; the kind list and the empty-file message name it.
  expectShearError(text.substr(0, text.find("[shear_cell]")), {},
                   {"key 'shear_cell'", "required key is missing", "[shear_cell]"});
  expectShearError(text, {"kind=\"shearcell\""}, {"key 'kind'", "\"impact\" | \"tumbler\" | \"box\" | \"shear_cell\""});
  msg = errorOf([&] { dem::parseScene("", "empty.toml"); });
  EXPECT_NE(msg.find("\"shear_cell\""), std::string::npos) << msg;
  // [wall] is required (floor, lid, beads, side walls); [initial] (a data file) is not supported.
  const auto w0 = text.find("[wall]"), w1 = text.find("[model]");
  expectShearError(text.substr(0, w0) + text.substr(w1), {}, {"key 'wall'", "required key is missing", "lid"});
  expectShearError(text + "[initial]\nlammps_data = \"atoms.data\"\n", {},
                   {"key 'initial.lammps_data'", "atoms.data", "not supported", "shear_cell"});
  expectShearError(text + "[initial]\nrelax_overlaps = true\n", {},
                   {"key 'initial'", "not allowed when kind = \"shear_cell\""});
}

TEST(SceneShearCell, UnknownKeySuggestsTheNearOne) {
  std::string text = kShearScene;
  text.replace(text.find("lid_mass_per_area = 149"), std::string("lid_mass_per_area").size(), "lid_mass_per_are");
  expectShearError(text, {}, {"key 'shear_cell.lid_mass_per_are'", "unknown key", "did you mean 'lid_mass_per_area'",
                              "allowed keys in [shear_cell]"});
  expectShearError(kShearScene, {"shear_cell.setle_time=1"},
                   {"'shear_cell.setle_time'", "nearest allowed keys of [shear_cell]: settle_time"});
}

TEST(SceneShearCell, RangesAndGeometryAreChecked) {
  // Largest diameter 3 mm: length >= 9 mm, width >= 6 mm (planes) or 9 mm (periodic), bed >= 6 mm.
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"shear_cell.length=8e-3"}, {"key 'shear_cell.length'", "value 0.008", "3 largest particle diameters = 0.009", "3 cells"}},
      {{"shear_cell.length=0"}, {"key 'shear_cell.length'", "> 0 m"}},
      {{"shear_cell.width=5e-3"}, {"key 'shear_cell.width'", "2 largest particle diameters = 0.006 m", "\"planes\""}},
      {{"shear_cell.width=8e-3", "shear_cell.side_walls=\"periodic\""},
       {"key 'shear_cell.width'", "3 largest particle diameters = 0.009", "\"periodic\"", "3 cells"}},
      {{"shear_cell.bed_height=5e-3"}, {"key 'shear_cell.bed_height'", "2 largest particle diameters = 0.006 m"}},
      {{"shear_cell.side_walls=\"open\""}, {"key 'shear_cell.side_walls'", "\"planes\" | \"periodic\""}},
      {{"shear_cell.initial=\"segregated\""}, {"key 'shear_cell.initial'", "\"layered\" | \"mixed\""}},
      {{"shear_cell.lid_mass_per_area=-1"}, {"key 'shear_cell.lid_mass_per_area'", ">= 0 kg/m^2"}},
      {{"shear_cell.lid_pressure=-1"}, {"key 'shear_cell.lid_pressure'", ">= 0 Pa"}},
      {{"shear_cell.lid_damping=-1"}, {"key 'shear_cell.lid_damping'", ">= 0 1/s"}},
      {{"shear_cell.load_ramp=-1"}, {"key 'shear_cell.load_ramp'", ">= 0 s"}},
      {{"shear_cell.settle_time=-1"}, {"key 'shear_cell.settle_time'", ">= 0 s"}},
      {{"shear_cell.mold_coverage=0.95"}, {"key 'shear_cell.mold_coverage'", "in (0, 0.9]"}},
      {{"shear_cell.mold_coverage=0"}, {"key 'shear_cell.mold_coverage'", "in (0, 0.9]"}},
      {{"shear_cell.profile_bins=10001"}, {"key 'shear_cell.profile_bins'", "[0, 10000]"}},
      {{"shear_cell.profile_bins=1.5"}, {"key 'shear_cell.profile_bins'", "an integer"}},
      {{"shear_cell.segregation_cells=-1"}, {"key 'shear_cell.segregation_cells'", "[0, 100000]"}},
      {{"shear_cell.until_stationary=1"}, {"key 'shear_cell.until_stationary'", "true or false"}},
      {{"species.0.fraction=0.5", "species.1.fraction=0.75"}, {"key 'species.1.fraction'", "sum to 1.25"}},
  };
  for (const auto& [ovs, parts] : cases) {
    SCOPED_TRACE(ovs.front());
    expectShearError(kShearScene, ovs, parts);
  }
  // The limits themselves are allowed.
  EXPECT_NO_THROW(dem::parseScene(kShearScene, "shear.toml",
                                  {"shear_cell.length=9e-3", "shear_cell.width=6e-3", "shear_cell.bed_height=6e-3"}));
  EXPECT_NO_THROW(dem::parseScene(kShearScene, "shear.toml",
                                  {"shear_cell.width=9e-3", "shear_cell.side_walls=\"periodic\""}));
  // 1 or 2 species.
  const std::string third = "[[species]]\nname = \"third\"\nradius = 1e-3\ndensity = 2500\nyoungs_modulus = 1e8\n"
                            "poisson_ratio = 0.3\nfriction = 0.3\nfraction = 0.1\n";
  expectShearError(std::string(kShearScene) + third, {}, {"key 'species'", "kind = \"shear_cell\" needs 1 or 2 species"});
  // One species with the default fraction 1 is a valid shear cell.
  std::string one = kShearScene;
  const auto s1 = one.find("[[species]]\nname = \"small\"");
  one.erase(s1, one.find("[wall]") - s1);
  const dem::Scene s = dem::parseScene(withoutLine(one, "fraction = 0.4"), "shear.toml");
  EXPECT_EQ(s.species.size(), 1u);
  EXPECT_EQ(s.species[0].fraction, 1.0);
}

}  // namespace t_scene

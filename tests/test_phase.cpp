// The dimensionless analysis and phase prediction (src/analysis/phase.*) against the source's
// tables 2, 3 and 5 and its phase boundaries; `dem phase` on scenes; bad input.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <cstdio>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/phase.hpp"
#include "output/phase_diagram.hpp"
#include "scene.hpp"

namespace t_phase {  // one namespace per file: the tests compile in unity batches

namespace ph = dem::phase;

namespace {

/// True when `value` rounds to the printed number: |value - printed| <= half a unit of its last
/// printed digit (the printed string's decimals), with a hair of slack for binary rounding.
bool printedMatch(double value, const std::string& printed) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(printed.size() - dot - 1);
  const double half = 0.5 * std::pow(10.0, -decimals);
  return std::abs(value - std::stod(printed)) <= half * (1 + 1e-9);
}

// The text's own rounded inputs: lambda = 1.88 or 0.53 for the 20/60-degree beads (sec. 6.4.1.1),
// the 50/70-degree beads of 6.6b (cos 50/cos 70 = 1.879, also 1.88) and beta = 0.33 for 0.5/1.5 mm.
constexpr double kL = 1.88, kLinv = 0.53;

struct Row {
  const char* name;
  double alpha, beta, lambda;
  const char *r1, *r2;  // as printed
  char phase;           // table 1 / table 4 column
};

}  // namespace

TEST(Phase, StaticRatiosReproduceTables2And3) {
  // Table 1 geometry, table 2-3 values. 6.4b has beta = 1: "the larger particle is undefined", the
  // table prints both orders (1.9, 1) and (1, 1.9); we check the first.
  const Row rows[] = {
      {"6.4b", 1.0, 1.0, kL, "1.9", "1", 'E'},
      {"6.5d", 1.0, 0.25, kL, "1.2", "0.04", 'E'},     {"6.5g", 1.0, 0.25, 1.0, "0.63", "0.04", 'M'},
      {"6.5j", 1.0, 0.25, kLinv, "0.63", "0.07", 'M'}, {"6.5e", 1.0, 0.4 / 0.75, kL, "1.4", "0.22", 'E'},
      {"6.5h", 1.0, 0.4 / 0.75, 1.0, "0.77", "0.22", 'M'}, {"6.5k", 1.0, 0.4 / 0.75, kLinv, "0.77", "0.41", 'M'},
      {"6.5f", 1.0, 0.75, kL, "1.6", "0.49", 'E'},     {"6.5i/6.8b", 1.0, 0.75, 1.0, "0.88", "0.49", 'M'},
      {"6.5l", 1.0, 0.75, kLinv, "0.88", "0.93", 'M'}, {"6.6b", 1.4 / 2.5, 0.9, kL, "1.8", "0.43", 'E'},
      {"6.8d", 1.4 / 2.5, 0.9, kL, "1.8", "0.43", 'E'},
  };
  for (const Row& r : rows) {
    const ph::Ratios x = ph::staticRatios(r.alpha, r.beta, r.lambda);
    EXPECT_TRUE(printedMatch(x.r1, r.r1)) << r.name << ": R1 = " << x.r1 << ", table " << r.r1;
    EXPECT_TRUE(printedMatch(x.r2, r.r2)) << r.name << ": R2 = " << x.r2 << ", table " << r.r2;
    EXPECT_EQ(ph::phaseName(x.phase())[0], r.phase) << r.name;
  }
  // With the exact cosines the phases are the same (the rounding only moves the last digit).
  const double lam = std::cos(20 * M_PI / 180) / std::cos(60 * M_PI / 180);
  EXPECT_EQ(ph::staticRatios(1.0, 0.75, lam).phase(), ph::Phase::E);
  EXPECT_EQ(ph::staticRatios(1.0, 0.75, 1 / lam).phase(), ph::Phase::M);
}

TEST(Phase, DynamicRatiosAgainstTable5NamingTheDiscrepancies) {
  // R1 of every entry and R2 of 7.4b,c and 7.5b,c follow eq. 7.4-7.9 as printed (7.6 needs the
  // text's rounded beta = 0.33: exact 1/3 gives 18.7, not 19.3).
  const Row ok[] = {
      {"7.4b", 1, 0.75, kL, "1.65", "0.59", 'E'}, {"7.4c", 1, 0.75, 1.0, "0.88", "0.59", 'M'},
      {"7.5b", 1, 0.9, kL, "1.79", "0.84", 'E'},  {"7.5c", 1, 0.9, 1.0, "0.95", "0.84", 'M'},
  };
  for (const Row& r : ok) {
    const ph::Ratios x = ph::dynamicRatios(r.alpha, r.beta, r.lambda);
    EXPECT_TRUE(printedMatch(x.r1, r.r1)) << r.name << ": R1 = " << x.r1 << ", table " << r.r1;
    EXPECT_TRUE(printedMatch(x.r2, r.r2)) << r.name << ": R2 = " << x.r2 << ", table " << r.r2;
    EXPECT_EQ(ph::phaseName(x.phase())[0], r.phase) << r.name;
  }
  EXPECT_TRUE(printedMatch(ph::dynamicRatios(1, 0.75, kLinv).r1, "0.88"));  // 7.4d
  EXPECT_TRUE(printedMatch(ph::dynamicRatios(1, 0.9, kLinv).r1, "0.95"));   // 7.5d
  EXPECT_TRUE(printedMatch(ph::dynamicRatios(1, 0.33, kL).r1, "36.3"));     // 7.6b
  EXPECT_TRUE(printedMatch(ph::dynamicRatios(1, 0.33, 1.0).r1, "19.3"));    // 7.6c
  EXPECT_TRUE(printedMatch(ph::dynamicRatios(1, 0.33, kLinv).r1, "19.3"));  // 7.6d
  EXPECT_FALSE(printedMatch(ph::dynamicRatios(1, 1.0 / 3.0, 1.0).r1, "19.3"));

  // Discrepancy 1: table 5's R2 of 7.4d (0.65), 7.5d (1.41), 7.6b/c (2.02) and 7.6d (3.69) follow
  // none of eq. 7.5/7.7/7.9, which give 2 a b^3/(a b^3 + 1) / min(lambda, 1):
  struct Bad { const char* name; double beta, lambda; const char* table; double ours; };
  const Bad bad[] = {{"7.4d", 0.75, kLinv, "0.65", 1.12}, {"7.5d", 0.9, kLinv, "1.41", 1.59},
                     {"7.6b", 0.33, kL, "2.02", 0.069}, {"7.6d", 0.33, kLinv, "3.69", 0.131}};
  for (const Bad& b : bad) {
    const double r2 = ph::dynamicRatios(1, b.beta, b.lambda).r2;
    EXPECT_FALSE(printedMatch(r2, b.table)) << b.name << " now matches table 5: update docs/science.md";
    EXPECT_NEAR(r2, b.ours, 0.01) << b.name;
  }
  // Discrepancy 2: 7.4d is "E" in table 4 but "M" in the text and in table 5 (R 0.88, 0.65); the
  // printed equations give E (R2 = 1.12), as table 4 does.
  EXPECT_EQ(ph::dynamicRatios(1, 0.75, kLinv).phase(), ph::Phase::E);
  // Table 4's remaining phases: 7.5d, 7.6b-d E; 7.6e (slow shear: the static diagram) M.
  EXPECT_EQ(ph::dynamicRatios(1, 0.9, kLinv).phase(), ph::Phase::E);
  for (double l : {kL, 1.0, kLinv}) EXPECT_EQ(ph::dynamicRatios(1, 1.0 / 3.0, l).phase(), ph::Phase::E);
  EXPECT_EQ(ph::staticRatios(1, 1.0 / 3.0, 1.0).phase(), ph::Phase::M);
}

TEST(Phase, VanDerWaalsRatiosFollowEq825And826) {
  // eq. 8.25-8.26 with phi = 1 reduce to the static forms at lambda = 1; phi scales R1 up, R2 down.
  for (double a : {0.52, 1.0, 1.92})
    for (double b : {0.3, 0.6, 0.9}) {
      const auto s = ph::staticRatios(a, b, 1.0), v = ph::vdwRatios(a, b, 1.0), v2 = ph::vdwRatios(a, b, 1.6);
      EXPECT_DOUBLE_EQ(v.r1, s.r1);
      EXPECT_DOUBLE_EQ(v.r2, s.r2);
      EXPECT_NEAR(v2.r1, 1.6 * v.r1, 1e-12 * v.r1);
      EXPECT_NEAR(v2.r2, v.r2 / 1.6, 1e-12 * v.r2);
    }
}

TEST(Phase, AnalyticBoundariesAgreeWithABruteForceScan) {
  // For each diagram, density ratio and size ratio: scan x finely and find where both R < 1; the
  // interval must be mBand's. Where the printed boundary formulas apply they must agree too.
  const ph::Diagram ds[] = {ph::Diagram::Static, ph::Diagram::Dynamic, ph::Diagram::VanDerWaals};
  int printed_checked = 0, printed_inapplicable = 0;
  for (ph::Diagram d : ds)
    for (double a : {0.56, 1.0, 1.78, 3.0})
      for (int k = 1; k <= 40; ++k) {
        const double b = k / 40.0;
        const int n = 40000;
        double lo = NAN, hi = NAN;
        for (int i = 1; i < n; ++i) {
          const double x = 4.0 * i / n;
          if (ph::ratios(d, a, b, x).phase() == ph::Phase::M) {
            if (std::isnan(lo)) lo = x;
            hi = x;
          }
        }
        const ph::Band band = ph::mBand(d, a, b);
        const double h = 4.0 / n;
        if (std::isnan(lo)) {
          EXPECT_TRUE(band.empty() || band.hi - band.lo < h || band.lo >= 4.0 - h) << ph::diagramName(d) << " a=" << a << " b=" << b;
          continue;
        }
        ASSERT_FALSE(band.empty()) << ph::diagramName(d) << " a=" << a << " b=" << b;
        EXPECT_NEAR(lo, band.lo, 1.5 * h) << ph::diagramName(d) << " a=" << a << " b=" << b;
        EXPECT_NEAR(hi, std::min(band.hi, 4.0), 1.5 * h) << ph::diagramName(d) << " a=" << a << " b=" << b;
        // The printed boundaries: eq. 6.7 / 8.30 (alpha beta^3 < 1) and eq. 7.10 (regime of eq. 7.4).
        const double m = a * b * b * b;
        const bool regime74 = a < (3 * b - 1) / (b * b * b * (b + 1));
        if ((d != ph::Diagram::Dynamic && m < 1) || (d == ph::Diagram::Dynamic && regime74)) {
          const double plo = d == ph::Diagram::Dynamic ? 2 * m / (m + 1) : 0.5 * a * (b * b * b + b * b);
          EXPECT_NEAR(band.lo, plo, 1e-12) << ph::diagramName(d) << " a=" << a << " b=" << b;
          EXPECT_NEAR(band.hi, 2 / (1 + b), 1e-12) << ph::diagramName(d) << " a=" << a << " b=" << b;
          ++printed_checked;
        } else {
          ++printed_inapplicable;
        }
      }
  EXPECT_GT(printed_checked, 100);
  EXPECT_GT(printed_inapplicable, 0);
  // The source's claim "alpha beta^3 > 1: no M phase" holds for liquid bridges but not for van der
  // Waals (there R2 carries 1/phi): at alpha = 2, beta = 0.9 an M band exists for phi in (1.06, 1.54).
  EXPECT_TRUE(ph::mBand(ph::Diagram::Static, 2.0, 0.9).empty());
  const ph::Band v = ph::mBand(ph::Diagram::VanDerWaals, 2.0, 0.9);
  EXPECT_NEAR(v.lo, 1.9 / 1.8, 1e-12);
  EXPECT_NEAR(v.hi, 2 * 2.0 * 0.729 / 1.9, 1e-12);
  // Dynamic diagram at alpha = 1: no M phase below beta ~ 0.36 (R1 of eq. 7.6), which eq. 7.10 misses.
  EXPECT_TRUE(ph::mBand(ph::Diagram::Dynamic, 1.0, 0.33).empty());
  EXPECT_FALSE(ph::mBand(ph::Diagram::Dynamic, 1.0, 0.40).empty());
}

TEST(Phase, BondNumbersFromTheirDefinitions) {
  // eq. 5.1 for like particles: Bo = 3 gamma / (2 R^2 rho g) (cos 0 = 1).
  const double g = 9.81, gam = 0.072;
  EXPECT_NEAR(ph::bondNumber(gam, g, 1e-3, 2500, 1, 1e-3, 2500, 1), 3 * gam / (2 * 1e-6 * 2500 * g), 1e-12);
  // eq. 6.1: R_e = 2 R1 R2/(R1 + R2), the lighter mass, the smaller cosine.
  const double R1 = 0.75e-3, R2 = 1e-3, c1 = std::cos(0.349), c2 = 0.5;
  const double want = 3 * gam * (2 * R1 * R2 / (R1 + R2)) * c2 / (2 * g * R1 * R1 * R1 * 2500);
  EXPECT_NEAR(ph::bondNumber(gam, g, R1, 2500, c1, R2, 2500, c2), want, 1e-12 * want);
  // The ratios of Bond numbers are the closed forms of eq. 6.4-6.5.
  const double b11 = ph::bondNumber(gam, g, R1, 2500, c1, R1, 2500, c1);
  const double b22 = ph::bondNumber(gam, g, R2, 1400, c2, R2, 1400, c2);
  const double b12 = ph::bondNumber(gam, g, R1, 2500, c1, R2, 1400, c2);
  const auto r = ph::staticRatios(2500.0 / 1400.0, R1 / R2, c1 / c2);
  EXPECT_NEAR(b11 / b12, r.r1, 1e-12 * r.r1);
  EXPECT_NEAR(b22 / b12, r.r2, 1e-12 * r.r2);
  // eq. 8.22 against its definition: 2 pi Gamma R* / (4/3 pi g m_min/rho).
  const double Rs = R1 * R2 / (R1 + R2);
  EXPECT_NEAR(ph::vdwBondNumber(0.2, g, R1, 2500, R2, 2500), 2 * M_PI * 0.2 * Rs / (4.0 / 3.0 * M_PI * g * R1 * R1 * R1 * 2500),
              1e-9);
  // eq. 5.2.
  EXPECT_NEAR(ph::collisionNumber(gam, 1, 1e-3, 2500, 1, 10), 2 * gam / (2500 * 1e-9 * 100), 1e-9);
}

namespace {
const std::string kWet = std::string(DEM_SOURCE_DIR) + "/scenes/tumbler_wet.toml";
}

TEST(Phase, SceneAnalysisOrdersSpeciesAndMatchesTheClosedForm) {
  // tumbler_wet.toml: species 0 large (1.2 mm, 20 deg), species 1 small (0.8 mm, 40 deg).
  const dem::Scene s = dem::loadScene(kWet);
  const auto reps = ph::analyse(s);
  ASSERT_EQ(reps.size(), 1u);
  const ph::Report& r = reps[0];
  EXPECT_EQ(r.small, 1);
  EXPECT_EQ(r.large, 0);
  EXPECT_NEAR(r.beta, 0.8 / 1.2, 1e-12);
  EXPECT_NEAR(r.x, std::cos(40 * M_PI / 180) / std::cos(20 * M_PI / 180), 1e-12);
  EXPECT_NEAR(r.pairs[0].bond / r.pairs[2].bond, r.stat.r1, 1e-9 * r.stat.r1);
  EXPECT_NEAR(r.pairs[1].bond / r.pairs[2].bond, r.stat.r2, 1e-9 * r.stat.r2);
  // the scene file's own comment: Bo_g(large) = 2.87, Bo_g(small) = 5.27
  EXPECT_NEAR(r.pairs[1].bond, 2.87, 0.01);
  EXPECT_NEAR(r.pairs[0].bond, 5.27, 0.01);
  // 30 rpm in a 60 mm drum: the tumbler estimate of the shear rate is 50 omega.
  EXPECT_NEAR(r.shear_rate, 50 * 30 * 2 * M_PI / 60, 1e-9);
  EXPECT_GT(r.co11, 0);
  EXPECT_NE(ph::formatReports(reps).find("PREDICTED PHASE"), std::string::npos);
  EXPECT_NE(ph::reportsJson(reps).find("predicted_phase"), std::string::npos);
}

TEST(Phase, BadInputGivesAClearMessage) {
  auto err = [](const std::vector<std::string>& sets, const std::string& path = kWet) {
    try {
      ph::analyse(dem::loadScene(path, sets));
    } catch (const dem::SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string dry = std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml";
  EXPECT_NE(err({}, dry).find("a dry scene has no Bond number"), std::string::npos) << err({}, dry);
  EXPECT_NE(err({"run.gravity=[0.0,0.0,0.0]"}).find("gravity"), std::string::npos);
  EXPECT_THROW(ph::staticRatios(1, 1.5, 1), std::invalid_argument);  // beta > 1: species 1 is the smaller
  EXPECT_THROW(ph::staticRatios(-1, 0.5, 1), std::invalid_argument);
  EXPECT_THROW(ph::dynamicRatios(1, 0.5, 0), std::invalid_argument);
}

TEST(Phase, DiagramPngIsWritten) {
  const auto dir = std::filesystem::temp_directory_path() / "dem_phase_test";
  std::filesystem::create_directories(dir);
  const std::string p = (dir / "static.png").string();
  std::filesystem::remove(p);
  const auto pts = dem::sourceExperiments(ph::Diagram::Static, 1.0);
  EXPECT_GE(pts.size(), 10u);
  dem::drawPhaseDiagram(p, ph::Diagram::Static, 1.0, pts, "test");
  EXPECT_GT(std::filesystem::file_size(p), 2000u);
  EXPECT_THROW(dem::drawPhaseDiagram((dir / "x.png").string(), ph::Diagram::Static, 0.0, {}, "t"),
               std::invalid_argument);
}

namespace {
using dem::test::CmdResult;
CmdResult runDem(const std::string& args) {
  return dem::test::runDem(
      args, (std::filesystem::temp_directory_path() / ("dem_phase_cli_" + std::to_string(::getpid()) + ".log")).string());
}
}  // namespace

TEST(Phase, CommandLine) {
  // tumbler_wet.toml: beta = 0.8/1.2, lambda = cos 40/cos 20 = 0.815, alpha = 1: static R1 = 0.833, R2 = 0.454, M.
  const CmdResult r = runDem("phase " + kWet);
  EXPECT_EQ(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("R1 = 0.833, R2 = 0.454  -> phase M"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("PREDICTED PHASE: M"), std::string::npos) << r.output;
  // --set reaches the analysis: small 10 deg, large 40 deg gives lambda = 1.29 > 2/(1 + beta) = 1.2: E.
  const CmdResult s = runDem("phase " + kWet + " --set species.1.contact_angle_deg=10 --set species.0.contact_angle_deg=40 --json");
  EXPECT_EQ(s.rc, 0) << s.output;
  EXPECT_NE(s.output.find("\"predicted_phase\": \"E\""), std::string::npos) << s.output;
  const CmdResult d = runDem("phase " + std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml");
  EXPECT_EQ(d.rc, 2);
  EXPECT_NE(d.output.find("a dry scene has no Bond number"), std::string::npos) << d.output;
  const CmdResult n = runDem("phase");
  EXPECT_EQ(n.rc, 2);
  EXPECT_NE(n.output.find("give a SCENE.toml"), std::string::npos) << n.output;
  const std::string png = (std::filesystem::temp_directory_path() / "dem_phase_cli.png").string();
  std::filesystem::remove(png);
  const CmdResult g = runDem("phase --diagram " + png + " --kind dynamic");
  EXPECT_EQ(g.rc, 0) << g.output;
  EXPECT_TRUE(std::filesystem::exists(png));
}

// A [[pair]] hamaker reaches `dem phase` as it reaches the law: without one the Bond-number ratios
// are the closed form of eq. 8.25-8.26; with a cross-pair override the ratios are the Bond
// numbers' own (the closed form assumes Gamma12 = sqrt(Gamma11 Gamma22)), with a note saying so.
TEST(Phase, PairOverrideOfTheHamakerConstantReachesThePrediction) {
  std::ifstream in(std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  auto insertAfter = [&](const std::string& at, const std::string& what) {
    const size_t k = text.find(at);
    ASSERT_NE(k, std::string::npos) << at;
    text.insert(k + at.size(), what);
  };
  insertAfter("[model]\n", "cohesion = [\"van_der_waals\"]\n");
  insertAfter("name = \"large\"\n", "hamaker = 6.5e-20\n");
  insertAfter("name = \"small\"\n", "hamaker = 2.6e-19\n");
  insertAfter("[wall]", "\nhamaker = 6.5e-20");
  text += "\n[van_der_waals]\n";
  const dem::Scene plain = dem::parseScene(text, "vdw.toml");
  const ph::Report a = ph::analyse(plain).at(0);
  EXPECT_NEAR(a.pairs[0].bond / a.pairs[2].bond, a.stat.r1, 1e-9 * a.stat.r1);
  EXPECT_NEAR(a.pairs[1].bond / a.pairs[2].bond, a.stat.r2, 1e-9 * a.stat.r2);
  const dem::Scene over =
      dem::parseScene(text + "\n[[pair]]\nspecies = [\"large\", \"small\"]\nhamaker = 1.3e-18\n", "vdw_pair.toml");
  const ph::Report b = ph::analyse(over).at(0);
  // the cross pair's Bond number scales with its Gamma: 1.3e-18 / sqrt(6.5e-20 x 2.6e-19) = 10
  EXPECT_NEAR(b.pairs[2].bond / a.pairs[2].bond, 10.0, 1e-9);
  EXPECT_EQ(b.pairs[0].bond, a.pairs[0].bond);
  EXPECT_NEAR(b.stat.r1, a.stat.r1 / 10, 1e-9 * a.stat.r1);
  EXPECT_NEAR(b.stat.r2, a.stat.r2 / 10, 1e-9 * a.stat.r2);
  EXPECT_EQ(b.stat.phase(), ph::Phase::M);  // a strong unlike bond mixes
  bool noted = false;
  for (const auto& n : b.notes) noted = noted || n.find("[[pair]]") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace t_phase

// The per-run answer of the accuracy study (src/analysis/accuracy_report.hpp): the settings a run
// used, and for each knob the study's entry for that setting (default, measured, not measured).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/accuracy_report.hpp"
#include "scene.hpp"

namespace t_accuracy_report {  // one namespace per file: the tests compile in unity batches

using dem::accuracyReport;
using dem::parseScene;
using dem::Scene;

// A table of the study's shape with made-up numbers: the report must hand them back unchanged.
nlohmann::json table() {
  return nlohmann::json::parse(R"({
    "defaults": {"dt_fraction": "0.25", "skin": "0.05", "reorder_every": "20", "normal": "thornton",
                 "tangential": "mindlin", "rolling": "none", "precision": "double", "table_points": "64",
                 "min_gap": "1e-3"},
    "knobs": {
      "default": {"dry": {"bed": "dry", "cost_ratio": 1, "seeds": 3,
                          "statistics": {"angle_deg": {"effect": 0, "ci95": 0.7, "unit": "deg", "significant": false}}},
                  "wet": {"bed": "wet", "cost_ratio": 1, "seeds": 3,
                          "statistics": {"angle_deg": {"effect": 0, "ci95": 0.9, "unit": "deg", "significant": false}}}},
      "dt_fraction": {"0.1": {"bed": "dry", "cost_ratio": 2.4, "seeds": 3,
                              "statistics": {"angle_deg": {"effect": -0.3, "ci95": 0.5, "unit": "deg", "significant": false}}},
                      "0.32": {"bed": "dry", "cost_ratio": 0.65, "seeds": 3,
                              "statistics": {"angle_deg": {"effect": 1.1, "ci95": 0.4, "unit": "deg", "significant": true}}}},
      "table_points": {"16": {"bed": "wet", "cost_ratio": 0.97, "seeds": 3,
                              "statistics": {"angle_deg": {"effect": 0.2, "ci95": 0.3, "unit": "deg", "significant": false}}}}
    },
    "statistics": {"angle_deg": {"name": "dynamic angle of repose", "unit": "deg"}},
    "measured_on": {"dry": "scenes/tumbler.toml", "wet": "scenes/tumbler_wet.toml"}
  })");
}

Scene tumbler(const std::vector<std::string>& sets = {}) {
  return dem::loadScene(std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml", sets);
}

TEST(AccuracyReport, SettingsAreTheScenesAndTheDefaultGetsItsNoiseBand) {
  const Scene sc = tumbler({"run.skin=0.1", "model.tangential=\"linear_coulomb\""});
  const nlohmann::json r = accuracyReport(sc, 0.25, false, table());
  EXPECT_DOUBLE_EQ(r["settings"]["dt_fraction"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(r["settings"]["skin"].get<double>(), 0.1);
  EXPECT_EQ(r["settings"]["reorder_every"], 20);
  EXPECT_EQ(r["settings"]["tangential"], "linear_coulomb");
  EXPECT_EQ(r["settings"]["precision"], "double");
  EXPECT_FALSE(r["settings"].contains("table_points"));  // a dry scene: no capillary knob
  const auto& e = r["expected_error"];
  EXPECT_EQ(e["dt_fraction"]["status"], "default");
  EXPECT_DOUBLE_EQ(e["dt_fraction"]["statistics"]["angle_deg"]["ci95"].get<double>(), 0.7);  // the dry band
  EXPECT_EQ(e["skin"]["status"], "not_measured");
  EXPECT_EQ(e["skin"]["measured_settings"], nlohmann::json::array({"0.05"}));
  EXPECT_EQ(e["tangential"]["status"], "not_measured");
  EXPECT_FALSE(e.contains("table_points"));
}

TEST(AccuracyReport, AMeasuredSettingIsFoundByValueAndHandsBackTheStudysNumbers) {
  const Scene sc = tumbler({"run.dt_fraction=0.32"});
  // 0.32 given as 0.32 + 1e-12 (an effective fraction from run.dt) still matches the label "0.32".
  const nlohmann::json r = accuracyReport(sc, 0.32 + 1e-12, false, table());
  const auto& d = r["expected_error"]["dt_fraction"];
  EXPECT_EQ(d["status"], "measured");
  EXPECT_DOUBLE_EQ(d["cost_vs_default"].get<double>(), 0.65);
  EXPECT_DOUBLE_EQ(d["statistics"]["angle_deg"]["effect"].get<double>(), 1.1);
  EXPECT_TRUE(d["statistics"]["angle_deg"]["significant"].get<bool>());
  const nlohmann::json miss = accuracyReport(sc, 0.3, false, table());
  EXPECT_EQ(miss["expected_error"]["dt_fraction"]["status"], "not_measured");
  EXPECT_EQ(miss["expected_error"]["dt_fraction"]["measured_settings"], nlohmann::json::array({"0.25", "0.1", "0.32"}));
  const nlohmann::json fl = accuracyReport(sc, 0.25, true, table());
  EXPECT_EQ(fl["settings"]["precision"], "float");
  EXPECT_EQ(fl["expected_error"]["precision"]["status"], "not_measured");
}

TEST(AccuracyReport, WetKnobsAppearWithTheirEffectAndReferToTheWetDefault) {
  const Scene sc = dem::loadScene(std::string(DEM_SOURCE_DIR) + "/scenes/tumbler_wet.toml", {"capillary.table_points=16"});
  const nlohmann::json r = accuracyReport(sc, 0.25, false, table());
  EXPECT_EQ(r["settings"]["table_points"], 16);
  EXPECT_DOUBLE_EQ(r["settings"]["min_gap"].get<double>(), 1e-3);
  EXPECT_EQ(r["expected_error"]["table_points"]["status"], "measured");
  EXPECT_DOUBLE_EQ(r["expected_error"]["table_points"]["statistics"]["angle_deg"]["effect"].get<double>(), 0.2);
  EXPECT_EQ(r["expected_error"]["min_gap"]["status"], "default");
  EXPECT_DOUBLE_EQ(r["expected_error"]["min_gap"]["statistics"]["angle_deg"]["ci95"].get<double>(), 0.9);  // wet band
}

TEST(AccuracyReport, WithoutATableTheSettingsAreStillReported) {
  const nlohmann::json r = accuracyReport(tumbler(), 0.25, false, nlohmann::json::object());
  EXPECT_TRUE(r["expected_error"].is_null());
  EXPECT_EQ(r["settings"]["normal"], "thornton");
}

TEST(AccuracyReport, TheCompiledTableIsTheCommittedStudyFile) {
  std::ifstream in(std::string(DEM_SOURCE_DIR) + "/docs/accuracy/stationary/expected_error.json");
  if (!in) GTEST_SKIP() << "no docs/accuracy/stationary/expected_error.json in this tree";
  EXPECT_EQ(dem::accuracyTable(), nlohmann::json::parse(in));
  EXPECT_TRUE(dem::accuracyTable().contains("knobs"));
}

}  // namespace t_accuracy_report

#include "analysis/accuracy_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "dem/types.hpp"

namespace dem {

namespace {

// The JSON text of docs/accuracy/stationary/expected_error.json as a raw string literal, written
// by CMake into the build tree (generated/accuracy_table.inc).
const char* kTableText =
#include "accuracy_table.inc"
    ;

std::string numberLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A numeric setting matches a label when both parse and agree to 1e-9 relative.
bool sameSetting(const std::string& label, const std::string& value) {
  if (label == value) return true;
  char* e1 = nullptr;
  char* e2 = nullptr;
  const double a = std::strtod(label.c_str(), &e1), b = std::strtod(value.c_str(), &e2);
  if (e1 == label.c_str() || *e1 != '\0' || e2 == value.c_str() || *e2 != '\0') return false;
  return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

nlohmann::json knobAnswer(const nlohmann::json& table, const std::string& knob, const std::string& bed,
                          const std::string& value) {
  nlohmann::json out = {{"setting", value}};
  const auto& defaults = table.value("defaults", nlohmann::json::object());
  const auto& knobs = table.value("knobs", nlohmann::json::object());
  if (defaults.contains(knob) && sameSetting(defaults[knob].get<std::string>(), value)) {
    out["status"] = "default";
    if (knobs.contains("default") && knobs["default"].contains(bed)) {
      out["statistics"] = knobs["default"][bed]["statistics"];
      out["note"] = "the study's default: each ci95 is the noise band, what two default ensembles differ by";
    }
    out["cost_vs_default"] = 1.0;
    return out;
  }
  std::vector<std::string> measured;
  if (knobs.contains(knob)) {
    for (const auto& [label, entry] : knobs[knob].items()) {
      measured.push_back(label);
      if (sameSetting(label, value)) {
        out["status"] = "measured";
        out["cost_vs_default"] = entry["cost_ratio"];
        out["statistics"] = entry["statistics"];
        out["seeds"] = entry["seeds"];
        return out;
      }
    }
  }
  if (defaults.contains(knob)) measured.insert(measured.begin(), defaults[knob].get<std::string>());
  out["status"] = "not_measured";
  out["measured_settings"] = measured;
  return out;
}

}  // namespace

const nlohmann::json& accuracyTable() {
  static const nlohmann::json table = [] {
    nlohmann::json t = nlohmann::json::parse(kTableText, nullptr, /*allow_exceptions=*/false);
    return t.is_discarded() || !t.is_object() ? nlohmann::json::object() : t;
  }();
  return table;
}

nlohmann::json accuracyReport(const Scene& scene, double dt_fraction, bool single_precision, const nlohmann::json& table) {
  const bool cap = scene.cohesion.capillary, lub = scene.cohesion.lubrication;
  nlohmann::json settings = {{"dt_fraction", dt_fraction},       {"skin", scene.run.skin},
                             {"reorder_every", scene.run.reorder_every}, {"normal", scene.normal},
                             {"tangential", scene.tangential},   {"rolling", scene.rolling},
                             {"precision", single_precision ? "float" : "double"}};
  if (scene.run.dt > 0) settings["dt_s"] = scene.run.dt;
  if (cap) settings["table_points"] = scene.cohesion.table_points;
  if (lub) settings["min_gap"] = scene.cohesion.lub_min_gap;
  nlohmann::json out = {{"settings", settings}};
  if (!table.contains("knobs")) {
    out["expected_error"] = nullptr;
    out["note"] = "this binary was built without the study's table (docs/accuracy/stationary/expected_error.json)";
    return out;
  }
  // The wet knobs were measured in the wet tumbler, the rest in the dry one (whose noise band a wet
  // scene's dry knobs are then referred to, as an indication).
  std::vector<std::pair<std::string, std::string>> knobs = {
      {"dt_fraction", numberLabel(dt_fraction)}, {"skin", numberLabel(scene.run.skin)},
      {"reorder_every", std::to_string(scene.run.reorder_every)}, {"normal", scene.normal},
      {"tangential", scene.tangential}, {"rolling", scene.rolling}, {"precision", single_precision ? "float" : "double"}};
  if (cap) knobs.emplace_back("table_points", std::to_string(scene.cohesion.table_points));
  if (lub) knobs.emplace_back("min_gap", numberLabel(scene.cohesion.lub_min_gap));
  nlohmann::json expected = nlohmann::json::object();
  for (const auto& [knob, value] : knobs) {
    const bool wet_knob = knob == "table_points" || knob == "min_gap";
    expected[knob] = knobAnswer(table, knob, wet_knob ? "wet" : "dry", value);
  }
  out["expected_error"] = expected;
  out["statistics"] = table.value("statistics", nlohmann::json::object());
  out["measured_on"] = table.value("measured_on", nlohmann::json::object());
  out["study"] = table.value("study", nlohmann::json::object());
  out["note"] = std::string("effects on the tumbler's stationary statistics, setting minus default with a 95 % "
                            "interval (docs/accuracy.md); measured in the tumbler scenes") +
                (scene.kind == SceneKind::Tumbler ? "" : ": for this scene kind an indication only");
  return out;
}

nlohmann::json accuracyReport(const Scene& scene, double dt_fraction) {
  return accuracyReport(scene, dt_fraction, sizeof(real) == sizeof(float), accuracyTable());
}

}  // namespace dem

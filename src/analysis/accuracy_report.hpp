// The per-run answer of the accuracy study (issue 14), host only: every run's summary.json carries
// the accuracy settings it used ("accuracy.settings") and, for each knob the stationary study
// (bench/accuracy/stationary_study.py) measured, what that setting was measured to change in the
// tumbler's stationary statistics against the default, with its 95 % interval, and what it costs
// ("accuracy.expected_error"). The table is docs/accuracy/stationary/expected_error.json, compiled
// into the binary at configure time (CMake), so a run reports the study its binary was built with.
//
// Per knob, "status" is one of
//   "default"      the scene uses the default: "statistics" hold the noise band (what two default
//                  ensembles of the study differ by), effect 0;
//   "measured"     the study ran this setting: effect = setting - default, paired by seed, ci95 its
//                  interval, "significant" when the interval excludes zero, cost_vs_default the CPU
//                  time per revolution against the default;
//   "not_measured" the study did not run it: "measured_settings" lists what it ran.
// Knobs of an effect the scene does not use (table_points without capillary, min_gap without
// lubrication) are left out. The statistics were measured on scenes/tumbler.toml (dry knobs) and
// scenes/tumbler_wet.toml (wet knobs): for another scene they are an indication, not a measurement.
#pragma once
#include <nlohmann/json.hpp>

#include "scene.hpp"

namespace dem {

/// The study's table compiled into this binary (an empty object when it was built without one).
const nlohmann::json& accuracyTable();

/// "accuracy" of summary.json from a given table. `dt_fraction` is the run's effective fraction of
/// the Rayleigh step (run.dt_fraction, or run.dt over the Rayleigh step); `single_precision` the
/// build's real type.
nlohmann::json accuracyReport(const Scene& scene, double dt_fraction, bool single_precision, const nlohmann::json& table);

/// The same with accuracyTable() and this build's precision.
nlohmann::json accuracyReport(const Scene& scene, double dt_fraction);

}  // namespace dem

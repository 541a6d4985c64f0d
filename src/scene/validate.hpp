// Internal to the scene parser: the per-kind validators that live outside src/scene.cpp, and the
// checks they share with it. Keys and rules are documented in docs/scene-format.md.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

#include <toml++/toml.h>

#include "scene.hpp"
#include "scene/reader.hpp"

namespace dem::scene_detail {

/// The schema (src/scene/schema.cpp): the allowed keys of every table, used by the parser and --set.
extern const Keys kTopKeys;
extern const Keys kRunKeys;
extern const Keys kSpeciesKeys;
extern const Keys kWallKeys;
extern const Keys kModelKeys;
extern const Keys kNormalModels;
extern const Keys kTangentialModels;
extern const Keys kCohesionEffects;
extern const Keys kRollingModels;
extern const Keys kCapillaryKeys;
extern const Keys kLubricationKeys;
extern const Keys kVdwKeys;
extern const Keys kCoulombKeys;
extern const Keys kAdhesionKeys;
extern const Keys kTumblerKeys;
extern const Keys kImpactKeys;
extern const Keys kBoxKeys;
extern const Keys kInitialKeys;
/// The allowed keys of table `table` (nullptr: not a table of the schema).
const Keys* tableKeys(const std::string& table);

/// Apply one "dotted.key=value" override (--set) to the document before validation; SceneError
/// naming the key and the nearest allowed ones otherwise (src/scene/schema.cpp).
void applyOverride(toml::table& root, const std::string& ov, const std::string& file);
/// Position (1-based line, column) of the first byte that breaks UTF-8, or nullopt if valid.
std::optional<std::pair<std::size_t, std::size_t>> badUtf8(const std::string& s);

/// The keys of [shear_cell] (src/scene/shear_cell_keys.cpp); also the --set schema of that table.
extern const Keys kShearCellKeys;

/// 1 or 2 species whose fractions sum to 1 within 1e-9 (skipped with a data file); `kind` names
/// the scene kind in the message ("tumbler", "shear_cell"). Defined in src/scene.cpp.
void checkSpeciesMix(const Scene& s, const Reader& top, const std::string& kind);

/// [shear_cell] (kind = "shear_cell"), read into s.shear. Needs the species, run.duration and
/// run.gravity already read; `run` is the [run] Reader (run.gravity is refused through it).
void validateShearCell(Scene& s, const toml::table* t, const Reader& top, const Reader& run);

/// The keys of [probe] (src/scene/probe_keys.cpp); also the --set schema of that table.
extern const Keys kProbeKeys;

/// [probe] (kind = "probe"), read into s.probe. Needs the species already read; switches
/// run.gravity off (and refuses it through `run`, the [run] Reader, when given).
void validateProbe(Scene& s, const toml::table* t, const Reader& run);

/// The keys of [[pair]] (src/scene/pair_keys.cpp); also the --set schema of pair.<index>.<key>.
extern const Keys kPairKeys;

/// [[pair]] (optional, any kind): per-pair overrides read into s.pairs. Needs the species, the
/// model (the ranges follow the effects, as for [[species]]) already read.
void validatePairs(Scene& s, const toml::table& root, const Reader& top);

}  // namespace dem::scene_detail

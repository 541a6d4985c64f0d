// Internal to the scene parser: the per-kind validators that live outside src/scene.cpp, and the
// checks they share with it. Keys and rules are documented in docs/scene-format.md.
#pragma once
#include <string>

#include "scene.hpp"
#include "scene/reader.hpp"

namespace dem::scene_detail {

/// The keys of [shear_cell] (src/scene/shear_cell_keys.cpp); also the --set schema of that table.
extern const Keys kShearCellKeys;

/// 1 or 2 species whose fractions sum to 1 within 1e-9 (skipped with a data file); `kind` names
/// the scene kind in the message ("tumbler", "shear_cell"). Defined in src/scene.cpp.
void checkSpeciesMix(const Scene& s, const Reader& top, const std::string& kind);

/// [shear_cell] (kind = "shear_cell"), read into s.shear. Needs the species, run.duration and
/// run.gravity already read; `run` is the [run] Reader (run.gravity is refused through it).
void validateShearCell(Scene& s, const toml::table* t, const Reader& top, const Reader& run);

}  // namespace dem::scene_detail

// The scene schema (the allowed keys of every table) and the --set overrides applied to a scene
// document before validation (host only). Declared in src/scene/validate.hpp; the keys are
// documented in docs/scene-format.md.
#include <algorithm>
#include <optional>
#include <string>

#include "model/model_space.hpp"
#include "scene/validate.hpp"

namespace dem::scene_detail {

// The schema: allowed keys per table. Parser and --set both use these lists.
const Keys kTopKeys = {"kind",    "run",         "species",       "wall",    "model",   "tumbler",
                       "impact",  "capillary",   "lubrication",   "van_der_waals", "coulomb",
                       "adhesion", "box",     "initial",     "shear_cell", "probe", "pair"};
const Keys kRunKeys = {"dt_fraction", "dt", "max_impact_speed", "duration", "snapshot_interval",
                       "series_interval", "skin", "reorder_every", "seed", "gravity",
                       "png_each_snapshot", "checkpoint_interval", "checkpoint_wall_interval"};
const Keys kSpeciesKeys = {"name", "radius", "density", "youngs_modulus", "poisson_ratio",
                           "friction", "yield_stress", "fraction", "wet", "contact_angle_deg",
                           "surface_energy", "hamaker", "charge", "rolling_friction", "rolling_damping"};
const Keys kWallKeys = {"youngs_modulus", "poisson_ratio", "friction", "yield_stress", "wet",
                        "contact_angle_deg", "surface_energy", "hamaker", "rolling_friction", "rolling_damping"};
const Keys kModelKeys = {"normal", "tangential", "cohesion", "rolling"};
// The law names come from the laws themselves (the registry, include/dem/laws/registry.hpp).
const Keys kNormalModels = lawNames(normalLaws());
const Keys kTangentialModels = lawNames(tangentialLaws());
const Keys kCohesionEffects = lawNames(cohesiveEffects());
const Keys kRollingModels = lawNames(rollingLaws());
const Keys kCapillaryKeys = {"surface_tension", "bridge_volume_fraction", "table_points", "liquid",
                             "film_volume_fraction", "volume_levels", "min_bridge_fraction"};
const Keys kLubricationKeys = {"viscosity", "min_gap", "max_gap"};
const Keys kVdwKeys = {"min_separation", "cutoff"};
const Keys kCoulombKeys = {"relative_permittivity", "cutoff"};
const Keys kAdhesionKeys = {"damping"};
const Keys kTumblerKeys = {"diameter", "depth", "fill_fraction", "rpm", "revolutions", "initial",
                           "segregation_cells", "until_stationary", "max_revolutions"};
const Keys kImpactKeys = {"target", "speed", "angle_deg", "spin", "species", "target_species"};
const Keys kBoxKeys = {"periodic", "lo", "hi", "steps"};
const Keys kInitialKeys = {"lammps_data", "relax_overlaps", "relax_target", "relax_max_iterations"};

const Keys* tableKeys(const std::string& table) {
  if (table == "run") return &kRunKeys;
  if (table == "species") return &kSpeciesKeys;
  if (table == "wall") return &kWallKeys;
  if (table == "model") return &kModelKeys;
  if (table == "tumbler") return &kTumblerKeys;
  if (table == "impact") return &kImpactKeys;
  if (table == "capillary") return &kCapillaryKeys;
  if (table == "lubrication") return &kLubricationKeys;
  if (table == "van_der_waals") return &kVdwKeys;
  if (table == "coulomb") return &kCoulombKeys;
  if (table == "adhesion") return &kAdhesionKeys;
  if (table == "box") return &kBoxKeys;
  if (table == "initial") return &kInitialKeys;
  if (table == "shear_cell") return &kShearCellKeys;
  if (table == "probe") return &kProbeKeys;
  return nullptr;
}

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

void applyOverride(toml::table& root, const std::string& ov, const std::string& file) {
  const auto eq = ov.find('=');
  const std::string key = trim(ov.substr(0, eq));
  auto fail = [&](const std::string& msg) -> void {
    throw SceneError(file + ": --set key '" + key + "': " + msg);
  };
  if (eq == std::string::npos || key.empty())
    throw SceneError(file + ": --set '" + ov + "': expected dotted.key=value, e.g. tumbler.rpm=20");
  Keys parts;
  for (std::size_t b = 0;;) {
    const auto dot = key.find('.', b);
    parts.push_back(key.substr(b, dot == std::string::npos ? std::string::npos : dot - b));
    if (dot == std::string::npos) break;
    b = dot + 1;
  }
  auto nearestMsg = [&](const std::string& k, const Keys& allowed, const std::string& where) {
    fail("unknown key '" + k + "'; nearest allowed keys " + where + ": " + join(nearest(k, allowed)) +
         " (all: " + join(allowed) + ")");
  };
  if (std::find(kTopKeys.begin(), kTopKeys.end(), parts[0]) == kTopKeys.end())
    nearestMsg(parts[0], kTopKeys, "at top level");

  // Parse the value as TOML: `v = <value>`; anything but exactly one key is refused.
  const std::string value = ov.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    fail("value '" + value + "' is not a TOML value (" + std::string(e.description()) +
         "); numbers, true/false, \"quoted strings\" and [arrays] are accepted");
  }
  if (parsed.size() != 1 || !parsed.get("v"))
    fail("value '" + value + "' must be a single TOML value");
  toml::node& v = *parsed.get("v");

  toml::table* target = nullptr;
  std::string leaf;
  if (parts[0] == "kind") {
    if (parts.size() != 1) fail("'kind' is a string, not a table");
    target = &root;
    leaf = "kind";
  } else if (parts[0] == "species" || parts[0] == "pair") {  // arrays of tables: <name>.<index>.<key>
    const std::string& name = parts[0];
    const Keys& allowed = name == "species" ? kSpeciesKeys : kPairKeys;
    toml::array* arr = root.get(name) ? root.get(name)->as_array() : nullptr;
    const std::size_t count = arr ? arr->size() : 0;
    const bool digits = parts.size() > 1 && !parts[1].empty() &&
                        parts[1].find_first_not_of("0123456789") == std::string::npos;
    if (parts.size() != 3 || !digits)
      fail(name + " keys are written " + name + ".<index>.<key>, e.g. " +
           (name == "species" ? "species.0.radius=0.001" : "pair.0.friction=0.2"));
    const std::size_t idx = parts[1].size() > 6 ? count : std::stoul(parts[1]);
    if (idx >= count || !(*arr)[idx].is_table())
      fail("no " + name + " " + parts[1] + ": the scene has " + std::to_string(count) + " [[" + name +
           "]] table(s)" + (count ? " (indices 0-" + std::to_string(count - 1) + ")" : ""));
    target = (*arr)[idx].as_table();
    leaf = parts[2];
    if (std::find(allowed.begin(), allowed.end(), leaf) == allowed.end())
      nearestMsg(leaf, allowed, "of [[" + name + "]]");
  } else {
    const Keys& allowed = *tableKeys(parts[0]);
    if (parts.size() != 2)
      fail("expected " + parts[0] + ".<key> with <key> one of: " + join(allowed));
    leaf = parts[1];
    if (std::find(allowed.begin(), allowed.end(), leaf) == allowed.end())
      nearestMsg(leaf, allowed, "of [" + parts[0] + "]");
    if (!root.get(parts[0])) root.insert(parts[0], toml::table{});
    target = root.get(parts[0])->as_table();
    if (!target) fail("'" + parts[0] + "' in the scene is not a table");
  }
  v.visit([&](auto&& node) { target->insert_or_assign(leaf, std::move(node)); });
}

std::optional<std::pair<std::size_t, std::size_t>> badUtf8(const std::string& s) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len != 0 && c != 0 && i + len <= s.size() && !(c == 0xC0 || c == 0xC1 || c > 0xF4);
    for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    if (ok && len == 3) {  // no overlongs, no surrogates
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);
    }
    if (ok && len == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);
    }
    if (!ok) return std::make_pair(line, col);
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
  return std::nullopt;
}

}  // namespace dem::scene_detail

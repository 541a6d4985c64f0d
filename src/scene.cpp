// Scene parsing and validation (host only). The format is documented key by key in
// docs/scene-format.md; this file is its executable form. Every error is a dem::SceneError of the
// form  "<file>: key '<dotted.key>': value <as written> is not allowed: <what is allowed>".
// The Reader and its message helpers are in src/scene/reader.hpp; kind = "shear_cell" is
// validated in src/scene/shear_cell_keys.cpp.
#include "scene.hpp"

#include <toml++/toml.h>

#include "io/lammps_data.hpp"
#include "model/model_space.hpp"
#include "scene/reader.hpp"
#include "scene/validate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace dem {
namespace scene_detail {

/// 1 or 2 species, fractions summing to 1 (tumbler and shear cell; see validate.hpp).
void checkSpeciesMix(const Scene& s, const Reader& top, const std::string& kind) {
  if (s.species.size() > 2)
    top.fail("species", std::to_string(s.species.size()) +
                            " [[species]] tables given: kind = \"" + kind + "\" needs 1 or 2 species");
  double sum = 0;
  for (const auto& sp : s.species) sum += sp.fraction;
  if (!s.data && std::abs(sum - 1.0) > 1e-9) {
    const std::string last = "species." + std::to_string(s.species.size() - 1);
    if (!top.find("species")->as_array()->back().as_table()->get("fraction"))
      top.fail(last + ".fraction", "required key is missing: species fractions must sum to 1 (within 1e-9)");
    Reader(s.source, top.find("species")->as_array()->back().as_table(), last)
        .reject("fraction", "species fractions must sum to 1 (within 1e-9); they sum to " +
                                shortestDouble(sum));
  }
}

}  // namespace scene_detail

namespace {

using namespace scene_detail;

constexpr std::size_t kMaxSceneBytes = 1u << 20;  // 1 MiB: larger files are refused unparsed

/// The cohesion keys shared by [[species]] and [wall]: wet, contact_angle_deg, surface_energy
/// (required > 0 with thornton_ning) and hamaker (required > 0 with van_der_waals). The keys are
/// accepted (and range-checked) when their effect is off, like yield_stress with hertz.
void readCohesionMaterial(const Scene& s, const Reader& r, bool& wet, double& angle,
                          double& surface_energy, double& hamaker) {
  wet = r.boolean("wet", true);
  angle = r.real("contact_angle_deg", interval(0, false, 90, true), "deg", 0.0);
  const bool ning = adhesiveNormal(s);
  if (ning && !r.has("surface_energy"))
    r.missing("surface_energy", "a number > 0 J/m^2 when model.normal = \"" + s.normal + "\" (adhesive)");
  surface_energy = r.real("surface_energy", ning ? kPositive : kNonNegative, "J/m^2", 0.0);
  const bool vdw = s.cohesion.van_der_waals;
  if (vdw && !r.has("hamaker"))
    r.missing("hamaker", "a number > 0 J when model.cohesion enables \"van_der_waals\"");
  hamaker = r.real("hamaker", vdw ? kPositive : kNonNegative, "J", 0.0);
}

/// rolling_friction (required with a rolling law) and rolling_damping, of [[species]] and [wall].
void readRollingMaterial(const Scene& s, const Reader& r, double& mu_r, double& eta_r) {
  const bool on = s.rolling != kRollingModels[0];
  if (on && !r.has("rolling_friction"))
    r.missing("rolling_friction", "a number in [0, 1] (the rolling friction coefficient mu_r) when model.rolling = \"" +
                                      s.rolling + "\"");
  mu_r = r.real("rolling_friction", interval(0, false, 1, false), "", 0.0);
  eta_r = r.real("rolling_damping", interval(0, false, 1, false), "(the epsd damping ratio)", eta_r);
}

void validateSpecies(Scene& s, const toml::table& root, const Reader& top) {
  const toml::node* n = root.get("species");
  if (!n) top.missing("species", "an array of tables [[species]] (at least one)");
  const toml::array* arr = n->as_array();
  if (!arr || arr->empty()) top.reject("species", "must be a non-empty array of tables [[species]]");
  const bool plastic = plasticNormal(s);
  const std::string normal_name = "model.normal = \"" + s.normal + "\"";
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string path = "species." + std::to_string(i);
    const toml::table* t = (*arr)[i].as_table();
    if (!t) top.fail(path, std::string("must be a table ([[species]]), got ") + typeName((*arr)[i]));
    Reader r(s.source, t, path);
    r.onlyKeys(kSpeciesKeys);
    SpeciesSpec sp;
    sp.name = r.string("name");
    for (const auto& other : s.species)
      if (other.name == sp.name) r.reject("name", "species names must be unique");
    // With [initial] lammps_data the atoms carry their own radius and density (the file wins).
    const std::optional<double> file_default = s.data ? std::optional<double>(0.0) : std::nullopt;
    sp.radius = r.real("radius", kPositive, "m", file_default);
    sp.density = r.real("density", kPositive, "kg/m^3", file_default);
    sp.youngs_modulus = r.real("youngs_modulus", kPositive, "Pa");
    sp.poisson_ratio = r.real("poisson_ratio", interval(0, false, 0.5, true), "");
    sp.friction = r.real("friction", kNonNegative, "");
    if (plastic && !r.has("yield_stress"))
      r.missing("yield_stress", "a number > 0 Pa when " + normal_name);
    sp.yield_stress = r.real("yield_stress", plastic ? kPositive : kNonNegative, "Pa", 0.0);
    if ((s.kind == SceneKind::Impact || s.kind == SceneKind::Probe) && r.has("fraction"))
      r.reject("fraction", "species fractions are only used by kind = \"tumbler\" and \"shear_cell\"");
    sp.fraction = r.real("fraction", interval(0, true, 1, false), "", 1.0);
    readCohesionMaterial(s, r, sp.wet, sp.contact_angle_deg, sp.surface_energy, sp.hamaker);
    sp.charge = r.real("charge", kAny, "C", 0.0);
    readRollingMaterial(s, r, sp.rolling_friction, sp.rolling_damping);
    s.species.push_back(sp);
  }
}

void validateTumbler(Scene& s, const toml::table* t, const Reader& top) {
  Reader r(s.source, t, "tumbler");
  r.onlyKeys(kTumblerKeys);
  TumblerSpec& tu = s.tumbler;
  tu.diameter = r.real("diameter", kPositive, "m");
  tu.depth = r.real("depth", kPositive, "m");
  tu.fill_fraction = r.real("fill_fraction", interval(0, true, 0.9, false), "",
                            s.data ? std::optional<double>(0.0) : std::nullopt);  // unused with a data file
  tu.rpm = r.real("rpm", kPositive, "rev/min");
  tu.revolutions = r.real("revolutions", kPositive, "rev");
  {
    const Keys modes = {"segregated", "mixed", "blocks"};
    tu.initial = modes[std::size_t(r.choice("initial", modes, 0))];
  }
  tu.segregation_cells = static_cast<int>(r.integer("segregation_cells", 0, 100000, 0));
  tu.until_stationary = r.boolean("until_stationary", false);
  if (tu.until_stationary) {  // the cap: required, beyond the minimum run
    if (!r.has("max_revolutions"))
      r.missing("max_revolutions", "a number > tumbler.revolutions (rev) when tumbler.until_stationary = true");
    tu.max_revolutions = r.real("max_revolutions", kPositive, "rev");
    if (!(tu.max_revolutions > tu.revolutions))
      r.reject("max_revolutions", "must be > tumbler.revolutions = " + shortestDouble(tu.revolutions) +
                                      " rev (the run goes on past revolutions until stationary, up to this cap)");
  } else if (r.has("max_revolutions")) {
    r.reject("max_revolutions", "only used with tumbler.until_stationary = true (set it, or remove max_revolutions)");
  }

  // Centrifuging: above the critical speed omega_c = sqrt(2 g / D) the bed sticks to the wall.
  const auto& g = s.run.gravity;
  const double gmag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const double rpm_crit = std::sqrt(2.0 * gmag / tu.diameter) * 60.0 / (2.0 * kPi);
  if (gmag > 0 && tu.rpm >= rpm_crit)
    r.reject("rpm", "must be > 0 rev/min and below the critical (centrifuging) speed " +
                        shortestDouble(std::floor(rpm_crit)) + " rev/min = sqrt(2|g|/D)*60/(2 pi)");

  checkSpeciesMix(s, top, "tumbler");
  double dmax = 0;
  for (const auto& sp : s.species) dmax = std::max(dmax, 2 * sp.radius);
  for (std::size_t i = 0; i < s.species.size(); ++i)
    if (2 * s.species[i].radius > tu.diameter / 4)
      Reader(s.source, top.find("species")->as_array()->at(i).as_table(), "species." + std::to_string(i))
          .reject("radius", "the particle diameter must be <= tumbler.diameter/4 = " +
                                shortestDouble(tu.diameter / 4) + " m");
  if (tu.depth < 3 * dmax)
    r.reject("depth", "must be >= 3 largest particle diameters = " + shortestDouble(3 * dmax) +
                          " m (the periodic cell list needs at least 3 cells along the depth)");
}

void validateImpact(Scene& s, const toml::table* t) {
  Reader r(s.source, t, "impact");
  r.onlyKeys(kImpactKeys);
  ImpactSpec& im = s.impact;
  im.target = r.choice("target", {"plane", "sphere"}) == 0 ? "plane" : "sphere";
  im.speed = r.real("speed", kPositive, "m/s");
  im.angle_deg = r.real("angle_deg", interval(0, false, 90, true), "deg", 0.0);
  im.spin = r.real("spin", kAny, "rad/s", 0.0);
  const long long last = static_cast<long long>(s.species.size()) - 1;
  im.species = static_cast<int>(r.integer("species", 0, last, 0));
  if (im.target == "plane" && r.has("target_species"))
    r.reject("target_species", "only used when impact.target = \"sphere\"");
  im.target_species = static_cast<int>(r.integer("target_species", 0, last, 0));
}

std::string availableEffects() {
  return "available effects: normal = " + quotedList(kNormalModels) + ", tangential = " +
         quotedList(kTangentialModels) + ", cohesion = [any of " + quotedList(kCohesionEffects) + "]";
}

/// model.cohesion = ["capillary", ...]: distinct names from kCohesionEffects; default [].
void readCohesionList(CohesionSpec& c, const Reader& m) {
  const toml::node* n = m.find("cohesion");
  if (!n) return;
  const std::string want = "an array of distinct effect names, any of " + quotedList(kCohesionEffects) +
                           " (e.g. [\"capillary\", \"lubrication\"]; [] = none)";
  const toml::array* a = n->as_array();
  if (!a) m.reject("cohesion", "must be " + want + ", got " + typeName(*n));
  for (const toml::node& e : *a) {
    const auto* str = e.as_string();
    if (!str) m.reject("cohesion", "must be " + want + "; an element is " + typeName(e));
    bool* on = cohesionFlag(c, str->get());
    if (!on) m.reject("cohesion", "\"" + str->get() + "\" is not an effect; must be " + want);
    if (*on) m.reject("cohesion", "\"" + str->get() + "\" is listed twice; must be " + want);
    *on = true;
  }
}

/// The effect tables [capillary], [lubrication], [van_der_waals], [coulomb], [adhesion]: each is
/// refused unless its effect is enabled (so a typo never passes silently), and read (with its
/// defaults) when it is. Needs the species (coulomb.cutoff is checked against the largest radius).
void validateCohesion(Scene& s, const toml::table& root, const Reader& top) {
  CohesionSpec& c = s.cohesion;
  const bool ning = adhesiveNormal(s);
  auto table = [&](const char* name, bool enabled, const Keys& keys) {
    const toml::table* t = subTable(top, root, name, false, "");
    if (t && !enabled) {
      const std::string n(name);
      if (n == "adhesion")
        top.fail(n, "[adhesion] given but model.normal is not \"thornton_ning\"; the contact "
                    "damping of [adhesion] belongs to the adhesive normal model only");
      top.fail(n, "[" + n + "] given but model.cohesion does not enable '" + n + "'; add \"" + n +
                      "\" to model.cohesion or remove the table");
    }
    Reader r(s.source, t, name);
    r.onlyKeys(keys);
    return r;
  };
  {
    Reader r = table("capillary", c.capillary, kCapillaryKeys);
    if (c.capillary) {
      c.surface_tension = r.real("surface_tension", kPositive, "N/m");
      c.bridge_volume_fraction = r.real("bridge_volume_fraction", interval(0, true, 0.1, false),
                                        "(bridge volume / volume of the larger particle)",
                                        c.bridge_volume_fraction);
      c.table_points = static_cast<int>(r.integer("table_points", 8, 4096, c.table_points));
      c.liquid_conserved = r.choice("liquid", {"fixed", "conserved"}, 0) == 1;
      if (c.liquid_conserved) {
        c.film_volume_fraction = r.real("film_volume_fraction", interval(0, false, 0.5, false),
                                        "(initial film volume / particle volume, wet species)",
                                        c.film_volume_fraction);
        c.volume_levels = static_cast<int>(r.integer("volume_levels", 2, 256, c.volume_levels));
        c.min_bridge_fraction = r.real("min_bridge_fraction", interval(0, true, 1, true),
                                       "(smallest bridge volume / the bridge_volume_fraction volume)",
                                       c.min_bridge_fraction);
      } else {
        for (const char* k : {"film_volume_fraction", "volume_levels", "min_bridge_fraction"})
          if (r.has(k))
            r.reject(k, "belongs to conserved liquid; set capillary.liquid = \"conserved\" or remove it");
      }
    }
  }
  {
    Reader r = table("lubrication", c.lubrication, kLubricationKeys);
    if (c.lubrication) {
      c.viscosity = r.real("viscosity", kPositive, "Pa s");
      c.lub_min_gap = r.real("min_gap", interval(0, true, 0.1, false), "(gap / R*)", c.lub_min_gap);
      c.lub_max_gap = r.real("max_gap", interval(0, true, 1, false), "(gap / R*)", c.lub_max_gap);
      if (c.lub_max_gap <= c.lub_min_gap)
        r.reject(r.has("max_gap") ? "max_gap" : "min_gap",
                 "lubrication.max_gap must exceed lubrication.min_gap (max_gap = " +
                     shortestDouble(c.lub_max_gap) + ", min_gap = " + shortestDouble(c.lub_min_gap) + ")");
    }
  }
  {
    Reader r = table("van_der_waals", c.van_der_waals, kVdwKeys);
    if (c.van_der_waals) {
      c.vdw_min_separation = r.real("min_separation", kPositive, "m", c.vdw_min_separation);
      c.vdw_cutoff = r.real("cutoff", kNonNegative, "m (0 = automatic)", c.vdw_cutoff);
      if (c.vdw_cutoff > 0 && c.vdw_cutoff <= c.vdw_min_separation)
        r.reject("cutoff", "must be 0 (automatic) or exceed van_der_waals.min_separation = " +
                               shortestDouble(c.vdw_min_separation) + " m");
    }
  }
  {
    Reader r = table("coulomb", c.coulomb, kCoulombKeys);
    if (c.coulomb) {
      c.relative_permittivity = r.real("relative_permittivity",
                                       interval(1, false, std::numeric_limits<double>::infinity(), true),
                                       "", c.relative_permittivity);
      c.coulomb_cutoff = r.real("cutoff", kPositive, "m (centre distance)");
      double rmax = 0;
      for (const auto& sp : s.species) rmax = std::max(rmax, sp.radius);
      if (c.coulomb_cutoff <= 2 * rmax)
        r.reject("cutoff", "must exceed 2 x the largest radius = " + shortestDouble(2 * rmax) +
                               " m (the centre distance of two touching particles)");
    }
  }
  {
    Reader r = table("adhesion", ning, kAdhesionKeys);
    if (ning) c.adhesion_damping = r.real("damping", kNonNegative, "", c.adhesion_damping);
  }
}

/// [initial]: read the data file (its path is already absolute, see resolveDataPath). Errors
/// in the file keep its own "<data file>:<line>: ..." and are prefixed with the scene key.
void readInitial(Scene& s, const toml::table& root, const Reader& top) {
  const toml::table* t = subTable(top, root, "initial", false, "");
  if (!t) return;
  if (s.kind == SceneKind::Impact)
    top.fail("initial", "table [initial] is not allowed when kind = \"impact\" (impacts place their own "
                        "one or two spheres); allowed with kind = \"tumbler\" or \"box\"");
  if (s.kind == SceneKind::Probe)
    top.fail("initial", "table [initial] is not allowed when kind = \"probe\" (the probe places its own two "
                        "bodies, see [probe]); allowed with kind = \"tumbler\" or \"box\"");
  Reader r(s.source, t, "initial");
  if (s.kind == SceneKind::ShearCell) {
    const std::string why = "kind = \"shear_cell\" fills its own bed (shear_cell.bed_height, shear_cell.initial); "
                            "a LAMMPS data file is not supported for the shear cell: remove [initial]";
    if (r.has("lammps_data")) r.reject("lammps_data", why);
    top.fail("initial", "table [initial] is not allowed when kind = \"shear_cell\" (" + why + ")");
  }
  r.onlyKeys(kInitialKeys);
  s.initial.lammps_data = r.string("lammps_data");
  s.initial.relax_overlaps = r.boolean("relax_overlaps", false);
  // The target must lie below the runtime guard's overlap limit (SimulationParams::max_overlap_fraction
  // = 0.3), else a relaxed state could still be refused.
  s.initial.relax_target = r.real("relax_target", interval(0, true, 0.3, true), "(overlap / smaller radius)",
                                  s.initial.relax_target);
  s.initial.relax_max_iterations =
      static_cast<int>(r.integer("relax_max_iterations", 1, 1000000, s.initial.relax_max_iterations));
  try {
    s.data = std::make_shared<const LammpsData>(readLammpsData(s.initial.lammps_data));
  } catch (const SceneError& e) {
    r.fail("lammps_data", std::string("LAMMPS data file refused: ") + e.what());
  }
}

/// Atom type t is species t-1; the species' radius and density become the largest radius and
/// the mean density of its atoms (used for cell sizes, geometry checks and cohesion tables; the
/// atoms keep their own). A species without atoms keeps its keys, or takes the file's largest
/// radius and mean density when they are absent.
void applyData(Scene& s, const Reader& top) {
  const LammpsData& d = *s.data;
  const std::size_t ns = s.species.size();
  Reader ini(s.source, top.find("initial")->as_table(), "initial");
  std::vector<double> rmax(ns, 0.0), rho_sum(ns, 0.0);
  std::vector<std::size_t> count(ns, 0);
  double rmax_all = 0, rho_all = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (std::size_t(d.type[i]) > ns)
      ini.reject("lammps_data", "atom id " + std::to_string(d.id[i]) + " in " + d.source + " has type " +
                                    std::to_string(d.type[i]) + " but the scene has " + std::to_string(ns) +
                                    " [[species]] (atom type t is species t-1: types 1-" + std::to_string(ns) +
                                    " are allowed)");
    const std::size_t k = std::size_t(d.type[i] - 1);
    rmax[k] = std::max(rmax[k], d.radius[i]);
    rho_sum[k] += d.density[i];
    ++count[k];
    rmax_all = std::max(rmax_all, d.radius[i]);
    rho_all += d.density[i];
  }
  rho_all /= double(d.size());
  for (std::size_t k = 0; k < ns; ++k) {
    SpeciesSpec& sp = s.species[k];
    if (count[k] > 0) {
      sp.radius = rmax[k];
      sp.density = rho_sum[k] / double(count[k]);
    } else {
      if (!(sp.radius > 0)) sp.radius = rmax_all;
      if (!(sp.density > 0)) sp.density = rho_all;
    }
  }
}

/// [box] (kind = "box").
void validateBox(Scene& s, const toml::table* t) {
  Reader r(s.source, t, "box");
  r.onlyKeys(kBoxKeys);
  BoxSpec& b = s.box;
  const std::string want = "an array of 3 booleans [x, y, z] (true = periodic axis; false = plane walls at lo and hi)";
  const toml::node* p = r.find("periodic");
  if (!p) r.missing("periodic", want);
  const toml::array* a = p->as_array();
  if (!a || a->size() != 3) r.reject("periodic", "must be " + want);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto* e = (*a)[k].as_boolean();
    if (!e) r.reject("periodic", "must be " + want);
    b.periodic[k] = e->get();
  }
  b.steps = r.integer("steps", 1, 1000000000000LL);
  b.lo = r.vec3("lo", "m (default: the data file's xlo ylo zlo)", s.data->lo);
  b.hi = r.vec3("hi", "m (default: the data file's xhi yhi zhi)", s.data->hi);
  for (int k = 0; k < 3; ++k)
    if (!(b.hi[k] > b.lo[k]))
      r.reject(r.has("hi") ? "hi" : "lo", std::string("box.hi must exceed box.lo along every axis; along ") +
                                              char('x' + k) + ": lo = " + shortestDouble(b.lo[k]) +
                                              ", hi = " + shortestDouble(b.hi[k]));
}

Scene validate(const toml::table& root, const std::string& source) {
  Scene s;
  s.source = source;
  Reader top(s.source, &root, "");
  if (root.empty())
    top.missing("kind", "\"tumbler\", \"impact\", \"box\", \"shear_cell\" or \"probe\" (the file is empty)");
  top.onlyKeys(kTopKeys);
  const Keys kind_names = {"impact", "tumbler", "box", "shear_cell", "probe"};  // order = kinds
  const SceneKind kinds[] = {SceneKind::Impact, SceneKind::Tumbler, SceneKind::Box, SceneKind::ShearCell,
                             SceneKind::Probe};
  const std::size_t kind_index = top.choice("kind", kind_names);
  s.kind = kinds[kind_index];
  const bool tumbler = s.kind == SceneKind::Tumbler;
  const bool box = s.kind == SceneKind::Box;
  const bool shear = s.kind == SceneKind::ShearCell;
  const bool probe = s.kind == SceneKind::Probe;
  const std::string& kind_name = kind_names[kind_index];
  const toml::table* tu = subTable(top, root, "tumbler", false, "");
  const toml::table* im = subTable(top, root, "impact", false, "");
  const toml::table* bx = subTable(top, root, "box", false, "");
  const toml::table* sc = subTable(top, root, "shear_cell", false, "");
  const toml::table* pr = subTable(top, root, "probe", false, "");
  if (!(s.kind == SceneKind::Impact) && im)
    top.fail("impact", "table [impact] is not allowed when kind = \"" + kind_name + "\"");
  if (!tumbler && tu) top.fail("tumbler", "table [tumbler] is not allowed when kind = \"" + kind_name + "\"");
  if (!box && bx) top.fail("box", "table [box] is not allowed when kind = \"" + kind_name + "\"");
  if (!shear && sc)
    top.fail("shear_cell", "table [shear_cell] is not allowed when kind = \"" + kind_name + "\"");
  if (!probe && pr) top.fail("probe", "table [probe] is not allowed when kind = \"" + kind_name + "\"");

  const toml::table* model = subTable(top, root, "model", true, " with keys normal, tangential");
  Reader m(s.source, model, "model");
  m.onlyKeys(kModelKeys, "; " + availableEffects());
  s.normal = kNormalModels[size_t(m.choice("normal", kNormalModels))];
  s.tangential = kTangentialModels[size_t(m.choice("tangential", kTangentialModels))];
  if (const std::string why = refusal(s.normal, s.tangential, {}); !why.empty()) m.reject("tangential", why);
  readCohesionList(s.cohesion, m);
  s.rolling = kRollingModels[size_t(m.choice("rolling", kRollingModels, size_t(0)))];
  if (const std::string why = refusal(s.normal, s.tangential, namedEffects(s.cohesion)); !why.empty())
    m.reject("cohesion", why);

  const toml::table* run = subTable(top, root, "run", false, "");
  Reader r(s.source, run, "run");
  r.onlyKeys(kRunKeys);
  RunSpec& rs = s.run;
  rs.dt_fraction = r.real("dt_fraction", interval(0, true, 1, false), "", rs.dt_fraction);
  rs.dt = r.real("dt", kPositive, "s (an absolute time step; overrides run.dt_fraction)", 0.0);
  if (tumbler && r.has("duration"))
    r.reject("duration", "kind = \"tumbler\" runs for tumbler.revolutions; remove run.duration");
  if (box && r.has("duration"))
    r.reject("duration", "kind = \"box\" runs for box.steps; remove run.duration");
  if (shear && !r.has("duration"))
    r.missing("duration", "a number > 0 s when kind = \"shear_cell\" (the shearing time after "
                          "shear_cell.settle_time)");
  if (probe && r.has("duration"))
    r.reject("duration", "kind = \"probe\" runs for the length of its path ([probe]); remove run.duration");
  if (!tumbler && !box && !probe) rs.duration = r.real("duration", kPositive, "s");
  rs.snapshot_interval = r.real("snapshot_interval", kNonNegative, "s", 0.0);
  rs.series_interval = r.real("series_interval", kNonNegative, "s", 0.0);
  rs.skin = r.real("skin", interval(0, true, 1, false), "(fraction of the smallest diameter)", rs.skin);
  rs.reorder_every = static_cast<int>(r.integer("reorder_every", 0, 1000000, rs.reorder_every));
  rs.seed = static_cast<unsigned long long>(
      r.integer("seed", 0, std::numeric_limits<long long>::max(), 1));
  rs.gravity = r.vec3("gravity", "m/s^2", rs.gravity);
  rs.png_each_snapshot = r.boolean("png_each_snapshot", false);
  rs.checkpoint_interval = r.real("checkpoint_interval", kNonNegative, "s", 0.0);
  rs.checkpoint_wall_interval = r.real("checkpoint_wall_interval", kNonNegative, "s (wall clock)", 0.0);

  readInitial(s, root, top);
  if (box && !s.data)
    top.missing("initial", "a table [initial] with lammps_data = \"FILE.data\" when kind = \"box\" "
                           "(the particles come from a LAMMPS data file)");
  validateSpecies(s, root, top);
  if (s.data) applyData(s, top);
  validateCohesion(s, root, top);

  if (box) {
    if (!bx) top.missing("box", "a table [box] (periodic, steps) when kind = \"box\"");
    validateBox(s, bx);
  } else if (tumbler) {
    if (!tu) top.missing("tumbler", "a table [tumbler] when kind = \"tumbler\"");
    validateTumbler(s, tu, top);
  } else if (shear) {
    if (!sc) top.missing("shear_cell", "a table [shear_cell] when kind = \"shear_cell\"");
    validateShearCell(s, sc, top, r);
  } else if (probe) {
    if (!pr) top.missing("probe", "a table [probe] when kind = \"probe\"");
    validateProbe(s, pr, r);
  } else {
    if (!im) top.missing("impact", "a table [impact] when kind = \"impact\"");
    validateImpact(s, im);
    if (!r.has("max_impact_speed")) rs.max_impact_speed = s.impact.speed;
  }
  if (s.data && !r.has("max_impact_speed")) {
    // Two atoms of the file meeting head-on at its largest speed (at least 1 m/s).
    double vmax = 0;
    for (std::size_t i = 0; i < s.data->size(); ++i)
      vmax = std::max(vmax, std::sqrt(s.data->v[3 * i] * s.data->v[3 * i] + s.data->v[3 * i + 1] * s.data->v[3 * i + 1] +
                                      s.data->v[3 * i + 2] * s.data->v[3 * i + 2]));
    rs.max_impact_speed = std::max(1.0, 2 * vmax);
  }
  rs.max_impact_speed = r.real("max_impact_speed", kPositive, "m/s", rs.max_impact_speed);
  if (s.kind == SceneKind::Impact && rs.max_impact_speed < s.impact.speed)
    r.reject("max_impact_speed", "must be >= impact.speed = " + shortestDouble(s.impact.speed) + " m/s");

  // Walls: the drum (tumbler), the plane (impact on a plane) and the shear cell's floor, lid,
  // beads and side walls need a material.
  const bool box_walls = box && !(s.box.periodic[0] && s.box.periodic[1] && s.box.periodic[2]);
  const bool need_wall =
      tumbler || shear || box_walls || (s.kind == SceneKind::Impact && s.impact.target == "plane") ||
      (probe && s.probe.partner == "plane");
  const toml::table* wall = subTable(top, root, "wall", need_wall,
                                     tumbler ? " (the drum wall)"
                                     : shear ? " (the shear cell's floor, lid, their beads and the side walls)"
                                     : box   ? " (the box walls of the non-periodic axes)"
                                     : probe ? " (the probe's partner plane)"
                                             : " (the target plane)");
  if (wall) {
    Reader w(s.source, wall, "wall");
    w.onlyKeys(kWallKeys);
    s.wall.youngs_modulus = w.real("youngs_modulus", kPositive, "Pa");
    s.wall.poisson_ratio = w.real("poisson_ratio", interval(0, false, 0.5, true), "");
    s.wall.friction = w.real("friction", kNonNegative, "");
    s.wall.yield_stress = w.real("yield_stress", kNonNegative, "Pa (0 = the wall never yields)", 0.0);
    readCohesionMaterial(s, w, s.wall.wet, s.wall.contact_angle_deg, s.wall.surface_energy,
                         s.wall.hamaker);
    readRollingMaterial(s, w, s.wall.rolling_friction, s.wall.rolling_damping);
  }
  validatePairs(s, root, top);  // [[pair]]: src/scene/pair_keys.cpp
  return s;
}

/// initial.lammps_data relative to the scene file's directory becomes absolute in the document,
/// so the stored text (outputs, checkpoints, --resume) finds the same file from anywhere.
void resolveDataPath(toml::table& root, const std::string& source) {
  toml::node* ini = root.get("initial");
  if (!ini || !ini->is_table()) return;
  toml::node* n = ini->as_table()->get("lammps_data");
  if (!n || !n->is_string() || n->as_string()->get().empty()) return;
  std::filesystem::path p(n->as_string()->get());
  if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(p, ec);
  if (!ec) p = abs;
  ini->as_table()->insert_or_assign("lammps_data", p.lexically_normal().string());
}

}  // namespace

Scene parseScene(const std::string& toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides) {
  const std::string& file = source_name;
  if (toml_text.size() > kMaxSceneBytes)
    throw SceneError(file + ": file is " + std::to_string(toml_text.size()) +
                     " bytes; scene files are limited to 1 MiB (1048576 bytes)");
  if (auto pos = badUtf8(toml_text))
    throw SceneError(file + ":" + std::to_string(pos->first) + ":" + std::to_string(pos->second) +
                     ": not a text file: the bytes are not valid UTF-8 (or contain NUL); a scene "
                     "is a UTF-8 TOML text file");
  toml::table root;
  try {
    root = toml::parse(std::string_view(toml_text), std::string_view(file));
  } catch (const toml::parse_error& e) {
    std::string msg(e.description());
    if (msg.find("redefine") != std::string::npos)
      msg += " (duplicate key or table: each key and [table] may be defined only once)";
    throw SceneError(file + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": TOML parse error: " + msg);
  }
  for (const auto& ov : overrides) applyOverride(root, ov, file);
  resolveDataPath(root, source_name);
  Scene s = validate(root, source_name);
  std::ostringstream os;
  os << toml::toml_formatter(root);
  s.text = os.str();
  return s;
}

Scene loadScene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(path + ": cannot open scene file (missing or not a regular file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw SceneError(path + ": cannot read scene file: " + ec.message());
  if (size > kMaxSceneBytes)
    throw SceneError(path + ": file is " + std::to_string(size) +
                     " bytes; scene files are limited to 1 MiB (1048576 bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseScene(text, path, overrides);
}

}  // namespace dem

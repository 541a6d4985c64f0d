// [[pair]]: per-pair material overrides for two species or a species and the wall (issue 13). Each
// table names its two bodies (`species = ["a", "b"]`, order free; "wall" for the wall) and any of
// the override keys; each replaces the combining rule of the two bodies for that pair only
// (src/setup_scene.cpp materialTable, src/model_factory.hpp). Keys and rules in
// docs/scene-format.md; the stored form is dem::PairSpec (src/scene.hpp).
#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "model/model_space.hpp"
#include "scene.hpp"
#include "scene/reader.hpp"
#include "scene/validate.hpp"

namespace dem::scene_detail {

const Keys kPairKeys = {"species",        "friction", "yield_stress",    "surface_energy",
                        "hamaker",        "rolling_friction", "rolling_damping"};

namespace {

constexpr const char* kWallName = "wall";

std::string bodyName(const Scene& s, int k) {
  return k == int(s.species.size()) ? std::string(kWallName) : s.species[std::size_t(k)].name;
}

/// pair.<k>.species: the two bodies as indices a <= b (species.size() = the wall).
std::pair<int, int> readBodies(const Scene& s, const Reader& r) {
  const int ns = int(s.species.size());
  Keys names;
  for (const auto& sp : s.species) names.push_back(sp.name);
  const std::string want =
      "an array of two names [\"a\", \"b\"] (order free): two species (the same one twice for its own pairs) or a "
      "species and \"wall\"; the species are " + quotedList(names);
  const toml::node* n = r.find("species");
  if (!n) r.missing("species", want);
  const toml::array* arr = n->as_array();
  if (!arr) r.reject("species", "must be " + want + ", got " + typeName(*n));
  if (arr->size() != 2)
    r.reject("species", "must be " + want + "; " + std::to_string(arr->size()) + " element(s) given");
  int idx[2] = {0, 0};
  for (std::size_t k = 0; k < 2; ++k) {
    const auto* str = (*arr)[k].as_string();
    if (!str) r.reject("species", "must be " + want + "; element " + std::to_string(k) + " is " + typeName((*arr)[k]));
    const std::string name = str->get();
    const auto it = std::find(names.begin(), names.end(), name);
    if (name == kWallName) {
      if (it != names.end())
        r.reject("species", "\"wall\" is ambiguous here: a [[species]] is named \"wall\"; rename that species to "
                            "refer to it, \"wall\" names the wall");
      idx[k] = ns;
    } else if (it == names.end()) {
      r.reject("species", "\"" + name + "\" is not a species name; must be " + want);
    } else {
      idx[k] = int(it - names.begin());
    }
  }
  if (idx[0] == ns && idx[1] == ns)
    r.reject("species", "[\"wall\", \"wall\"] is not a pair (walls never touch each other); must be " + want);
  return {std::min(idx[0], idx[1]), std::max(idx[0], idx[1])};
}

}  // namespace

void validatePairs(Scene& s, const toml::table& root, const Reader& top) {
  const toml::node* n = root.get("pair");
  if (!n) return;
  const toml::array* arr = n->as_array();
  if (!arr)
    top.reject("pair", std::string("must be an array of tables [[pair]] (one per overridden pair), got ") + typeName(*n));
  // The ranges are those of the same keys of [[species]]: > 0 where the effect needs a positive value.
  const bool plastic = plasticNormal(s), ning = adhesiveNormal(s), vdw = s.cohesion.van_der_waals;
  const Range unit_interval = interval(0, false, 1, false);
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string path = "pair." + std::to_string(i);
    const toml::table* t = (*arr)[i].as_table();
    if (!t) top.fail(path, std::string("must be a table ([[pair]]), got ") + typeName((*arr)[i]));
    Reader r(s.source, t, path);
    r.onlyKeys(kPairKeys);
    PairSpec p;
    std::tie(p.a, p.b) = readBodies(s, r);
    for (std::size_t j = 0; j < s.pairs.size(); ++j)
      if (s.pairs[j].a == p.a && s.pairs[j].b == p.b)
        r.reject("species", "the pair (\"" + bodyName(s, p.a) + "\", \"" + bodyName(s, p.b) +
                                "\") is already given by pair." + std::to_string(j) +
                                "; each pair may be given once (put its keys in one [[pair]] table)");
    auto opt = [&](const char* k, const Range& range, const std::string& unit) -> std::optional<double> {
      if (!r.has(k)) return std::nullopt;
      return r.real(k, range, unit);
    };
    p.friction = opt("friction", kNonNegative, "(sliding friction of the pair)");
    p.yield_stress = opt("yield_stress", plastic ? kPositive : kNonNegative, "Pa");
    p.surface_energy = opt("surface_energy", ning ? kPositive : kNonNegative, "J/m^2");
    p.hamaker = opt("hamaker", vdw ? kPositive : kNonNegative, "J");
    p.rolling_friction = opt("rolling_friction", unit_interval, "(the rolling friction coefficient mu_r)");
    p.rolling_damping = opt("rolling_damping", unit_interval, "(the epsd damping ratio)");
    if (!p.friction && !p.yield_stress && !p.surface_energy && !p.hamaker && !p.rolling_friction && !p.rolling_damping)
      top.fail(path, "no override key given: a [[pair]] table must set at least one of " +
                         join(Keys(kPairKeys.begin() + 1, kPairKeys.end())) + " (besides species)");
    s.pairs.push_back(p);
  }
}

}  // namespace dem::scene_detail

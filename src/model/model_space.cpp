#include "model/model_space.hpp"

#include <algorithm>

#include "dem/laws/registry.hpp"
#include "scene.hpp"

namespace dem {
namespace {

template <class L>
LawInfo infoOf() {
  LawInfo i;
  i.name = L::name;
  i.plastic = contract::Plastic<L>::value;
  i.adhesive = contract::Adhesive<L>::value;
  i.history = !std::is_empty_v<typename L::History>;
  i.range = HasRange<L>::value || contract::CohesionRange<L>::value;
  i.fast = HasFastNormal<L>::value || HasFastTangential<L>::value;
  if (const char* r = contract::RequiresNormal<L>::name) {
    i.requires_normal = r;
    i.requires_why = contract::RequiresNormal<L>::why;
  }
  if (const char* e = contract::ExcludesNormal<L>::name) {
    i.excludes_normal = e;
    i.excludes_why = contract::ExcludesNormal<L>::why;
  }
  return i;
}
template <class... L>
std::vector<LawInfo> infos(LawList<L...>) { return {infoOf<L>()...}; }
template <class... L>
std::vector<LawInfo> infos(CohesionList<L...>) { return {infoOf<L>()...}; }

std::string quoted(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "\"" : ", \"") + x + "\"";
  return s;
}

}  // namespace

const std::vector<LawInfo>& normalLaws() {
  static const std::vector<LawInfo> v = infos(NormalLaws{});
  return v;
}
const std::vector<LawInfo>& tangentialLaws() {
  static const std::vector<LawInfo> v = infos(TangentialLaws{});
  return v;
}
const std::vector<LawInfo>& cohesiveEffects() {
  static const std::vector<LawInfo> v = infos(CohesionLaws{});
  return v;
}

const std::vector<LawInfo>& rollingLaws() {
  static const std::vector<LawInfo> v = infos(RollingLaws{});
  return v;
}

const LawInfo* findLaw(const std::vector<LawInfo>& laws, const std::string& name) {
  for (const LawInfo& l : laws)
    if (l.name == name) return &l;
  return nullptr;
}

std::vector<std::string> lawNames(const std::vector<LawInfo>& laws) {
  std::vector<std::string> v;
  for (const LawInfo& l : laws) v.push_back(l.name);
  return v;
}

bool* cohesionFlag(CohesionSpec& c, const std::string& name) {
#if !defined(DEM_DRY_ONLY)
  if (name == CapillaryBridge::name) return &c.capillary;
  if (name == Lubrication::name) return &c.lubrication;
  if (name == VanDerWaals::name) return &c.van_der_waals;
  if (name == Coulomb::name) return &c.coulomb;
#else
  (void)c; (void)name;
#endif
  return nullptr;
}

std::vector<std::string> namedEffects(const CohesionSpec& c) {
  std::vector<std::string> v;
  CohesionSpec copy = c;
  for (const LawInfo& l : cohesiveEffects())
    if (bool* f = cohesionFlag(copy, l.name); f && *f) v.push_back(l.name);
  return v;
}

bool plasticNormal(const Scene& s) {
  const LawInfo* l = findLaw(normalLaws(), s.normal);
  return l && l->plastic;
}
bool adhesiveNormal(const Scene& s) {
  const LawInfo* l = findLaw(normalLaws(), s.normal);
  return l && l->adhesive;
}

std::string refusal(const std::string& normal, const std::string& tangential, const std::vector<std::string>& effects) {
  const LawInfo* n = findLaw(normalLaws(), normal);
  if (!n) return "model.normal = \"" + normal + "\" is not a normal law of this build; the normal laws are " + quoted(lawNames(normalLaws()));
  const LawInfo* t = findLaw(tangentialLaws(), tangential);
  if (!t)
    return "model.tangential = \"" + tangential + "\" is not a tangential law of this build; the tangential laws are " +
           quoted(lawNames(tangentialLaws()));
  if (!t->requires_normal.empty() && t->requires_normal != normal)
    return "model.tangential = \"" + tangential + "\" requires model.normal = \"" + t->requires_normal + "\": " +
           t->requires_why;
  for (const std::string& e : effects) {
    const LawInfo* c = findLaw(cohesiveEffects(), e);
    if (!c)
      return "model.cohesion: \"" + e + "\" is not a cohesive effect of this build; the effects are " +
             quoted(lawNames(cohesiveEffects()));
    if (c->excludes_normal == normal)
      return "model.cohesion: \"" + e + "\" cannot run with model.normal = \"" + normal + "\": " + c->excludes_why;
  }
  return "";
}

std::string modelSpaceText() {
  auto traits = [](const LawInfo& l) {
    std::string s;
    auto add = [&](bool on, const char* what) {
      if (on) s += std::string(s.empty() ? "" : ", ") + what;
    };
    add(l.plastic, "plastic: yield_stress");
    add(l.adhesive, "adhesive: surface_energy");
    add(l.history, "history");
    add(l.range, "acts beyond contact");
    add(l.fast, "vectorised");
    return s.empty() ? std::string() : "  (" + s + ")";
  };
  std::string s = "model space: one normal law x one tangential law it admits x any subset of the cohesive effects\n";
  s += "  model.normal:\n";
  for (const LawInfo& l : normalLaws()) s += "    \"" + l.name + "\"" + traits(l) + "\n";
  s += "  model.tangential:\n";
  for (const LawInfo& l : tangentialLaws())
    s += "    \"" + l.name + "\"" + traits(l) + (l.requires_normal.empty() ? "" : "  [only with normal \"" + l.requires_normal + "\"]") + "\n";
  s += "  model.cohesion = [any of]:\n";
  for (const LawInfo& l : cohesiveEffects())
    s += "    \"" + l.name + "\"" + traits(l) + (l.excludes_normal.empty() ? "" : "  [not with normal \"" + l.excludes_normal + "\"]") + "\n";
  s += "  model.rolling (one of, with any of the above):\n";
  for (const LawInfo& l : rollingLaws()) s += "    \"" + l.name + "\"" + traits(l) + "\n";
  long pairs = 0, runs = 0;
  const size_t ne = cohesiveEffects().size();
  for (const LawInfo& n : normalLaws())
    for (const LawInfo& t : tangentialLaws()) {
      if (!t.requires_normal.empty() && t.requires_normal != n.name) continue;
      ++pairs;
      for (unsigned m = 0; m < (1u << ne); ++m) {
        std::vector<std::string> e;
        for (size_t k = 0; k < ne; ++k)
          if (m & (1u << k)) e.push_back(cohesiveEffects()[k].name);
        if (refusal(n.name, t.name, e).empty()) ++runs;
      }
    }
  s += "  " + std::to_string(pairs) + " compiled (normal, tangential) pairs; " + std::to_string(runs) +
       " combinations of the cohesive effects run, each with any rolling law (effects and rolling are runtime "
       "choices, not compiled per combination)\n";
  return s;
}

}  // namespace dem

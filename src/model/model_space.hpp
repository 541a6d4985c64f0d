// The model space on the host side: the registry's laws (include/dem/laws/registry.hpp) as names
// and traits for scene validation, refusals and `dem info`, without pulling the laws' device code
// into every scene-parsing file.
#pragma once
#include <string>
#include <vector>

namespace dem {

struct CohesionSpec;
struct Scene;

struct LawInfo {
  std::string name;             ///< the scene key (the law's own `name`)
  bool plastic = false;         ///< needs yield_stress
  bool adhesive = false;        ///< needs surface_energy
  bool history = false;         ///< keeps a per-contact history
  bool fast = false;            ///< has a branch-free form (the vectorised pair pass)
  bool range = false;           ///< acts beyond contact
  std::string requires_normal;  ///< tangential: the only normal law it admits ("" = any)
  std::string requires_why;
  std::string excludes_normal;  ///< cohesive effect: a normal law it cannot run with ("" = none)
  std::string excludes_why;
};

const std::vector<LawInfo>& normalLaws();
const std::vector<LawInfo>& tangentialLaws();
const std::vector<LawInfo>& cohesiveEffects();
const std::vector<LawInfo>& rollingLaws();
/// The law called `name` in `laws`, or null.
const LawInfo* findLaw(const std::vector<LawInfo>& laws, const std::string& name);
std::vector<std::string> lawNames(const std::vector<LawInfo>& laws);

/// The flag of CohesionSpec that names effect `name` (null for an unknown name).
bool* cohesionFlag(CohesionSpec& c, const std::string& name);
/// The effects a CohesionSpec names, in the registry's order.
std::vector<std::string> namedEffects(const CohesionSpec& c);

/// Traits of the scene's normal law: it needs yield_stress / surface_energy (JKR adhesion).
bool plasticNormal(const Scene& s);
bool adhesiveNormal(const Scene& s);

/// Why (normal, tangential, effects) cannot run, as a sentence naming the laws; "" when it runs.
std::string refusal(const std::string& normal, const std::string& tangential, const std::vector<std::string>& effects);

/// The model space for `dem info`: the laws of each kind with their traits, the rules, and the
/// count of combinations that run.
std::string modelSpaceText();

}  // namespace dem

// Scene -> law instances. Dry laws carry no parameters (they read the pair material); the
// adhesive and cohesive laws are built here from the scene's per-species and per-effect keys,
// once, on the host. One overload per law; Model instances are assembled from them.
#pragma once
#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "cohesion/adhesion.hpp"
#include "cohesion/bridge_table.hpp"
#include "dem/cohesion_set.hpp"
#include "dem/rolling_set.hpp"
#include "dem/laws/capillary.hpp"
#include "dem/laws/coulomb.hpp"
#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/lubrication.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/thornton.hpp"
#include "dem/laws/thornton_ning.hpp"
#include "dem/laws/van_der_waals.hpp"
#include "dem/materials.hpp"
#include "dem/model.hpp"
#include "model/model_space.hpp"
#include "scene.hpp"

namespace dem {

template <class L> struct LawTag {};

inline std::vector<BodyMaterial> speciesBodies(const Scene& s) {
  std::vector<BodyMaterial> b;
  for (const auto& sp : s.species) b.push_back({sp.youngs_modulus, sp.poisson_ratio, sp.friction, sp.yield_stress});
  return b;
}
inline BodyMaterial wallBody(const Scene& s) {
  return {s.wall.youngs_modulus, s.wall.poisson_ratio, s.wall.friction, s.wall.yield_stress};
}
template <class F>
std::vector<double> perSpecies(const Scene& s, F f) {
  std::vector<double> v;
  for (const auto& sp : s.species) v.push_back(f(sp));
  return v;
}

/// The [[pair]] overrides of one key (e.g. &PairSpec::hamaker) written into a law's per-pair table
/// t[i][j] (index n_species = the wall), in both orders; the other pairs keep the combining rule.
template <int N>
void overridePairs(const Scene& s, real (&t)[N][N], std::optional<double> PairSpec::*key) {
  for (const PairSpec& p : s.pairs)
    if (const std::optional<double>& v = p.*key; v && p.a < N && p.b < N) t[p.a][p.b] = t[p.b][p.a] = real(*v);
}

template <class L>
L buildLaw(const Scene&, LawTag<L>) { return L{}; }  // dry laws: no parameters

inline ThorntonNingNormal buildLaw(const Scene& s, LawTag<ThorntonNingNormal>) {
  ThorntonNingNormal law =
      makeThorntonNing(speciesBodies(s), wallBody(s), perSpecies(s, [](const SpeciesSpec& p) { return p.surface_energy; }),
                       s.wall.surface_energy, s.cohesion.adhesion_damping);
  overridePairs(s, law.gamma, &PairSpec::surface_energy);
  return law;
}
inline ThorntonYinTangential buildLaw(const Scene& s, LawTag<ThorntonYinTangential>) {
  ThorntonYinTangential law =
      makeThorntonYin(perSpecies(s, [](const SpeciesSpec& p) { return p.surface_energy; }), s.wall.surface_energy);
  overridePairs(s, law.gamma, &PairSpec::surface_energy);  // the same Gamma as the normal law
  return law;
}
inline VanDerWaals buildLaw(const Scene& s, LawTag<VanDerWaals>) {
  double rmin = 1e300;
  for (const auto& sp : s.species) rmin = std::min(rmin, sp.radius);
  const double cutoff = s.cohesion.vdw_cutoff > 0 ? s.cohesion.vdw_cutoff : 0.1 * rmin;
  VanDerWaals law = makeVanDerWaals(perSpecies(s, [](const SpeciesSpec& p) { return p.hamaker; }), s.wall.hamaker,
                                    s.cohesion.vdw_min_separation, cutoff);
  overridePairs(s, law.hamaker, &PairSpec::hamaker);
  return law;
}
inline Coulomb buildLaw(const Scene& s, LawTag<Coulomb>) {
  return makeCoulomb(perSpecies(s, [](const SpeciesSpec& p) { return p.charge; }), s.cohesion.relative_permittivity,
                     s.cohesion.coulomb_cutoff);
}
inline CapillaryBridge buildLaw(const Scene& s, LawTag<CapillaryBridge>) {
  cohesion::CapillaryParams p;
  for (const auto& sp : s.species) {
    p.radius.push_back(sp.radius);
    p.theta.push_back(sp.contact_angle_deg * M_PI / 180.0);
    p.wet.push_back(sp.wet ? 1 : 0);
  }
  p.gamma = s.cohesion.surface_tension;
  p.volume_fraction = s.cohesion.bridge_volume_fraction;
  p.wall_wet = s.wall.wet;
  p.wall_theta = s.wall.contact_angle_deg * M_PI / 180.0;
  p.n_nodes = s.cohesion.table_points;
  if (s.cohesion.liquid_conserved) {
    p.volume_levels = s.cohesion.volume_levels;
    p.min_bridge_fraction = s.cohesion.min_bridge_fraction;
  }
  return cohesion::buildCapillaryBridge(p);
}
inline Lubrication buildLaw(const Scene& s, LawTag<Lubrication>) {
  Lubrication l;
  l.mu = real(s.cohesion.viscosity);
  l.s_min_rel = real(s.cohesion.lub_min_gap);
  l.s_max_rel = real(s.cohesion.lub_max_gap);
  l.n_species = int(s.species.size());
  for (size_t k = 0; k < s.species.size(); ++k)
    if (s.species[k].wet) l.wet_mask |= 1u << k;
  if (s.wall.wet) l.wet_mask |= 1u << s.species.size();
  return l;
}

/// The cohesive effects a scene names, built from its tables (include/dem/cohesion_set.hpp).
inline CohesionSet buildCohesion(const Scene& s) {
  CohesionSet c;
  CohesionSpec spec = s.cohesion;
  applyToEffects(c.parts, [&](auto& law) {
    using L = std::decay_t<decltype(law)>;
    if (const bool* on = cohesionFlag(spec, L::name); on && *on) c.enable(buildLaw(s, LawTag<L>{}));
  });
  return c;
}

/// The rolling law a scene names (model.rolling), from the species' and the wall's coefficients.
inline RollingSet buildRolling(const Scene& s) {
  RollingSet r;
  const auto mu = perSpecies(s, [](const SpeciesSpec& p) { return p.rolling_friction; });
  const auto eta = perSpecies(s, [](const SpeciesSpec& p) { return p.rolling_damping; });
  if (s.rolling == ConstantTorqueRolling::name) {
    r.kind = RollingSet::Constant;
    r.constant = makeConstantTorqueRolling(mu, s.wall.rolling_friction);
    overridePairs(s, r.constant.mu_r, &PairSpec::rolling_friction);
  } else if (s.rolling == EpsdRolling::name) {
    r.kind = RollingSet::Epsd;
    r.epsd = makeEpsdRolling(mu, s.wall.rolling_friction, eta, s.wall.rolling_damping);
    overridePairs(s, r.epsd.mu_r, &PairSpec::rolling_friction);
    overridePairs(s, r.epsd.eta_r, &PairSpec::rolling_damping);
  } else if (s.rolling != NoRolling::name) {
    throw std::logic_error("model.rolling = \"" + s.rolling + "\" has no builder (src/model_factory.hpp)");
  }
  return r;
}

/// The Model instance for a scene: its normal and tangential laws (the engine's dispatch) and, for
/// a compile-time composition Model<N, T, Effects...> (tests), its effects from the scene's tables.
template <class M>
M buildModel(const Scene& s) {
  M m;
  m.normal = buildLaw(s, LawTag<typename M::normal_law>{});
  m.tangential = buildLaw(s, LawTag<typename M::tangential_law>{});
  applyToEffects(m.cohesion, [&](auto& law) { law = buildLaw(s, LawTag<std::decay_t<decltype(law)>>{}); });
  return m;
}

}  // namespace dem

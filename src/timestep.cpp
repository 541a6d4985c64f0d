#include "timestep.hpp"

#include "io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace dem {

double rayleighStep(const SpeciesSpec& s) {
  const double G = s.youngs_modulus / (2 * (1 + s.poisson_ratio));
  return M_PI * s.radius * std::sqrt(s.density / G) / (0.1631 * s.poisson_ratio + 0.8766);
}

namespace {
/// Hertz collision time t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5} (Johnson 1985, ch. 11).
double hertzCollisionTime(double m_star, double R_star, double E_star, double v) {
  return 2.868 * std::pow(m_star * m_star / (R_star * E_star * E_star * v), 0.2);
}
double mass(const SpeciesSpec& s) { return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3) * s.density; }
double estar(double E1, double n1, double E2, double n2) {
  return 1.0 / ((1 - n1 * n1) / E1 + (1 - n2 * n2) / E2);
}

/// The species as the checks see them. Without a data file: the scene's. With one: each species
/// that has atoms, with the smallest radius and the smallest density among them (both shorten
/// the Rayleigh step and the collision time); species without atoms are left out.
std::vector<SpeciesSpec> checkedSpecies(const Scene& scene) {
  if (!scene.data) return scene.species;
  const LammpsData& d = *scene.data;
  const std::size_t ns = scene.species.size();
  std::vector<double> rmin(ns, std::numeric_limits<double>::infinity()), rho(ns, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::size_t k = std::size_t(d.type[i] - 1);
    if (k >= ns) continue;  // refused by the scene parser already
    rmin[k] = std::min(rmin[k], d.radius[i]);
    rho[k] = std::min(rho[k], d.density[i]);
  }
  std::vector<SpeciesSpec> out;
  for (std::size_t k = 0; k < ns; ++k) {
    if (!std::isfinite(rmin[k])) continue;
    SpeciesSpec sp = scene.species[k];
    sp.radius = rmin[k];
    sp.density = rho[k];
    out.push_back(sp);
  }
  return out.empty() ? scene.species : out;
}
}  // namespace

TimeStepReport chooseTimeStep(const Scene& scene) {
  TimeStepReport r;
  const std::vector<SpeciesSpec> sp = checkedSpecies(scene);
  r.rayleigh = std::numeric_limits<double>::infinity();
  for (const auto& s : sp) r.rayleigh = std::min(r.rayleigh, rayleighStep(s));
  const bool absolute = scene.run.dt > 0;
  r.dt = absolute ? scene.run.dt : scene.run.dt_fraction * r.rayleigh;
  r.fraction = r.dt / r.rayleigh;
  const double v = scene.run.max_impact_speed;
  r.min_collision = std::numeric_limits<double>::infinity();
  auto consider = [&](double tc, const std::string& what) {
    if (tc < r.min_collision) { r.min_collision = tc; r.limiting_pair = what; }
  };
  for (size_t a = 0; a < sp.size(); ++a) {
    for (size_t b = a; b < sp.size(); ++b) {
      const double ma = mass(sp[a]), mb = mass(sp[b]);
      consider(hertzCollisionTime(ma * mb / (ma + mb), sp[a].radius * sp[b].radius / (sp[a].radius + sp[b].radius),
                                  estar(sp[a].youngs_modulus, sp[a].poisson_ratio, sp[b].youngs_modulus, sp[b].poisson_ratio), v),
               "species '" + sp[a].name + "' with '" + sp[b].name + "'");
    }
    consider(hertzCollisionTime(mass(sp[a]), sp[a].radius,
                                estar(sp[a].youngs_modulus, sp[a].poisson_ratio, scene.wall.youngs_modulus, scene.wall.poisson_ratio), v),
             "species '" + sp[a].name + "' with the wall");
  }
  if (absolute && !(r.dt <= r.rayleigh)) {
    std::ostringstream os;
    os << scene.source << ": key 'run.dt': value " << scene.run.dt
       << " s is not allowed: it exceeds the Rayleigh step " << r.rayleigh
       << " s (eq. 4.3, smallest radius present); Safe: run.dt <= "
       << std::min(r.rayleigh, r.min_collision / kMinStepsPerCollision) << " s";
    throw SceneError(os.str());
  }
  if (!(r.dt > 0) || !std::isfinite(r.dt)) {  // dt_fraction in (0, 1] can still underflow dt to 0
    std::ostringstream os;
    os << scene.source << ": key 'run.dt_fraction': value " << scene.run.dt_fraction
       << " is not allowed: dt = dt_fraction x Rayleigh step (" << r.rayleigh << " s) = " << r.dt
       << " s is not a positive finite time step";
    throw SceneError(os.str());
  }
  r.steps_per_collision = r.min_collision / r.dt;
  if (!(r.steps_per_collision >= kMinStepsPerCollision) || !(scene.run.dt_fraction <= 1.0)) {
    const double safe_dt = r.min_collision / kMinStepsPerCollision;
    const double safe_frac = std::min(1.0, safe_dt / r.rayleigh);
    std::ostringstream os;
    if (absolute) {
      os << scene.source << ": key 'run.dt': value " << r.dt << " s is not allowed: it resolves the Hertz collision of "
         << r.limiting_pair << " at run.max_impact_speed = " << v << " m/s (t_c = " << r.min_collision
         << " s, smallest radius present) in only " << r.steps_per_collision << " steps; at least "
         << kMinStepsPerCollision << " are needed. Safe: run.dt <= " << safe_dt << " s";
      throw SceneError(os.str());
    }
    os << scene.source << ": key 'run.dt_fraction': value " << scene.run.dt_fraction
       << " is not allowed: dt = " << r.dt << " s resolves the Hertz collision of " << r.limiting_pair
       << " at run.max_impact_speed = " << v << " m/s (t_c = " << r.min_collision << " s) in only "
       << r.steps_per_collision << " steps; at least " << kMinStepsPerCollision
       << " are needed. Safe: run.dt_fraction <= " << safe_frac << " (dt <= " << safe_dt << " s)";
    throw SceneError(os.str());
  }
  return r;
}

}  // namespace dem

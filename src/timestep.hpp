// Time-step selection: the Rayleigh criterion (eq. 4.3) as a fraction the scene chooses, checked
// against the Hertz collision time of every species pair and species-wall pair at the scene's
// largest expected impact speed. An unsafe step is refused before the run with a message that
// says what would be safe.
#pragma once
#include <string>
#include <vector>

#include "scene.hpp"

namespace dem {

struct TimeStepReport {
  double dt = 0;               ///< chosen step [s]
  double fraction = 0;         ///< dt / rayleigh (= run.dt_fraction unless run.dt is given)
  double rayleigh = 0;         ///< smallest Rayleigh step over species [s]
  double min_collision = 0;    ///< shortest Hertz collision time at max_impact_speed [s]
  double steps_per_collision = 0;
  std::string limiting_pair;   ///< which pair gives min_collision
};

/// Minimum resolved steps per Hertz collision for a step to count as safe.
constexpr double kMinStepsPerCollision = 10.0;

/// Rayleigh step dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) for one species (eq. 4.3;
/// alpha = 0.1631 nu + 0.8766 is the Rayleigh-wave root, 0.9-0.95 as the source says).
double rayleighStep(const SpeciesSpec& s);

/// Choose (run.dt, else run.dt_fraction x Rayleigh) and check the step; throws SceneError naming
/// the safe value when unsafe. With a data file the checks use the smallest radius and density
/// of each species' atoms (species without atoms are left out).
TimeStepReport chooseTimeStep(const Scene& scene);

}  // namespace dem

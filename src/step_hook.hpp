// A host-side window into a running scene, for embedding the engine (the Python module): the
// drivers of the long-running kinds (tumbler, box, shear_cell) call RunOptions::hook before each
// step and once after the run's outputs are written. The hook may block (a paused simulation) and
// read the state through the StepView meanwhile; the CLI passes no hook and pays one branch a step.
// Host only: nothing here is device-callable.
#pragma once
#include <cstdint>
#include <vector>

namespace dem {

/// The particles as host copies ordered by particle id (xyz interleaved, n rows).
struct ParticleArrays {
  std::vector<std::int64_t> id;
  std::vector<double> position, velocity, angular_velocity, force, torque;  ///< 3n each
  std::vector<double> radius, mass;
  std::vector<int> species;
};

/// The listed pairs that touch (overlap > 0) or act on each other (a non-zero force: bridges and
/// necks at a gap), ordered by (id_i, id_j) with id_i < id_j. Forces act on id_i (on id_j: minus
/// them); normal_force is along the centre line, tangential_force the rest.
struct ContactArrays {
  std::vector<std::int64_t> id_i, id_j;
  std::vector<double> overlap;                          ///< r_i + r_j - distance [m] (< 0: a gap)
  std::vector<double> normal_force, tangential_force;   ///< 3m each [N]
};

/// The state of a run between steps (valid only during StepHook::atStep).
class StepView {
 public:
  virtual ~StepView() = default;
  virtual double time() const = 0;
  virtual long step() const = 0;
  virtual double dt() const = 0;
  virtual ParticleArrays particles() const = 0;
  virtual ContactArrays contacts() const = 0;
};

class StepHook {
 public:
  virtual ~StepHook() = default;
  /// Before each step (`finished` false: the state after view.step() steps) and once after the
  /// run's outputs are written (`finished` true). May block; may throw to abandon the run.
  virtual void atStep(const StepView& view, bool finished) = 0;
};

}  // namespace dem

// What the scene drivers (src/drivers/) use of a Simulation, for one backend and any model: the
// drivers are host code (insertion, the stepping loop, analyses, outputs) and are compiled once per
// backend, not once per (backend, model). Simulation<Exec, Model> implements this; a driver makes
// its Simulation through a SimulationFactory (src/run_impl.hpp binds the scene's model). A virtual
// call costs per step or per output, never per particle or contact: the kernels are the model's.
#pragma once
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "dem/bodies.hpp"
#include "dem/cohesion_set.hpp"
#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/particles.hpp"
#include "dem/rolling_set.hpp"
#include "dem/walls.hpp"
#include "kernels/forces.hpp"
#include "lid_body.hpp"
#include "liquid_films.hpp"
#include "parallel/decomposition.hpp"
#include "phase_clock.hpp"

namespace dem {

struct Scene;
struct SceneSetup;

/// The particles' load on one wall, summed over every particle (Simulation::wallLoads()).
struct WallLoad {
  double force[3] = {0, 0, 0};  ///< force of the particles on the wall [N]
  double torque_z = 0;          ///< their torque on the wall about the drum axis [N m] (0 for a plane)
};

/// The members are documented where Simulation declares them (src/simulation.hpp).
template <class Exec>
class SimulationApi {
 public:
  using exec_space = Exec;
  using mem = typename Exec::memory_space;
  template <class T> using View = Kokkos::View<T, mem>;
  virtual ~SimulationApi() = default;

  virtual void step() = 0;
  void run(long steps) { for (long s = 0; s < steps; ++s) step(); }
  virtual const PhaseClock& phases() const = 0;
  virtual void recordWallLoads(bool on) = 0;
  virtual bool wallLoadsRecorded() const = 0;
  virtual std::vector<WallLoad> wallLoads() const = 0;
  virtual const BodyState& bodyState() const = 0;
  virtual void setLidLoad(double load_newton) = 0;
  virtual void setLidDamping(double gamma) = 0;
  virtual void save(Checkpoint& c) const = 0;
  virtual void restore(const Checkpoint& c) = 0;
  virtual const Particles<mem>& particles() const = 0;
  virtual Particles<mem>& particles() = 0;
  virtual const ContactList<mem>& contacts() const = 0;
  virtual const SlotForces<mem>& slotForces() const = 0;
  virtual WallSet& walls() = 0;
  virtual const Domain& domain() const = 0;
  virtual double time() const = 0;
  virtual long stepCount() const = 0;
  virtual double dt() const = 0;
  virtual long rebuilds() const = 0;
  virtual const CohesionSet& cohesion() const = 0;
  virtual const RollingSet& rolling() const = 0;
  virtual const LiquidFilms<Exec>& liquid() const = 0;
  virtual LiquidTotals liquidTotals() const = 0;
  virtual std::string modelName() const = 0;
  virtual double range(const PairInfo& pair) const = 0;
  virtual index_t contactCount() const = 0;
  virtual index_t interactingCount() const = 0;
  virtual index_t listedPairs() const = 0;
  virtual void decompose(const Comm& comm, const DecompositionOptions& opt) = 0;
  virtual bool decomposed() const = 0;
  virtual const Decomposition* decomposition() const = 0;
  virtual std::uint32_t agree(std::uint32_t flags) const = 0;
  virtual void saveWhole(Checkpoint& c) const = 0;
  virtual void wholeParticles(Particles<mem>& out, View<real*>& film) const = 0;
};

/// Makes the run's Simulation for scene `s` (the shear cell's: with its mold species) with `ns`
/// species, from the set-up `su`.
template <class Exec>
using SimulationFactory =
    std::function<std::unique_ptr<SimulationApi<Exec>>(const Scene& s, const SceneSetup& su, int ns)>;

}  // namespace dem

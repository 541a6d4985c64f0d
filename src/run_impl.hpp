// The scene drivers, one file per scene kind in src/drivers/, templated on the backend only; the
// (backend, model) choice binds here, in the factory of the run's Simulation. Instantiated by the
// explicit list in src/dispatch.hpp. Host only.
#pragma once
#include <memory>

#include "drivers/box.hpp"
#include "drivers/common.hpp"
#include "drivers/impact.hpp"
#include "drivers/probe.hpp"
#include "drivers/shear_cell.hpp"
#include "drivers/tumbler.hpp"
#include "model_factory.hpp"

namespace dem {

/// Run `scene` with the (Exec, Model) instantiation.
template <class Exec, class Model>
void runWith(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  const SimulationFactory<Exec> make = [](const Scene& s, const SceneSetup& set, int ns) {
    return std::unique_ptr<SimulationApi<Exec>>(std::make_unique<Simulation<Exec, Model>>(
        set.init, set.domain, set.walls, set.materials, ns, set.params, buildModel<Model>(s), buildCohesion(s),
        buildRolling(s)));
  };
  if (scene.kind == SceneKind::Impact) runImpact<Exec>(scene, su, opt, make);
  else if (scene.kind == SceneKind::Box) runBox<Exec>(scene, su, opt, make);
  else if (scene.kind == SceneKind::ShearCell) runShearCell<Exec>(scene, su, opt, make);
  else if (scene.kind == SceneKind::Probe) runProbe<Exec>(scene, su, opt, make);
  else runTumbler<Exec>(scene, su, opt, make);
}

}  // namespace dem

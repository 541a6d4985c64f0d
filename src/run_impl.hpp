// The scene drivers, templated on (backend, model), one file per scene kind in src/drivers/;
// instantiated by the explicit list in src/dispatch.hpp. Host only.
#pragma once
#include "drivers/box.hpp"
#include "drivers/common.hpp"
#include "drivers/impact.hpp"
#include "drivers/probe.hpp"
#include "drivers/shear_cell.hpp"
#include "drivers/tumbler.hpp"

namespace dem {

/// Run `scene` with the (Exec, Model) instantiation.
template <class Exec, class Model>
void runWith(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  if (scene.kind == SceneKind::Impact) runImpact<Exec, Model>(scene, su, opt);
  else if (scene.kind == SceneKind::Box) runBox<Exec, Model>(scene, su, opt);
  else if (scene.kind == SceneKind::ShearCell) runShearCell<Exec, Model>(scene, su, opt);
  else if (scene.kind == SceneKind::Probe) runProbe<Exec, Model>(scene, su, opt);
  else runTumbler<Exec, Model>(scene, su, opt);
}

}  // namespace dem

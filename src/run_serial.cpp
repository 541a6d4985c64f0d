#include "dispatch.hpp"
#include "run_backend.hpp"
#include "run_impl.hpp"

namespace dem {
void runSerial(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  withModel(scene.normal, scene.tangential, [&](auto m) { runWith<Kokkos::Serial, decltype(m)>(scene, su, opt); });
}
}  // namespace dem

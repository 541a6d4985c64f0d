#include "dispatch.hpp"
#include "run_backend.hpp"
#include "run_impl.hpp"

namespace dem {
#if defined(DEM_CORE_HAS_SERIAL)
DEM_INSTANTIATE_SIMULATIONS(Kokkos::Serial)
#endif

void runSerial(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
#if !defined(DEM_CORE_HAS_SERIAL)
  // -DDEM_SERIAL_DISPATCH=OFF (the asan and float presets): the drivers are compiled for OpenMP only.
  (void)scene; (void)su; (void)opt;
  throw std::runtime_error("this build leaves out the Serial drivers (DEM_SERIAL_DISPATCH=OFF); use --backend openmp");
#else
  withModel(scene.normal, scene.tangential, [&](auto m) { runWith<Kokkos::Serial, decltype(m)>(scene, su, opt); });
#endif
}
}  // namespace dem

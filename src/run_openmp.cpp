#include "dispatch.hpp"
#include "run_backend.hpp"
#include "run_impl.hpp"

namespace dem {
#if defined(KOKKOS_ENABLE_OPENMP)
DEM_INSTANTIATE_SIMULATIONS(Kokkos::OpenMP)
#endif

void runOpenMP(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
#if defined(KOKKOS_ENABLE_OPENMP)
  withModel(scene.normal, scene.tangential, [&](auto m) { runWith<Kokkos::OpenMP, decltype(m)>(scene, su, opt); });
#else
  (void)scene; (void)su; (void)opt;
  throw std::runtime_error("this build's Kokkos has no OpenMP backend; use --backend serial");
#endif
}
}  // namespace dem

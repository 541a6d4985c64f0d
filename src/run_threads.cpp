#include "dispatch.hpp"
#include "run_backend.hpp"
#include "run_impl.hpp"

namespace dem {
#if defined(KOKKOS_ENABLE_THREADS)
DEM_INSTANTIATE_SIMULATIONS(Kokkos::Threads)
#endif

void runThreads(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
#if defined(KOKKOS_ENABLE_THREADS)
  withModel(scene.normal, scene.tangential, [&](auto m) { runWith<Kokkos::Threads, decltype(m)>(scene, su, opt); });
#else
  (void)scene; (void)su; (void)opt;
  throw std::runtime_error("this build's Kokkos has no Threads backend (the `threads` preset has it)");
#endif
}
}  // namespace dem

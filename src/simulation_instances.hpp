// The Simulation<Exec, Model> instantiations that dem_core compiles: one per backend of this build
// and compiled model (src/dispatch.hpp), in that backend's src/run_<backend>.cpp beside the drivers
// that use them. Every other file that includes src/simulation.hpp (the tests, the benchmarks, the
// Python module) sees them declared `extern template` and links dem_core's copy instead of
// compiling its own: the members are defined outside the class (src/simulation_step.hpp,
// src/simulation_checkpoint.hpp, src/simulation_parallel.hpp), which is what lets the declaration
// suppress them. A Simulation of any other model (a test's compile-time composition
// Model<N, T, Effects...>) is compiled where it is used, as before.
#pragma once
#include <tuple>
#include <type_traits>

#include "dispatch.hpp"
#include "simulation.hpp"

// The compiled models, spelled out because an explicit instantiation must name its type; the
// static_assert below keeps the list equal to the registry's product (src/dispatch.hpp).
#if defined(DEM_DRY_ONLY)
#define DEM_FOR_EACH_COMPILED_MODEL(X, E)                                                                  \
  X(E, HertzNormal, MindlinTangential) X(E, HertzNormal, LinearCoulombTangential) X(E, HertzNormal, NoTangential) \
  X(E, ThorntonNormal, MindlinTangential) X(E, ThorntonNormal, LinearCoulombTangential)                  \
  X(E, ThorntonNormal, NoTangential)
#else
#define DEM_FOR_EACH_COMPILED_MODEL(X, E)                                                                  \
  X(E, HertzNormal, MindlinTangential) X(E, HertzNormal, LinearCoulombTangential) X(E, HertzNormal, NoTangential) \
  X(E, ThorntonNormal, MindlinTangential) X(E, ThorntonNormal, LinearCoulombTangential)                  \
  X(E, ThorntonNormal, NoTangential) X(E, ThorntonNingNormal, MindlinTangential)                          \
  X(E, ThorntonNingNormal, LinearCoulombTangential) X(E, ThorntonNingNormal, NoTangential)                \
  X(E, ThorntonNingNormal, ThorntonYinTangential)
#endif

namespace dem {
namespace detail {
#define DEM_MODEL_TYPE(E, N, T) , Model<N, T>
template <class Void, class... M>
using DropFirst = std::tuple<M...>;
static_assert(std::is_same<CompiledModels, DropFirst<void DEM_FOR_EACH_COMPILED_MODEL(DEM_MODEL_TYPE, _)>>::value,
              "src/simulation_instances.hpp: its list of compiled models differs from src/dispatch.hpp's");
#undef DEM_MODEL_TYPE
}  // namespace detail

// Which backends dem_core compiles the drivers for (src/run_serial.cpp, run_openmp.cpp, run_threads.cpp).
#if !(defined(DEM_NO_SERIAL_DISPATCH) && defined(KOKKOS_ENABLE_OPENMP))
#define DEM_CORE_HAS_SERIAL 1
#endif

#define DEM_SIMULATION_EXTERN(E, N, T) extern template class Simulation<E, Model<N, T>>;
#if defined(DEM_CORE_HAS_SERIAL)
DEM_FOR_EACH_COMPILED_MODEL(DEM_SIMULATION_EXTERN, Kokkos::Serial)
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
DEM_FOR_EACH_COMPILED_MODEL(DEM_SIMULATION_EXTERN, Kokkos::OpenMP)
#endif
#if defined(KOKKOS_ENABLE_THREADS)
DEM_FOR_EACH_COMPILED_MODEL(DEM_SIMULATION_EXTERN, Kokkos::Threads)
#endif
#undef DEM_SIMULATION_EXTERN

/// In src/run_<backend>.cpp: the definitions the declarations above promise.
#define DEM_SIMULATION_INSTANCE(E, N, T) template class Simulation<E, Model<N, T>>;
#define DEM_INSTANTIATE_SIMULATIONS(E) DEM_FOR_EACH_COMPILED_MODEL(DEM_SIMULATION_INSTANCE, E)

}  // namespace dem

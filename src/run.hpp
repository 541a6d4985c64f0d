// Running a scene: the host-side driver that turns a validated Scene into a Simulation of the
// right (backend, model) instantiation, runs it with progress, and writes the outputs.
#pragma once
#include <stdexcept>
#include <string>

#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"
#include "scene.hpp"
#include "step_hook.hpp"

namespace dem {

enum class Backend { Serial, OpenMP, Threads };

struct RunOptions {
  std::string out_dir;    ///< output directory
  bool force = false;     ///< allow writing into an existing run directory
  Backend backend = Backend::OpenMP;
  bool quiet = false;     ///< no progress lines
  double progress_seconds = 2.0;
  std::string resume;     ///< checkpoint to continue from (empty: a fresh run)
  StepHook* hook = nullptr;  ///< embedding (src/step_hook.hpp): called between steps; not owned
  const Comm* comm = nullptr;  ///< several ranks (mpirun; tumbler and box scenes): not owned
  DecompositionOptions decomposition;  ///< how the ranks cut the box (with comm only)
};

/// Thrown when SIGINT/SIGTERM stopped a run after its checkpoint was written.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Run the scene; throws SceneError / std::runtime_error with a user-facing message.
void runScene(const Scene& scene, const RunOptions& opt);

/// The compiled physics and backends, one per line (printed by `dem info`).
std::string compiledPhysics();

/// Is this backend compiled into the Kokkos we link?
bool backendAvailable(Backend b);
const char* backendName(Backend b);
/// OpenMP where compiled in, else Threads, else Serial (the CLI's default).
Backend defaultBackend();

/// Kokkos::initialize with `threads` host threads (0: Kokkos' default) and unpinned threads
/// (OMP_PROC_BIND=false unless set: the engine runs on shared machines). The CLI and the Python module.
void initKokkos(int threads);

}  // namespace dem

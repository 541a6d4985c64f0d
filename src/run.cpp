#include "run.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "dispatch.hpp"
#include "model/model_space.hpp"
#include "run_backend.hpp"
#include "setup_scene.hpp"

namespace dem {

const char* backendName(Backend b) {
  return b == Backend::Serial ? "serial" : b == Backend::Threads ? "threads" : "openmp";
}

void initKokkos(int threads) {
  setenv("OMP_PROC_BIND", "false", /*overwrite=*/0);  // Kokkos warns when it is unset
#if KOKKOS_VERSION >= 30700
  Kokkos::InitializationSettings s;
  if (threads > 0) s.set_num_threads(threads);
  Kokkos::initialize(s);
#else
  Kokkos::InitArguments a;
  if (threads > 0) a.num_threads = threads;
  Kokkos::initialize(a);
#endif
}

Backend defaultBackend() {
  if (backendAvailable(Backend::OpenMP)) return Backend::OpenMP;
  if (backendAvailable(Backend::Threads)) return Backend::Threads;
  return Backend::Serial;
}

bool backendAvailable(Backend b) {
  if (b == Backend::Serial) {
#if defined(KOKKOS_ENABLE_SERIAL) && !(defined(DEM_NO_SERIAL_DISPATCH) && defined(KOKKOS_ENABLE_OPENMP))
    return true;
#endif
    return false;
  }
  if (b == Backend::Threads) {
#if defined(KOKKOS_ENABLE_THREADS)
    return true;
#endif
    return false;
  }
#if defined(KOKKOS_ENABLE_OPENMP)
  return true;
#endif
  return false;
}

std::string compiledPhysics() {
  std::ostringstream os;
  os << "backends:";
  if (backendAvailable(Backend::Serial)) os << " serial";
  if (backendAvailable(Backend::OpenMP)) os << " openmp";
  if (backendAvailable(Backend::Threads)) os << " threads";
#if defined(KOKKOS_ENABLE_SERIAL) && defined(DEM_NO_SERIAL_DISPATCH) && defined(KOKKOS_ENABLE_OPENMP)
  os << " (serial: drivers not compiled, DEM_SERIAL_DISPATCH=OFF)";
#endif
#if defined(DEM_SINGLE_PRECISION)
  os << "\nprecision: float (positions double)\n";
#else
  os << "\nprecision: double\n";
#endif
  os << "walls: plane, rotating drum (cylinder about z); periodic axes\n";
  os << modelSpaceText();
  return os.str();
}

namespace {
/// Refuse an unusable output directory before any work is done.
void checkOutputDir(const std::string& dir, bool force) {
  struct stat st {};
  if (stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw std::runtime_error("--out " + dir + ": exists and is not a directory");
    if (!force && (access((dir + "/particles.h5").c_str(), F_OK) == 0 || access((dir + "/summary.json").c_str(), F_OK) == 0))
      throw std::runtime_error("--out " + dir + ": already holds a run; pass --force to overwrite it or choose another --out");
    if (access(dir.c_str(), W_OK) != 0) throw std::runtime_error("--out " + dir + ": not writable");
    return;
  }
  std::string parent = dir.find('/') == std::string::npos ? "." : dir.substr(0, dir.find_last_of('/'));
  if (parent.empty()) parent = "/";
  while (stat(parent.c_str(), &st) != 0 && parent.find('/') != std::string::npos) parent = parent.substr(0, parent.find_last_of('/'));
  if (stat(parent.c_str(), &st) == 0 && access(parent.c_str(), W_OK) != 0)
    throw std::runtime_error("--out " + dir + ": cannot create it (" + parent + " is not writable)");
}
}  // namespace

void runScene(const Scene& scene, const RunOptions& opt) {
  if (opt.comm && scene.kind != SceneKind::Tumbler && scene.kind != SceneKind::Box)
    throw SceneError(scene.source + ": kind = \"" +
                     std::string(scene.kind == SceneKind::Impact ? "impact" : scene.kind == SceneKind::Probe ? "probe" : "shear_cell") +
                     "\" runs on one process; mpirun runs tumbler and box scenes. Run it without mpirun.");
  checkOutputDir(opt.out_dir, opt.force);
  // The scene parser refuses what cannot run (refusal()); this is the same rule, for a Scene built
  // in code, and the check that the dispatch compiled every admitted pair.
  if (const std::string why = refusal(scene.normal, scene.tangential, namedEffects(scene.cohesion)); !why.empty())
    throw SceneError(scene.source + ": key 'model': " + why);
  if (!withModel(scene.normal, scene.tangential, [](auto) {}))
    throw std::logic_error("model.normal = \"" + scene.normal + "\" with model.tangential = \"" + scene.tangential +
                           "\" is admitted but not compiled (src/dispatch.hpp)");
  const SceneSetup su = setupScene(scene);
  if (!opt.quiet)
    for (const std::string& note : su.notes) std::fprintf(stderr, "[dem] %s\n", note.c_str());
  if (opt.backend == Backend::Serial) runSerial(scene, su, opt);
  else if (opt.backend == Backend::Threads) runThreads(scene, su, opt);
  else runOpenMP(scene, su, opt);
}

}  // namespace dem

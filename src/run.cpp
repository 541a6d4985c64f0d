#include "run.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <cstdio>
#include <sstream>

#include "dispatch.hpp"
#include "run_backend.hpp"
#include "setup_scene.hpp"

namespace dem {

const char* backendName(Backend b) { return b == Backend::Serial ? "serial" : "openmp"; }

bool backendAvailable(Backend b) {
  if (b == Backend::Serial) {
#if defined(KOKKOS_ENABLE_SERIAL)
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
#if defined(DEM_SINGLE_PRECISION)
  os << "\nprecision: float (positions double)\n";
#else
  os << "\nprecision: double\n";
#endif
  os << "walls: plane, rotating drum (cylinder about z); periodic axes\n";
  os << "compiled contact models:\n" << compiledModelList();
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
  checkOutputDir(opt.out_dir, opt.force);
  bool compiled = withModel(scene, [](auto) {});
  if (!compiled) {
    throw SceneError(scene.source + ": key 'model': normal = \"" + sceneName(scene.normal) + "\" with tangential = \"" +
                     sceneName(scene.tangential) + "\" and cohesion = " + cohesionNames(cohesionMask(scene.cohesion)) +
                     " is not compiled into this build; compiled:\n" + compiledModelList() +
                     "(add the combination to CompiledModels in src/dispatch.hpp)");
  }
  const SceneSetup su = setupScene(scene);
  if (!opt.quiet)
    for (const std::string& note : su.notes) std::fprintf(stderr, "[dem] %s\n", note.c_str());
  if (opt.backend == Backend::Serial) runSerial(scene, su, opt);
  else runOpenMP(scene, su, opt);
}

}  // namespace dem

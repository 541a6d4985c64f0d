// The `dem` command line: `dem run SCENE.toml [--set key=value]... [--out DIR] [--force]
// [--threads N] [--backend serial|openmp|threads]`, `dem info`, `dem phase` and `dem mix`. CLI11 parses; errors go to stderr
// with exit code 2 (bad input) or 1 (run failure).
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <memory>
#include <unistd.h>
#include <iostream>
#include <thread>

#include "analysis/cell_size.hpp"
#include "parallel/comm.hpp"
#include "analysis/phase.hpp"
#include "checkpoint.hpp"
#include "output/phase_diagram.hpp"
#include "run.hpp"
#include "signals.hpp"
#include "scene.hpp"

namespace {

/// `dem phase`: the dimensionless analysis of a scene (table or JSON) and/or a phase-diagram PNG.
int phaseCommand(const std::string& scene_path, const std::vector<std::string>& sets, double shear, double lambda2,
                 bool json, const std::string& diagram, const std::string& kind, double alpha) {
  namespace ph = dem::phase;
  try {
    if (scene_path.empty()) {
      if (diagram.empty()) throw dem::SceneError("dem phase: give a SCENE.toml, or --diagram OUT.png for the source's diagram");
      const ph::Diagram d = kind == "dynamic" ? ph::Diagram::Dynamic : kind == "vdw" ? ph::Diagram::VanDerWaals
                                                                                     : ph::Diagram::Static;
      const double a = alpha > 0 ? alpha : 1.0;
      char t[160];
      std::snprintf(t, sizeof t, "%s, rho1/rho2 = %.3g", ph::diagramName(d), a);
      dem::drawPhaseDiagram(diagram, d, a, dem::sourceExperiments(d, a), t);
      std::cerr << "[dem] phase diagram -> " << diagram << "\n";
      return 0;
    }
    if (alpha > 0) throw dem::SceneError("dem phase: --alpha is for a diagram without a scene (the scene sets it)");
    const dem::Scene scene = dem::loadScene(scene_path, sets);
    ph::Options o;
    o.shear_rate = shear;
    o.lambda2 = lambda2;
    const auto reps = ph::analyse(scene, o);
    std::cout << (json ? ph::reportsJson(reps) + "\n" : ph::formatReports(reps));
    if (!diagram.empty()) {
      const ph::Report& r = reps.front();
      const ph::Diagram d = r.governing;
      std::vector<dem::PhasePoint> pts = dem::sourceExperiments(d, r.alpha);
      pts.push_back({"this scene", r.beta, r.x});
      char t[160];
      std::snprintf(t, sizeof t, "%s, rho1/rho2 = %.3g", ph::diagramName(d), r.alpha);
      dem::drawPhaseDiagram(diagram, d, r.alpha, pts, t);
      std::cerr << "[dem] phase diagram -> " << diagram << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

/// `dem mix`: the IS of a tumbler run's snapshots at several cell sizes, as CSV on stdout.
int mixCommand(const std::string& index, const std::vector<double>& cells, double from) {
  try {
    std::cout << dem::cellSizeCsv(dem::cellSizeScan(index, cells, from));
  } catch (const std::exception& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem: a data-parallel DEM engine for cohesive granular flows"};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "run a scene");
  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  std::string backend;  // default: dem::defaultBackend()
  bool force = false, quiet = false;
  std::string resume;
  run->add_option("scene", scene_path, "scene TOML file")->check(CLI::ExistingFile);
  run->add_option("--resume", resume, "continue from a checkpoint (the scene comes from it)")->check(CLI::ExistingFile);
  run->add_option("--set", sets, "override a scene key: dotted.key=value (repeatable; with --resume only the "
                                 "run's length: run.duration, box.steps, tumbler.revolutions, ...)");
  run->add_option("--out", out_dir, "output directory (default: runs/<scene name>)");
  run->add_flag("--force", force, "write into an existing output directory");
  run->add_option("--threads", threads, "OpenMP or Threads-backend threads (default: all cores)")->check(CLI::Range(1, 4096));
  run->add_option("--backend", backend, "Kokkos backend (default: openmp if compiled in, else threads, else serial)")
      ->check(CLI::IsMember({"serial", "openmp", "threads"}));
  run->add_flag("--quiet", quiet, "no progress lines");
  std::string slab_axis, cuts = "weighted";
  run->add_option("--slab-axis", slab_axis, "under mpirun: cut the box into slabs along x, y or z (default: the drum "
                                            "axis z of a tumbler when each slab is >= 3 large diameters thick, else x; "
                                            "the longest axis of a box)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  run->add_option("--cuts", cuts, "under mpirun: slab cuts weighted by each particle's pairs (default) or of even width")
      ->check(CLI::IsMember({"weighted", "even"}));

  auto* info = app.add_subcommand("info", "print the Kokkos configuration and the compiled physics");

  auto* ph = app.add_subcommand("phase", "Bond and collision numbers of a binary cohesive scene and its predicted "
                                         "phase (M: cohesion mixes, E: it segregates); or a phase diagram PNG");
  std::string ph_scene, ph_diagram, ph_kind = "static";
  std::vector<std::string> ph_sets;
  double ph_shear = 0, ph_lambda2 = 1.0, ph_alpha = 0;
  bool ph_json = false;
  ph->add_option("scene", ph_scene, "scene TOML file")->check(CLI::ExistingFile);
  ph->add_option("--set", ph_sets, "override a scene key: dotted.key=value (repeatable)");
  ph->add_option("--shear-rate", ph_shear, "shear rate for the collision number [1/s] (default: the scene's estimate)")
      ->check(CLI::PositiveNumber);
  ph->add_option("--lambda2", ph_lambda2, "the collisional-force constant of eq. 5.2 (default 1)")->check(CLI::PositiveNumber);
  ph->add_flag("--json", ph_json, "print the analysis as JSON");
  ph->add_option("--diagram", ph_diagram, "write a phase-diagram PNG (the scene's point marked, or the source's experiments)");
  ph->add_option("--kind", ph_kind, "diagram without a scene: static, dynamic or vdw")
      ->check(CLI::IsMember({"static", "dynamic", "vdw"}));
  ph->add_option("--alpha", ph_alpha, "diagram without a scene: density ratio rho1/rho2 (default 1)")
      ->check(CLI::PositiveNumber);

  auto* mix = app.add_subcommand("mix", "intensity of segregation of a tumbler run's snapshots at several cell sizes "
                                       "(CSV on stdout: how much IS depends on the cells)");
  std::string mix_index;
  std::vector<double> mix_cells{2.0, 3.0, 4.0, 6.0};
  double mix_from = 0;
  mix->add_option("particles", mix_index, "the run's particles.h5")->required()->check(CLI::ExistingFile);
  mix->add_option("--cells", mix_cells, "cell sizes in large-particle diameters (default 2 3 4 6; the run's: 3)")
      ->delimiter(',');
  mix->add_option("--from", mix_from, "only snapshots from this simulated time on [s]")->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);

  if (info->parsed()) {
    dem::initKokkos(1);
    std::cout << "dem " << "0.1.0" << "\nKokkos " << KOKKOS_VERSION / 10000 << "." << KOKKOS_VERSION / 100 % 100
              << "." << KOKKOS_VERSION % 100 << "\n"
              << dem::compiledPhysics();
    Kokkos::finalize();
    return 0;
  }

  if (mix->parsed()) return mixCommand(mix_index, mix_cells, mix_from);
  if (ph->parsed()) return phaseCommand(ph_scene, ph_sets, ph_shear, ph_lambda2, ph_json, ph_diagram, ph_kind, ph_alpha);

  dem::Scene scene;
  try {
    if (!resume.empty()) {
      if (!scene_path.empty())
        throw dem::SceneError("--resume " + resume + ": the scene comes from the checkpoint; drop SCENE");
      // Only the run's length may change on a resume (a finished run continued further); every
      // other key would make the restart another run than the checkpoint's.
      static const char* const kLengthKeys[] = {"run.duration", "box.steps", "tumbler.revolutions",
                                                "tumbler.max_revolutions", "shear_cell.max_duration"};
      for (const std::string& s : sets) {
        const std::string key = s.substr(0, s.find('='));
        if (std::find(std::begin(kLengthKeys), std::end(kLengthKeys), key) == std::end(kLengthKeys))
          throw dem::SceneError("--resume " + resume + ": --set " + s +
                                ": on a resume only the run's length may change (run.duration, box.steps, "
                                "tumbler.revolutions, tumbler.max_revolutions, shear_cell.max_duration); the rest "
                                "comes from the checkpoint");
      }
      const dem::Checkpoint c = dem::readCheckpoint(resume);
      scene = dem::parseScene(c.scene_text, resume, sets);
      if (out_dir.empty()) out_dir = resume.substr(0, resume.find_last_of('/')) + "_resumed";
    } else {
      if (scene_path.empty()) throw dem::SceneError("dem run: give a SCENE.toml (or --resume CHECKPOINT)");
      scene = dem::loadScene(scene_path, sets);
    }
  } catch (const std::runtime_error& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 2;
  }
  dem::RunOptions opt;
  if (backend.empty()) backend = dem::backendName(dem::defaultBackend());
  opt.backend = backend == "serial" ? dem::Backend::Serial : backend == "threads" ? dem::Backend::Threads : dem::Backend::OpenMP;
  opt.force = force;
  opt.quiet = quiet;
  if (out_dir.empty()) {
    std::string stem = scene_path.substr(scene_path.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    out_dir = "runs/" + stem;
  }
  opt.out_dir = out_dir;
  opt.resume = resume;
  if (!dem::backendAvailable(opt.backend)) {
    std::cerr << "dem: error: --backend " << backend << " is not compiled into this build; available:\n"
              << dem::compiledPhysics();
    return 2;
  }
  // Under mpirun every rank runs the scene on its slab (src/parallel/decomposition.hpp); rank 0
  // writes the outputs, the others write theirs into a scratch directory removed at the end.
  std::unique_ptr<dem::Comm> comm;
  try {
    comm = dem::launchedComm(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  }
#ifdef __GLIBC__
  // A decomposed run reallocates a rank's arrays at every migration (its particle count changes).
  // glibc would return every large block to the kernel (mmap) and fault its pages in again each
  // time, with zeroing: a third of the migration's time (perf, 2 ranks). Keep them in the heap.
  if (comm) {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
#endif
  std::string scratch;
  std::string who;  // "(rank 2) " on messages from ranks other than 0
  if (comm) {
    opt.comm = comm.get();
    opt.decomposition.axis = slab_axis.empty() ? -1 : int(slab_axis[0] - 'x');
    opt.decomposition.even = cuts == "even";
    if (comm->rank() > 0) {
      who = "(rank " + std::to_string(comm->rank()) + ") ";
      const char* tmp = std::getenv("TMPDIR");
      std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/dem-rank-XXXXXX";
      if (!mkdtemp(tmpl.data())) {
        std::cerr << "dem: error: " << who << "cannot create a scratch directory " << tmpl << "\n";
        comm->abort(1);
      }
      scratch = tmpl;
      opt.out_dir = scratch + "/out";
      opt.quiet = true;
    }
  }
  dem::initKokkos(opt.backend == dem::Backend::Serial ? 1 : threads);
  int rc = 0;
  dem::installStopHandlers();
  try {
    dem::runScene(scene, opt);
  } catch (const dem::Interrupted& e) {
    if (who.empty()) std::cerr << "dem: " << e.what() << "\n";
    rc = 130;
  } catch (const dem::SceneError& e) {
    std::cerr << "dem: error: " << who << e.what() << "\n";
    rc = 2;
  } catch (const std::exception& e) {
    std::cerr << "dem: error: " << who << e.what() << "\n";
    rc = 1;
  }
  if (!scratch.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
  }
  // An error on some ranks only would leave the others waiting in a collective call: stop them.
  // (A signal stops every rank at the same step, each with its checkpoint written: no abort.)
  if (comm && comm->size() > 1 && rc != 0 && rc != 130) {
    std::cerr.flush();
    comm->abort(rc);
  }
  Kokkos::finalize();
  comm.reset();  // MPI_Finalize, after Kokkos
  return rc;
}

// Kernel and whole-step benchmarks on the dense periodic bed of bench_common.hpp, for every
// (size, backend, model) chosen on the command line; also the program's main().
//
// Own flags (before Google Benchmark's):
//   --dem_sizes=10000,100000,1000000   target particle counts (the bed rounds to m^3)
//   --dem_backends=serial,openmp       which Kokkos execution spaces to register
//   --dem_min_time=0.2                 minimum timed seconds per benchmark repetition
// OpenMP's thread count is fixed by Kokkos::initialize: pass --kokkos-threads=N (Kokkos 3.4).
//
// Each benchmark times one call of the kernel between fences (manual time); state that a kernel
// mutates is kept consistent: reorder is applied to an already cell-sorted bed (identity
// permutation, so lists and history stay valid), integration alternates the sign of dt (so x and
// v return to where they started up to rounding), detection rebuilds an identical list.
#include <Kokkos_Core.hpp>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/thornton.hpp"

namespace dem::bench {

void registerStream(const std::vector<std::string>& backends, double min_time);  // bench_stream.cpp

/// All kernel inputs for one (backend, model, size), built exactly as Simulation::rebuild does.
template <class Exec, class ModelT>
struct Bed {
  using mem = typename Exec::memory_space;
  using History = typename ModelT::History;
  BedSetup setup;
  Domain dom;
  Particles<mem> p;
  MaterialTable<mem> mat;
  ModelT model{};
  real dt = 0;
  WallSet none{}, drum{};
  ContactDetector<Exec> det;
  Reorderer<Exec> reo;
  HistoryStore<History, mem> hist, hist_new;
  Kokkos::View<index_t*, mem> inv;
  Kokkos::View<History**, mem> wall_hist0, wall_hist1, wall_scratch;
  SlotForces<mem> sf;
  double contacts = 0, slots = 0, candidates = 0, wall_contacts = 0;

  explicit Bed(long n_target) : setup(makeBed(n_target)), dom(setup.dom), det(setup.skin) {
    dt = real(setup.dt);
    fillParticles(p, setup.init);
    mat.n_species = 1;
    mat.pair = Kokkos::View<PairMaterial**, mem>("dem::bench::Bed::materials", 2, 2);
    auto hp = Kokkos::create_mirror_view(mat.pair);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) hp(a, b) = setup.table[size_t(2 * a + b)];
    Kokkos::deep_copy(mat.pair, hp);
    drum.has_drum = true;
    drum.drum = DrumWall{0.5 * dom.length(0), 0.5 * dom.length(1), setup.drum_radius, real(1.0)};
    const index_t n = p.n;
    wall_hist0 = Kokkos::View<History**, mem>("dem::bench::Bed::wall_hist0", n, 0);
    wall_hist1 = Kokkos::View<History**, mem>("dem::bench::Bed::wall_hist1", n, 1);
    det.buildCells(p, dom);
    reo.reorder(det.cells, p);  // sort by cell, as the engine's first rebuild does
    det.detect(p, dom);
    det.detect(p, dom);         // a second (identical) list, so previousList() is valid for the remap
    hist = HistoryStore<History, mem>("dem::bench::Bed::hist", det.list().n_slots);
    sf.resize(det.list().n_slots);
    pairForces<Exec>(p, det.list(), dom, mat, model, dt, hist, sf);
    Exec().fence();
    contacts = double(countContacts<Exec>(p, det.list(), dom));
    slots = double(det.list().n_slots);
    candidates = candidatePairs();
    wall_contacts = drumContacts();
  }

  /// Mean number of particles in the 27 cells around a particle's cell (the detection's candidates).
  double candidatePairs() const {
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), det.cells.cell_offsets);
    const auto& c = det.cells;
    double sum = 0;
    for (index_t k = 0; k < c.n_cells; ++k) {
      const double own = off(k + 1) - off(k);
      if (own == 0) continue;
      double nb = 0;
      c.forEachNeighborCell(k, [&](index_t q) { nb += off(q + 1) - off(q); });
      sum += own * nb;
    }
    return sum / double(p.n);
  }
  double drumContacts() const {
    auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
    auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
    double cnt = 0;
    for (index_t i = 0; i < p.n; ++i) {
      const double x[3] = {hx(i, 0), hx(i, 1), hx(i, 2)};
      cnt += drum.contact(0, x, hr(i)).overlap > 0;
    }
    return cnt;
  }
};

template <class Exec, class ModelT>
Bed<Exec, ModelT>& bed(long n) {
  const std::string key = std::string("bed/") + backendName<Exec>() + "/" + ModelT::name() + "/" + std::to_string(n);
  return cache().get<Bed<Exec, ModelT>>(key, [n] { return new Bed<Exec, ModelT>(n); });
}

enum class Kernel { Displacement, Cells, Detect, Reorder, Remap, Pair, GatherNoWall, GatherDrum, Integrate };

template <class Exec, class ModelT>
void kernelBench(benchmark::State& st, long n_target, Kernel k) {
  auto& b = bed<Exec, ModelT>(n_target);
  Timer t;
  long it = 0;
  const Vec3 g0 = zero3();
  for (auto _ : st) {
    switch (k) {
      case Kernel::Displacement:  // the per-step rebuild check (a max-reduction over particles)
        t.time<Exec>(st, [&] { benchmark::DoNotOptimize(b.det.maxDisplacement(b.p, b.dom)); });
        break;
      case Kernel::Cells: t.time<Exec>(st, [&] { b.det.buildCells(b.p, b.dom); }); break;
      case Kernel::Detect: t.time<Exec>(st, [&] { b.det.detect(b.p, b.dom); }); break;
      case Kernel::Reorder:
        b.det.buildCells(b.p, b.dom);  // untimed: the rebuild bins first, then reorders
        t.time<Exec>(st, [&] {
          b.reo.reorder(b.det.cells, b.p);
          remapWallHistory<Exec>(b.wall_hist1, b.reo.perm, b.p.n, b.wall_scratch);
        });
        break;
      case Kernel::Remap:
        t.time<Exec>(st, [&] {
          remapHistory<Exec>(b.det.previousList(), b.hist, b.det.previousGid(), b.det.list(), b.det.gid(),
                             b.hist_new, b.inv);
        });
        break;
      case Kernel::Pair:
        t.time<Exec>(st, [&] { pairForces<Exec>(b.p, b.det.list(), b.dom, b.mat, b.model, b.dt, b.hist, b.sf); });
        break;
      case Kernel::GatherNoWall:
        t.time<Exec>(st, [&] {
          gatherForces<Exec>(b.p, b.det.list(), b.sf, b.none, b.mat, b.model, g0, b.dt, b.wall_hist0);
        });
        break;
      case Kernel::GatherDrum:
        t.time<Exec>(st, [&] {
          gatherForces<Exec>(b.p, b.det.list(), b.sf, b.drum, b.mat, b.model, g0, b.dt, b.wall_hist1);
        });
        break;
      case Kernel::Integrate: {
        const real dt = (it++ % 2 == 0) ? b.dt : -b.dt;  // +dt then -dt: reversible
        t.time<Exec>(st, [&] {
          kickDrift<Exec>(b.p, dt);
          kick<Exec>(b.p, dt);
        });
        break;
      }
    }
  }
  setCounters(st, t, b.p.n, b.contacts, b.slots);
  if (k == Kernel::Detect || k == Kernel::Cells) st.counters["candidates_per_p"] = b.candidates;
  if (k == Kernel::GatherDrum) st.counters["wall_contacts_per_p"] = b.wall_contacts / b.p.n;
}

/// Simulation::step() on the same bed (no walls, no gravity), persistent across repetitions.
template <class Exec, class ModelT>
struct StepFixture {
  BedSetup setup;
  Simulation<Exec, ModelT> sim;
  explicit StepFixture(long n)
      : setup(makeBed(n)),
        sim(setup.init, setup.dom, WallSet{}, setup.table, 1,
            SimulationParams{setup.dt, setup.skin, 20, Vec3{0, 0, 0}}) {}
};

template <class Exec, class ModelT>
void stepBench(benchmark::State& st, long n_target) {
  const std::string key = std::string("step/") + backendName<Exec>() + "/" + ModelT::name() + "/" + std::to_string(n_target);
  auto& f = cache().get<StepFixture<Exec, ModelT>>(key, [n_target] { return new StepFixture<Exec, ModelT>(n_target); });
  auto& sim = f.sim;
  Timer t;
  const long r0 = sim.rebuilds(), s0 = sim.stepCount();
  for (auto _ : st) t.time<Exec>(st, [&] { sim.step(); });
  const double contacts = double(sim.contactCount()), slots = double(sim.contacts().n_slots);
  setCounters(st, t, sim.particles().n, contacts, slots);
  // This repetition's rebuilds per step, and the lifetime value (the constructor's build excluded).
  st.counters["rebuilds_per_step"] = double(sim.rebuilds() - r0) / double(sim.stepCount() - s0);
  st.counters["rebuilds_per_step_total"] = double(sim.rebuilds() - 1) / double(sim.stepCount());
  st.counters["steps_total"] = double(sim.stepCount());
}

struct Options {
  std::vector<long> sizes{10000, 100000, 1000000};
  std::vector<std::string> backends{"serial", "openmp"};
  double min_time = 0.2;
};

enum class Set { All, ModelDependent, PairAndStep, PairOnly };

template <class Exec, class ModelT>
void registerModel(long n, double min_time, Set set) {
  const std::string tail = std::string("/") + backendName<Exec>() + "/" + ModelT::name() + "/" + std::to_string(n);
  auto reg = [&](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark((name + tail).c_str(), fn)
        ->UseManualTime()
        ->MeasureProcessCPUTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(min_time);
  };
  auto kb = [&](const char* name, Kernel k) {
    reg(name, [n, k](benchmark::State& st) { kernelBench<Exec, ModelT>(st, n, k); });
  };
  if (set == Set::PairAndStep || set == Set::PairOnly) {  // the law ladder: what each law costs
    kb("pair", Kernel::Pair);
    if (set == Set::PairAndStep) reg("step", [n](benchmark::State& st) { stepBench<Exec, ModelT>(st, n); });
    return;
  }
  if (set == Set::All) {  // these do not depend on the contact law
    kb("displacement", Kernel::Displacement);
    kb("cells", Kernel::Cells);
    kb("detect", Kernel::Detect);
    kb("reorder", Kernel::Reorder);
    kb("integrate", Kernel::Integrate);
  }
  kb("remap", Kernel::Remap);
  kb("pair", Kernel::Pair);
  kb("gather_nowall", Kernel::GatherNoWall);
  kb("gather_drum", Kernel::GatherDrum);
  reg("step", [n](benchmark::State& st) { stepBench<Exec, ModelT>(st, n); });
}

template <class Exec>
void registerBackend(long n, double min_time) {
  registerModel<Exec, Model<ThorntonNormal, MindlinTangential>>(n, min_time, Set::All);
  registerModel<Exec, Model<HertzNormal, MindlinTangential>>(n, min_time, Set::ModelDependent);
  // Law ladder (pair pass and whole step only): frictionless Hertz, then a linear tangential
  // spring with Coulomb cap (LAMMPS-like), against the two microslip models above.
  registerModel<Exec, Model<HertzNormal, LinearCoulombTangential>>(n, min_time, Set::PairAndStep);
  // (No step for frictionless Hertz: nothing dissipates the lattice's stored energy and the bed
  // blows up within a few hundred steps; the overlap guard stops it.)
  registerModel<Exec, Model<HertzNormal, NoTangential>>(n, min_time, Set::PairOnly);
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// Strips --dem_* flags (and any --kokkos flag Kokkos left behind) from argv.
Options parseOptions(int& argc, char** argv) {
  Options o;
  int w = 1;
  for (int r = 1; r < argc; ++r) {
    const std::string a = argv[r];
    auto val = [&](const char* flag) { return a.substr(std::string(flag).size()); };
    if (a.rfind("--dem_sizes=", 0) == 0) {
      o.sizes.clear();
      for (const auto& s : splitList(val("--dem_sizes="))) o.sizes.push_back(std::lround(std::stod(s)));
    } else if (a.rfind("--dem_backends=", 0) == 0) {
      o.backends = splitList(val("--dem_backends="));
    } else if (a.rfind("--dem_min_time=", 0) == 0) {
      o.min_time = std::stod(val("--dem_min_time="));
    } else if (a.rfind("--kokkos", 0) == 0) {
      continue;
    } else {
      argv[w++] = argv[r];
    }
  }
  argc = w;
  return o;
}

std::string readFirstLine(const char* path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

}  // namespace dem::bench

int main(int argc, char** argv) {
  using namespace dem::bench;
  setenv("OMP_PROC_BIND", "false", /*overwrite=*/0);  // shared machine: unpinned threads
  Kokkos::initialize(argc, argv);
  int rc = 0;
  {
    const Options opt = parseOptions(argc, argv);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
      Kokkos::finalize();
      return 1;
    }
    std::ostringstream cfg;
    Kokkos::print_configuration(cfg, false);
    benchmark::AddCustomContext("kokkos_configuration", cfg.str());
    benchmark::AddCustomContext("kokkos_version", std::to_string(KOKKOS_VERSION));
#if defined(KOKKOS_ENABLE_OPENMP)
    benchmark::AddCustomContext("kokkos_openmp_threads", std::to_string(Kokkos::OpenMP::concurrency()));
#endif
    benchmark::AddCustomContext("kokkos_default_exec", Kokkos::DefaultExecutionSpace::name());
    benchmark::AddCustomContext("dem_real_bytes", std::to_string(sizeof(dem::real)));
    benchmark::AddCustomContext("loadavg_at_start", readFirstLine("/proc/loadavg"));
    benchmark::AddCustomContext("bed", "jittered overlapping simple-cubic lattice, phi~0.59 (bench_common.hpp)");
    registerStream(opt.backends, opt.min_time);
    for (long n : opt.sizes)
      for (const auto& be : opt.backends) {
#if defined(KOKKOS_ENABLE_SERIAL)
        if (be == "serial") registerBackend<Kokkos::Serial>(n, opt.min_time);
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
        if (be == "openmp") registerBackend<Kokkos::OpenMP>(n, opt.min_time);
#endif
      }
    benchmark::RunSpecifiedBenchmarks();
    cache().clear();
    benchmark::Shutdown();
    std::fprintf(stderr, "loadavg at end: %s\n", readFirstLine("/proc/loadavg").c_str());
  }
  Kokkos::finalize();
  return rc;
}

// What the scene drivers share (host only): the host mirror of the particle state, the stepping
// timer and loop (resume, guarded step, checkpoint cadence, stop on signals), progress lines and
// small output helpers. Included by src/drivers/*.hpp.
#pragma once
#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "analysis/accuracy_report.hpp"
#include "analysis/mixing.hpp"
#include "analysis/phase.hpp"
#include "analysis/profile.hpp"
#include "analysis/stationary.hpp"
#include "output/images.hpp"
#include "output/series.hpp"
#include "output/snapshot_writer.hpp"
#include "run.hpp"
#include "model_factory.hpp"
#include "setup_scene.hpp"
#include "signals.hpp"
#include "simulation.hpp"
#include "drivers/sim_view.hpp"
#include "io/id_order.hpp"

namespace dem {

/// Host copy of the particle state in the order of the particles' ids (row k = id k when the ids
/// are 0..n-1), refreshed on demand (I/O and analysis edge only). So every output and every sum
/// over particles an analysis makes (kinetic energy, mixing indices, profiles) is the same whatever
/// order the engine stores its particles in (reorders, restarts; tests/test_storage_order.cpp).
/// These are copies: writing to them does not change the simulation.
template <class Sim>
struct HostState {
  using P = Particles<typename Sim::mem>;
  typename Kokkos::View<double* [3], typename Sim::mem>::HostMirror x;
  typename Kokkos::View<real* [3], typename Sim::mem>::HostMirror v, w, f, t;
  typename Kokkos::View<real*, typename Sim::mem>::HostMirror radius, mass;
  typename Kokkos::View<int*, typename Sim::mem>::HostMirror species;
  typename Kokkos::View<gid_t*, typename Sim::mem>::HostMirror gid;
  typename Kokkos::View<real*, typename Sim::mem>::HostMirror liquid;  ///< conserved liquid: films (else empty)

  explicit HostState(const P& p)
      : x(Kokkos::create_mirror(p.x)), v(Kokkos::create_mirror(p.v)), w(Kokkos::create_mirror(p.w)),
        f(Kokkos::create_mirror(p.f)), t(Kokkos::create_mirror(p.t)), radius(Kokkos::create_mirror(p.radius)),
        mass(Kokkos::create_mirror(p.mass)), species(Kokkos::create_mirror(p.species)),
        gid(Kokkos::create_mirror(p.gid)) {}

  /// Every particle of the run (of every rank when it is decomposed: collective then).
  void pull(const Sim& sim) {
    if (!sim.decomposed()) return pull(sim.particles(), sim.liquid().film());
    P whole;
    Kokkos::View<real*, typename Sim::mem> film;
    sim.wholeParticles(whole, film);
    pull(whole, film);
  }
  /// The particles, and with conserved liquid (`film`: Simulation::liquid().film()) their films.
  void pull(const P& p, const Kokkos::View<real*, typename Sim::mem>& film = {}) {
    Kokkos::fence();
    const auto g = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    order_ = storageOrderById(g, g.extent(0));
    put(x, p.x); put(v, p.v); put(w, p.w); put(f, p.f); put(t, p.t);
    put(radius, p.radius); put(mass, p.mass); put(species, p.species); put(gid, p.gid);
    if (film.extent(0) > 0) put(liquid, film);
  }
  index_t n() const { return index_t(radius.extent(0)); }

  SnapshotData<real> snapshot(double time, long step) const {
    SnapshotData<real> s;
    s.time = time;
    s.step = step;
    s.n = int(n());
    s.x = x.data(); s.v = v.data(); s.w = w.data(); s.radius = radius.data();
    s.species = species.data();
    s.id = reinterpret_cast<const std::int64_t*>(gid.data());
    if (liquid.extent(0) == size_t(n())) s.liquid = liquid.data();
    return s;
  }
  KineticEnergy kinetic() const {
    std::vector<real> I(static_cast<size_t>(n()));
    for (index_t i = 0; i < n(); ++i) I[size_t(i)] = real(sphereInertia(mass(i), radius(i)));
    return dem::kineticEnergy(size_t(n()), mass.data(), I.data(), v.data(), w.data());
  }
  double kineticEnergy() const { return kinetic().total(); }

  /// The state as a LAMMPS data file (`final.data`; see writeFinalData).
  void writeData(const std::string& path, const SceneSetup& su, int n_species, const std::string& title) const {
    FinalState st;
    st.n = int(n());
    st.x = x.data();
    st.species = species.data();
    st.v.assign(v.data(), v.data() + 3 * size_t(n()));
    st.w.assign(w.data(), w.data() + 3 * size_t(n()));
    st.radius.assign(radius.data(), radius.data() + size_t(n()));
    st.gid.resize(size_t(n()));
    for (index_t i = 0; i < n(); ++i) st.gid[size_t(i)] = (long long)(gid(i));
    writeFinalData(path, st, su, n_species, title);
  }

 private:
  std::vector<std::int64_t> order_;  ///< row k of the copy = storage index order_[k]
  /// dst row k <- src row order_[k] (dst reallocated when the particle count changed).
  template <class D, class S>
  void put(D& dst, const S& src) {
    const auto s = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), src);
    if (dst.extent(0) != s.extent(0)) dst = Kokkos::create_mirror(src);
    for (size_t k = 0; k < order_.size() && k < s.extent(0); ++k) {
      if constexpr (D::rank == 1) {
        dst(k) = s(size_t(order_[k]));
      } else {
        for (size_t c = 0; c < s.extent(1); ++c) dst(k, c) = s(size_t(order_[k]), c);
      }
    }
  }
};

/// Host views of the particles in the engine's own storage order, for a driver that prescribes the
/// state between steps (the probe). On a host backend they are the engine's arrays themselves.
template <class P>
struct StorageMirror {
  typename decltype(P::x)::HostMirror x;
  typename decltype(P::v)::HostMirror v, w, f, t;
  typename decltype(P::gid)::HostMirror gid;
  explicit StorageMirror(const P& p)
      : x(Kokkos::create_mirror_view(p.x)), v(Kokkos::create_mirror_view(p.v)), w(Kokkos::create_mirror_view(p.w)),
        f(Kokkos::create_mirror_view(p.f)), t(Kokkos::create_mirror_view(p.t)), gid(Kokkos::create_mirror_view(p.gid)) {}
  void pull(const P& p) {
    Kokkos::fence();
    Kokkos::deep_copy(x, p.x); Kokkos::deep_copy(v, p.v); Kokkos::deep_copy(w, p.w);
    Kokkos::deep_copy(f, p.f); Kokkos::deep_copy(t, p.t); Kokkos::deep_copy(gid, p.gid);
  }
  void push(P& p) const {
    Kokkos::deep_copy(p.x, x); Kokkos::deep_copy(p.v, v); Kokkos::deep_copy(p.w, w);
    Kokkos::deep_copy(p.f, f); Kokkos::deep_copy(p.t, t);
  }
  index_t n() const { return index_t(gid.extent(0)); }
};

/// Wall time of the stepping itself: sim.step() calls only (in-loop output excluded), fenced.
class StepTimer {
 public:
  template <class Sim>
  void step(Sim& sim) {
    const auto a = std::chrono::steady_clock::now();
    sim.step();
    Kokkos::fence();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    ++steps_;
  }
  double seconds() const { return seconds_; }
  long steps() const { return steps_; }

 private:
  double seconds_ = 0;
  long steps_ = 0;
};

/// summary.json "timing": the steps this process ran, the stepping loop's wall time and rates.
inline nlohmann::json timingJson(const StepTimer& t, index_t n, int threads, const char* backend) {
  const double ps = double(n) * double(t.steps());
  return {{"steps", t.steps()},
          {"loop_seconds", t.seconds()},
          {"particle_steps_per_second", t.seconds() > 0 ? ps / t.seconds() : 0.0},
          {"ns_per_particle_step", ps > 0 ? 1e9 * t.seconds() / ps : 0.0},
          {"threads", threads},
          {"backend", backend}};
}

/// summary.json "timing.phases": seconds and share of the stepping per phase (src/phase_clock.hpp),
/// and "outside_steps_seconds": the run's wall time not spent in steps (set-up, analysis, output).
template <class Sim>
void addPhaseTimes(nlohmann::json& timing, const Sim& sim, const StepTimer& t, double run_wall) {
  const PhaseClock& c = sim.phases();
  nlohmann::json ph = nlohmann::json::object();
  for (int k = 0; k < PhaseClock::count; ++k)
    ph[PhaseClock::name(k)] = {{"seconds", c.seconds(k)}, {"share", t.seconds() > 0 ? c.seconds(k) / t.seconds() : 0.0},
                               {"ns_per_step", t.steps() > 0 ? 1e9 * c.seconds(k) / double(t.steps()) : 0.0}};
  timing["phases"] = ph;
  timing["phases_total_seconds"] = c.total();
  timing["outside_steps_seconds"] = run_wall - t.seconds();
}

/// summary.json "liquid", with conserved liquid only: where the liquid is at the end (films, pair
/// and wall bridges) and how far the total moved from the sum of the initial films.
template <class Sim>
void addLiquidJson(nlohmann::json& j, const Sim& sim, const InitialState& init) {
  if (!sim.liquid().on()) return;
  double initial = 0;
  for (double v : init.liquid) initial += v;
  const LiquidTotals t = sim.liquidTotals();
  j["liquid"] = {{"initial_m3", initial},
                 {"total_m3", t.total()},
                 {"film_m3", t.film},
                 {"pair_bridges_m3", t.pair_bridges},
                 {"wall_bridges_m3", t.wall_bridges},
                 {"pair_bridges", t.n_pair_bridges},
                 {"wall_bridges", t.n_wall_bridges},
                 {"relative_change", initial > 0 ? (t.total() - initial) / initial : 0.0}};
}

/// summary.json "decomposition", on several ranks: the slabs and each rank's owned particles and
/// ghosts at the end (the ghost count is the per-step communication volume). Collective.
template <class Sim>
void addDecompositionJson(nlohmann::json& j, const Sim& sim) {
  const Decomposition* d = sim.decomposition();
  if (!d) return;
  std::vector<long long> mine{(long long)d->owned(), (long long)d->ghosts()};
  Bytes b(sizeof(long long) * 2);
  std::memcpy(b.data(), mine.data(), b.size());
  nlohmann::json owned = nlohmann::json::array(), ghosts = nlohmann::json::array();
  for (const Bytes& r : d->comm().allGather(b)) {
    long long v[2];
    std::memcpy(v, r.data(), sizeof v);
    owned.push_back(v[0]);
    ghosts.push_back(v[1]);
  }
  j["decomposition"] = {{"ranks", d->comm().size()}, {"communicator", d->comm().describe()},
                        {"axis", std::string(1, "xyz"[d->slabs().axis])}, {"periodic", d->slabs().periodic},
                        {"cuts_m", d->slabs().cut},
                        {"halo_m", d->halo()}, {"owned", owned}, {"ghosts", ghosts}};
}

inline std::string finalTitle(const Scene& scene, long step, double time) {
  char b[96];
  std::snprintf(b, sizeof b, ", step %ld, t = %.17g s", step, time);
  return "final state of " + scene.source + b;
}

/// When to write the periodic checkpoint: every `every` steps (run.checkpoint_interval, simulated
/// time) and/or once `wall_s` seconds of wall clock have passed since the last one
/// (run.checkpoint_wall_interval), whichever comes first. Either may be off (0).
class CheckpointCadence {
 public:
  CheckpointCadence(long every, double wall_s) : every_(every), wall_(wall_s), last_(clock::now()) {}
  bool due(long step) const {
    if (every_ > 0 && step % every_ == 0) return true;
    return wall_ > 0 && std::chrono::duration<double>(clock::now() - last_).count() >= wall_;
  }
  void written() { last_ = clock::now(); }

 private:
  using clock = std::chrono::steady_clock;
  long every_;
  double wall_;
  clock::time_point last_;
};

/// What the long-running drivers (tumbler, box) share around sim.step(): resuming from
/// --resume, the timed and guarded step (a guard's message is extended with the last good
/// snapshot), the checkpoint cadence and the checkpoint-and-stop on SIGINT/SIGTERM.
template <class Sim>
class SteppingLoop {
 public:
  SteppingLoop(Sim& sim, const Scene& scene, const RunOptions& opt, const SnapshotWriter& writer)
      : sim_(sim), scene_(scene), writer_(writer), hook_(opt.hook), path_(opt.out_dir + "/checkpoint.h5"),
        cadence_(scene.run.checkpoint_interval > 0
                     ? std::max(1L, long(std::llround(scene.run.checkpoint_interval / sim.dt())))
                     : 0,
                 scene.run.checkpoint_wall_interval) {
    if (!opt.resume.empty()) {
      sim_.restore(readCheckpoint(opt.resume));
      if (!opt.quiet)
        std::fprintf(stderr, "[dem] resumed from %s at step %ld (t = %.6g s)\n", opt.resume.c_str(), sim_.stepCount(),
                     sim_.time());
    }
    if (opt.comm) decompose(*opt.comm, opt.decomposition, opt.quiet);
  }
  /// One step, timed; GuardError gains the last good snapshot (`last_snap_time`, the writer's last).
  /// An embedding's hook (RunOptions::hook) sees the state before the step.
  void step(double last_snap_time) {
    if (hook_) hook_->atStep(SimView<Sim>(sim_), false);
    try {
      timer_.step(sim_);
    } catch (const GuardError& e) {
      char msg[256];
      std::snprintf(msg, sizeof msg, " The last good snapshot (t = %.6g s) is #%d in %s.", last_snap_time,
                    writer_.count() - 1, writer_.indexPath().c_str());
      throw GuardError(e.what() + std::string(msg));
    }
  }
  /// After step s: the periodic checkpoint when due, and on a signal a checkpoint and Interrupted.
  /// On several ranks both decisions are every rank's (a signal or the wall clock on one rank
  /// stops or checkpoints them all, at the same step).
  void afterStep(long s) {
    const std::uint32_t due = sim_.agree((cadence_.due(s) ? 1u : 0u) | (stopRequested() ? 2u : 0u));
    if (due & 1u) {
      checkpoint();
      cadence_.written();
    }
    if (due & 2u) {
      checkpoint();
      const std::string by = stopSignal() ? "signal " + std::to_string(stopSignal()) : std::string("a signal to another rank");
      throw Interrupted("stopped by " + by + " at step " + std::to_string(s) + "; checkpoint written to " + path_ +
                        "; continue with: dem run --resume " + path_ + " --out NEWDIR");
    }
  }
  const StepTimer& timer() const { return timer_; }
  /// After the run's outputs are written: the embedding's hook sees the final state.
  void finished() {
    if (hook_) hook_->atStep(SimView<Sim>(sim_), true);
  }

 private:
  /// Written in id order (io/id_order.hpp): the file does not depend on how the run stored its
  /// particles, and a resumed run stores them by id and goes on bit for bit.
  void checkpoint() {
    Checkpoint c;
    sim_.saveWhole(c);  // the whole run's, from every rank when decomposed
    c.scene_text = scene_.text;
    writeCheckpoint(path_, inIdOrder(c));
  }
  /// Split the run over the ranks (after a resume: the checkpoint's whole state on every rank).
  void decompose(const Comm& comm, DecompositionOptions d, bool quiet) {
    if (d.axis < 0) {
      // A drum along its axis when each slab is at least three large diameters thick (a thinner
      // slab holds more ghosts than particles of its own), else across the flow (x); a box
      // along its longest axis.
      const Domain& dom = sim_.domain();
      double rmax = 0;
      for (const auto& sp : scene_.species) rmax = std::max(rmax, sp.radius);
      d.axis = 0;
      if (scene_.kind == SceneKind::Tumbler) {
        if (dom.length(2) / comm.size() >= 3 * 2 * rmax) d.axis = 2;
      } else {
        for (int k = 1; k < 3; ++k)
          if (dom.length(k) > dom.length(d.axis)) d.axis = k;
      }
    }
    sim_.decompose(comm, d);
    if (quiet) return;
    const Slabs& sl = sim_.decomposition()->slabs();
    std::string cuts;
    for (const double c : sl.cut) cuts += (cuts.empty() ? "" : ", ") + std::to_string(c);
    std::fprintf(stderr, "[dem] %s: slabs along %c (%s cuts) at [%s] m, halo %.4g m\n", comm.describe().c_str(),
                 "xyz"[d.axis], d.even ? "even" : "weighted", cuts.c_str(), sim_.decomposition()->halo());
  }
  Sim& sim_;
  const Scene& scene_;
  const SnapshotWriter& writer_;
  StepHook* hook_;
  std::string path_;
  CheckpointCadence cadence_;
  StepTimer timer_;
};

/// Progress lines on stderr: steps/s, simulated time, ETA.
class Progress {
 public:
  Progress(long total_steps, double every_s, bool quiet)
      : total_(total_steps), every_(every_s), quiet_(quiet), t0_(clock::now()), last_(t0_) {}
  void update(long step, double sim_time, const std::string& extra = "") {
    const auto now = clock::now();
    if (quiet_ || std::chrono::duration<double>(now - last_).count() < every_) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = step / std::max(el, 1e-9);
    const double eta = (total_ - step) / std::max(rate, 1e-9);
    std::fprintf(stderr, "[dem] step %ld/%ld (%.1f%%)  t = %.4g s  %.3g steps/s  ETA %.0f s%s%s\n", step,
                 total_, 100.0 * step / std::max(total_, 1L), sim_time, rate, eta,
                 extra.empty() ? "" : "  ", extra.c_str());
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - t0_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  long total_;
  double every_;
  bool quiet_;
  clock::time_point t0_, last_;
};

}  // namespace dem

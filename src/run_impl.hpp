// The scene drivers, templated on (backend, model); instantiated by the explicit list in
// src/dispatch.hpp. Host-only: mirrors, analysis, output and progress live here, never in kernels.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "analysis/mixing.hpp"
#include "analysis/phase.hpp"
#include "analysis/stationary.hpp"
#include "output/images.hpp"
#include "output/series.hpp"
#include "output/snapshot_writer.hpp"
#include "run.hpp"
#include "model_factory.hpp"
#include "setup_scene.hpp"
#include "signals.hpp"
#include "simulation.hpp"

namespace dem {

/// Host copy of the particle state, refreshed on demand (I/O and analysis edge only).
template <class Sim>
struct HostState {
  using P = Particles<typename Sim::mem>;
  typename Kokkos::View<double* [3], typename Sim::mem>::HostMirror x;
  typename Kokkos::View<real* [3], typename Sim::mem>::HostMirror v, w, f, t;
  typename Kokkos::View<real*, typename Sim::mem>::HostMirror radius, mass;
  typename Kokkos::View<int*, typename Sim::mem>::HostMirror species;
  typename Kokkos::View<gid_t*, typename Sim::mem>::HostMirror gid;

  explicit HostState(const P& p)
      : x(Kokkos::create_mirror_view(p.x)), v(Kokkos::create_mirror_view(p.v)),
        w(Kokkos::create_mirror_view(p.w)), f(Kokkos::create_mirror_view(p.f)),
        t(Kokkos::create_mirror_view(p.t)), radius(Kokkos::create_mirror_view(p.radius)),
        mass(Kokkos::create_mirror_view(p.mass)), species(Kokkos::create_mirror_view(p.species)),
        gid(Kokkos::create_mirror_view(p.gid)) {}

  void pull(const P& p) {
    Kokkos::fence();
    Kokkos::deep_copy(x, p.x); Kokkos::deep_copy(v, p.v); Kokkos::deep_copy(w, p.w);
    Kokkos::deep_copy(f, p.f); Kokkos::deep_copy(t, p.t); Kokkos::deep_copy(radius, p.radius);
    Kokkos::deep_copy(mass, p.mass); Kokkos::deep_copy(species, p.species); Kokkos::deep_copy(gid, p.gid);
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
      : sim_(sim), scene_(scene), writer_(writer), path_(opt.out_dir + "/checkpoint.h5"),
        cadence_(scene.run.checkpoint_interval > 0
                     ? std::max(1L, long(std::llround(scene.run.checkpoint_interval / sim.dt())))
                     : 0,
                 scene.run.checkpoint_wall_interval) {
    if (opt.resume.empty()) return;
    sim_.restore(readCheckpoint(opt.resume));
    if (!opt.quiet)
      std::fprintf(stderr, "[dem] resumed from %s at step %ld (t = %.6g s)\n", opt.resume.c_str(), sim_.stepCount(),
                   sim_.time());
  }
  /// One step, timed; GuardError gains the last good snapshot (`last_snap_time`, the writer's last).
  void step(double last_snap_time) {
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
  void afterStep(long s) {
    if (cadence_.due(s)) {
      checkpoint();
      cadence_.written();
    }
    if (stopRequested()) {
      checkpoint();
      throw Interrupted("stopped by signal " + std::to_string(stopSignal()) + " at step " + std::to_string(s) +
                        "; checkpoint written to " + path_ + "; continue with: dem run --resume " + path_ +
                        " --out NEWDIR");
    }
  }
  const StepTimer& timer() const { return timer_; }

 private:
  void checkpoint() {
    Checkpoint c;
    sim_.save(c);
    c.scene_text = scene_.text;
    writeCheckpoint(path_, c);
  }
  Sim& sim_;
  const Scene& scene_;
  const SnapshotWriter& writer_;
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

#include "drivers/impact.hpp"  // runImpact (kind = "impact"; uses HostState and Progress above)

namespace dem {

template <class Exec, class Model>
void runTumbler(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  using Sim = Simulation<Exec, Model>;
  Sim sim(su.init, su.domain, su.walls, su.materials, int(scene.species.size()), su.params, buildModel<Model>(scene));
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Sim> hs(sim.particles());
  const double R = su.drum_radius;
  double rmax = 0;
  for (const auto& sp : scene.species) rmax = std::max(rmax, sp.radius);
  const double is_cell = scene.tumbler.segregation_cells > 0 ? scene.tumbler.diameter / scene.tumbler.segregation_cells
                                                             : 3.0 * 2.0 * rmax;
  CsvWriter series(opt.out_dir + "/series.csv",
                   {"time", "revolutions", "kinetic_energy", "contacts", "intensity_of_segregation", "angle_of_repose_deg",
                    "is_li", "lacey_index"});
  const double rev_period = 60.0 / scene.tumbler.rpm;
  std::vector<std::pair<double, double>> is_curve;  // (revolutions, IS) of this run segment
  std::vector<double> is_li_curve;
  double last_is = 0, last_is_li = 0, last_angle = 0;
  auto analyse = [&]() {
    std::vector<double> x(size_t(hs.n())), y(size_t(hs.n())), r(size_t(hs.n()));
    std::vector<int> sp(size_t(hs.n()));
    for (index_t i = 0; i < hs.n(); ++i) { x[i] = hs.x(i, 0); y[i] = hs.x(i, 1); r[i] = hs.radius(i); sp[i] = hs.species(i); }
    const SegregationStats st = segregationStats(x, y, r, sp, R, is_cell);
    last_is = st.is;
    last_is_li = st.is_li;
    last_angle = dynamicAngleOfRepose(x, y, r, R);
    series.row({sim.time(), sim.time() / rev_period, hs.kineticEnergy(), double(sim.contactCount()), last_is, last_angle,
                st.is_li, laceyIndex(st)});
    is_curve.emplace_back(sim.time() / rev_period, last_is);
    is_li_curve.push_back(st.is_li);
  };
  auto draw = [&](const std::string& path) {
    char title[160];
    std::snprintf(title, sizeof title, "t = %.2f s, %.2f rev, IS = %.3f", sim.time(), sim.time() / rev_period, last_is);
    drawDrumCrossSection(path, R, int(hs.n()), hs.x.data(), hs.radius.data(), hs.species.data(), title);
  };
  SteppingLoop<Sim> loop(sim, scene, opt, writer);  // resumes from --resume if given
  hs.pull(sim.particles());
  analyse();
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const double dt = sim.dt();
  const long total = long(std::ceil(su.end_time / dt));
  const long snap_every = scene.run.snapshot_interval > 0 ? std::max(1L, long(std::llround(scene.run.snapshot_interval / dt))) : total;
  const long series_every = scene.run.series_interval > 0 ? std::max(1L, long(std::llround(scene.run.series_interval / dt))) : std::max(1L, total / 100);
  Progress prog(total, opt.progress_seconds, opt.quiet);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] tumbler: %d particles, dt = %.3g s (%.2f of Rayleigh, %.1f steps per collision), %ld steps, %s, %s\n",
                 int(hs.n()), dt, su.timestep.fraction, su.timestep.steps_per_collision, total, Model::name().c_str(),
                 backendName(opt.backend));
  double last_snap_time = sim.time();  // the snapshot just written (after a resume: not t = 0)
  for (long s = sim.stepCount() + 1; s <= total; ++s) {
    loop.step(last_snap_time);
    const bool snap = s % snap_every == 0 || s == total;
    const bool ser = s % series_every == 0 || s == total;
    if (snap || ser) {
      hs.pull(sim.particles());
      if (ser) analyse();
      if (snap) {
        const int k = writer.write(hs.snapshot(sim.time(), sim.stepCount()));
        last_snap_time = sim.time();
        if (scene.run.png_each_snapshot) {
          char name[64];
          std::snprintf(name, sizeof name, "/drum_%06d.png", k);
          draw(opt.out_dir + name);
        }
      }
    }
    loop.afterStep(s);
    char extra[96];
    std::snprintf(extra, sizeof extra, "%.2f rev  IS %.3f", sim.time() / rev_period, last_is);
    prog.update(s, sim.time(), extra);
  }
  draw(opt.out_dir + "/drum.png");
  PlotSeries is_series{"IS (eq. 6.11)", {}, {}};
  for (const auto& [rev, is] : is_curve) { is_series.x.push_back(rev); is_series.y.push_back(is); }
  plotSeries(opt.out_dir + "/segregation.png", "Intensity of segregation", "revolutions", "IS", {is_series});
  const double wall = prog.elapsed();
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "tumbler";
  j["backend"] = backendName(opt.backend);
  j["threads"] = Exec().concurrency();
  j["model"] = Model::name();
  j["particles"] = hs.n();
  j["dt"] = dt;
  j["dt_rayleigh"] = su.timestep.rayleigh;
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["revolutions"] = sim.time() / rev_period;
  j["neighbour_rebuilds"] = sim.rebuilds();
  j["final_intensity_of_segregation"] = last_is;
  j["initial_intensity_of_segregation"] = is_curve.empty() ? 0.0 : is_curve.front().second;
  j["final_intensity_of_segregation_li"] = last_is_li;
  j["dynamic_angle_of_repose_deg"] = last_angle;
  {  // the asymptotic state: block-averaged IS over the last half of this run segment (src/analysis/stationary.hpp)
    std::vector<double> rev, is, isli;
    for (size_t k = 0; k < is_curve.size(); ++k) {
      rev.push_back(is_curve[k].first);
      is.push_back(is_curve[k].second);
      isli.push_back(is_li_curve[k]);
    }
    const double span = rev.empty() ? 0.0 : rev.back() - rev.front();
    if (span > 0) {
      auto stat = [&](const std::vector<double>& v) {
        const WindowStats w = windowStats(rev, v, 0.5 * span, 8);
        return nlohmann::json{{"mean", w.mean}, {"standard_error", w.sem}, {"drift", w.drift},
                              {"drift_standard_error", w.drift_se}, {"samples", w.samples}, {"stationary", w.stationary}};
      };
      j["asymptotic"] = {{"window_revolutions", {rev.back() - 0.5 * span, rev.back()}}, {"blocks", 8},
                         {"intensity_of_segregation", stat(is)}, {"intensity_of_segregation_li", stat(isli)}};
    }
  }
  if (scene.cohesion.capillary || scene.cohesion.van_der_waals || scene.normal == NormalModel::ThorntonNing) {
    try {
      j["phase_prediction"] = nlohmann::json::parse(phase::reportsJson(phase::analyse(scene)));
    } catch (const SceneError& e) {  // e.g. not a binary mixture: say why instead of a prediction
      j["phase_prediction"] = {{"unavailable", e.what()}};
    }
  }
  j["final_contacts"] = sim.contactCount();
  j["final_listed_pairs"] = sim.contacts().n_slots;
  const KineticEnergy ke = hs.kinetic();
  j["kinetic_energy"] = {{"translational", ke.translational}, {"rotational", ke.rotational}};
  j["final_kinetic_energy"] = ke.total();
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = double(hs.n()) * double(sim.stepCount()) / std::max(wall, 1e-9);
  j["timing"] = timingJson(loop.timer(), hs.n(), int(Exec().concurrency()), backendName(opt.backend));
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"series", "series.csv"},
                {"image", "drum.png"}, {"segregation_plot", "segregation.png"}, {"final_data", "final.data"}};
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] done in %.1f s (%.3g particle-steps/s): IS %.3f -> %.3f; outputs in %s/\n", wall,
                 double(j["particle_steps_per_second"]), double(j["initial_intensity_of_segregation"]), last_is,
                 opt.out_dir.c_str());
}

/// kind = "box": particles from a LAMMPS data file, box.steps steps, series of kinetic energy
/// and contacts, snapshots every run.snapshot_interval, checkpoints like the tumbler.
template <class Exec, class Model>
void runBox(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  using Sim = Simulation<Exec, Model>;
  Sim sim(su.init, su.domain, su.walls, su.materials, int(scene.species.size()), su.params, buildModel<Model>(scene));
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Sim> hs(sim.particles());
  CsvWriter series(opt.out_dir + "/series.csv", {"time", "kinetic_energy", "contacts"});
  auto row = [&]() { series.row({sim.time(), hs.kineticEnergy(), double(sim.contactCount())}); };
  SteppingLoop<Sim> loop(sim, scene, opt, writer);  // resumes from --resume if given
  hs.pull(sim.particles());
  row();
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const double dt = sim.dt();
  const long total = long(su.steps);
  const long snap_every =
      scene.run.snapshot_interval > 0 ? std::max(1L, long(std::llround(scene.run.snapshot_interval / dt))) : total;
  const long series_every = scene.run.series_interval > 0
                                ? std::max(1L, long(std::llround(scene.run.series_interval / dt)))
                                : std::max(1L, total / 100);
  Progress prog(total, opt.progress_seconds, opt.quiet);
  if (!opt.quiet)
    std::fprintf(stderr,
                 "[dem] box: %d particles from %s, periodic %c%c%c, dt = %.3g s (%.3g of Rayleigh, %.1f steps per "
                 "collision), %ld steps, %s, %s\n",
                 int(hs.n()), scene.initial.lammps_data.c_str(), scene.box.periodic[0] ? 'x' : '-',
                 scene.box.periodic[1] ? 'y' : '-', scene.box.periodic[2] ? 'z' : '-', dt, su.timestep.fraction,
                 su.timestep.steps_per_collision, total, Model::name().c_str(), backendName(opt.backend));
  double last_snap_time = sim.time();
  for (long s = sim.stepCount() + 1; s <= total; ++s) {
    loop.step(last_snap_time);
    const bool snap = s % snap_every == 0 || s == total;
    const bool ser = s % series_every == 0 || s == total;
    if (snap || ser) {
      hs.pull(sim.particles());
      if (ser) row();
      if (snap) {
        writer.write(hs.snapshot(sim.time(), sim.stepCount()));
        last_snap_time = sim.time();
      }
    }
    loop.afterStep(s);
    prog.update(s, sim.time());
  }
  hs.pull(sim.particles());
  const double wall = prog.elapsed();
  const KineticEnergy ke = hs.kinetic();
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "box";
  j["lammps_data"] = scene.initial.lammps_data;
  j["backend"] = backendName(opt.backend);
  j["threads"] = Exec().concurrency();
  j["model"] = Model::name();
  j["particles"] = hs.n();
  j["periodic"] = scene.box.periodic;
  j["box"] = {{"lo", {su.domain.lo[0], su.domain.lo[1], su.domain.lo[2]}},
              {"hi", {su.domain.hi[0], su.domain.hi[1], su.domain.hi[2]}}};
  j["dt"] = dt;
  j["dt_rayleigh"] = su.timestep.rayleigh;
  j["dt_fraction"] = su.timestep.fraction;
  j["steps_per_collision"] = su.timestep.steps_per_collision;
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["neighbour_rebuilds"] = sim.rebuilds();
  j["final_contacts"] = sim.contactCount();
  j["final_listed_pairs"] = sim.contacts().n_slots;
  j["kinetic_energy"] = {{"translational", ke.translational}, {"rotational", ke.rotational}};
  j["final_kinetic_energy"] = ke.total();
  j["wall_seconds"] = wall;
  j["timing"] = timingJson(loop.timer(), hs.n(), int(Exec().concurrency()), backendName(opt.backend));
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"series", "series.csv"},
                {"final_data", "final.data"}};
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] box done: %ld steps in %.3g s of stepping (%.3g particle-steps/s, %.3g ns per particle-step); outputs in %s/\n",
                 loop.timer().steps(), loop.timer().seconds(), double(j["timing"]["particle_steps_per_second"]),
                 double(j["timing"]["ns_per_particle_step"]), opt.out_dir.c_str());
}

/// Run `scene` with the (Exec, Model) instantiation.
template <class Exec, class Model>
void runWith(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  if (scene.kind == SceneKind::Impact) runImpact<Exec, Model>(scene, su, opt);
  else if (scene.kind == SceneKind::Box) runBox<Exec, Model>(scene, su, opt);
  else runTumbler<Exec, Model>(scene, su, opt);
}

}  // namespace dem

// The scene drivers, templated on (backend, model); instantiated by the explicit list in
// src/dispatch.hpp. Host-only: mirrors, analysis, output and progress live here, never in kernels.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis.hpp"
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

template <class Exec, class Model>
void runImpact(const Scene& scene, const SceneSetup& su, const RunOptions& opt) {
  Simulation<Exec, Model> sim(su.init, su.domain, su.walls, su.materials, int(scene.species.size()), su.params,
                              buildModel<Model>(scene));
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Simulation<Exec, Model>> hs(sim.particles());
  hs.pull(sim.particles());
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));

  const bool plane = scene.impact.target == "plane";
  const index_t ip = plane ? 0 : 1;  // projectile index (gids are stable: look up by gid)
  auto find = [&](gid_t g) { for (index_t i = 0; i < hs.n(); ++i) if (hs.gid(i) == g) return i; return index_t(0); };
  // Relative normal/tangential kinematics of the projectile w.r.t. the target at its contact point.
  struct Kin { Vec3 n; double overlap, vn, vt_centre, vt_cp, wz; };
  auto kin = [&]() {
    const index_t a = find(gid_t(ip));
    Kin k{};
    const Vec3 xa = {real(hs.x(a, 0)), real(hs.x(a, 1)), real(hs.x(a, 2))};
    Vec3 n, vrel;
    double ra = hs.radius(a), dist;
    Vec3 va = {hs.v(a, 0), hs.v(a, 1), hs.v(a, 2)}, wa = {hs.w(a, 0), hs.w(a, 1), hs.w(a, 2)};
    Vec3 vb = zero3(), wb = zero3();
    double rb = 0;
    if (plane) {
      n = {0, -1, 0};
      dist = xa.y;
    } else {
      const index_t b = find(0);
      const Vec3 xb = {real(hs.x(b, 0)), real(hs.x(b, 1)), real(hs.x(b, 2))};
      dist = norm(xb - xa);
      n = (xb - xa) / real(dist);
      vb = {hs.v(b, 0), hs.v(b, 1), hs.v(b, 2)};
      wb = {hs.w(b, 0), hs.w(b, 1), hs.w(b, 2)};
      rb = hs.radius(b);
    }
    k.n = n;
    k.overlap = ra + rb - dist;
    const Vec3 vr = va - vb;
    k.vn = dot(vr, n);  // > 0 approaching
    const Vec3 tdir = {1, 0, 0};  // the impact plane is x-y; tangential direction +x
    k.vt_centre = dot(vr, tdir);
    vrel = vr + cross(wa, real(ra) * n) - cross(wb, real(-rb) * n);
    k.vt_cp = dot(vrel, tdir);
    k.wz = wa.z;
    return k;
  };
  const Kin before = kin();
  std::vector<double> curve;  // overlap, force
  double max_overlap = 0, max_force = 0, t_start = -1, t_end = -1;
  const long total = long(std::ceil(su.end_time / sim.dt()));
  Progress prog(total, opt.progress_seconds, opt.quiet);
  bool separated = false;
  long s = 0;
  for (; s < total; ++s) {
    sim.step();
    hs.pull(sim.particles());
    const Kin k = kin();
    const index_t a = find(gid_t(ip));
    const Vec3 fa = {hs.f(a, 0), hs.f(a, 1), hs.f(a, 2)};
    const Vec3 g = {real(scene.run.gravity[0]), real(scene.run.gravity[1]), real(scene.run.gravity[2])};
    const double Fn = -dot(fa - real(hs.mass(a)) * g, k.n);
    if (k.overlap > 0) {
      if (t_start < 0) t_start = sim.time();
      curve.push_back(k.overlap);
      curve.push_back(Fn);
      max_overlap = std::max(max_overlap, k.overlap);
      max_force = std::max(max_force, Fn);
    } else if (t_start >= 0 && t_end < 0) {
      t_end = sim.time();
      separated = true;
    }
    prog.update(s + 1, sim.time());
    if (stopRequested())  // impact runs last seconds: no checkpoint, just a clean stop
      throw Interrupted("stopped by signal " + std::to_string(stopSignal()) + " at step " + std::to_string(s + 1) +
                        "; impact runs are not checkpointed (they last seconds): run the scene again");
    if (separated && sim.time() > t_end + 0.1 * (t_end - t_start)) break;
  }
  const Kin after = kin();
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  writer.writeTable("impact/force_overlap", curve, 2, {"overlap", "force"});
  if (curve.size() >= 4) {  // the force-displacement curve as a picture (the source's figs. 33-35)
    PlotSeries fo{Model::name(), {}, {}};
    for (size_t k = 0; k + 1 < curve.size(); k += 2) {
      fo.x.push_back(curve[k]);
      fo.y.push_back(curve[k + 1]);
    }
    PlotOptions po;
    po.markers = false;
    plotSeries(opt.out_dir + "/force_overlap.png", "Normal force against overlap", "overlap [m]", "normal force [N]",
               {fo}, po);
  }
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "impact";
  j["backend"] = backendName(opt.backend);
  j["model"] = Model::name();
  j["dt"] = sim.dt();
  j["steps"] = sim.stepCount();
  j["impact_speed"] = scene.impact.speed;
  j["separated"] = separated;
  j["restitution_normal"] = separated ? -after.vn / before.vn : 0.0;
  auto ratio = [](double a, double b) { return std::abs(b) > 0 ? a / b : 0.0; };
  j["restitution_tangential"] = {{"contact_point", ratio(after.vt_cp, before.vt_cp)},
                                 {"centre", ratio(after.vt_centre, before.vt_centre)}};
  j["rebound_angular_velocity"] = after.wz;
  j["contact_duration"] = separated ? t_end - t_start : sim.time() - std::max(t_start, 0.0);
  j["max_overlap"] = max_overlap;
  j["max_normal_force"] = max_force;
  j["wall_seconds"] = prog.elapsed();
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"final_data", "final.data"}};
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] impact done: e_n = %.4f, contact %.3g s, max overlap %.3g m -> %s/summary.json\n",
                 double(j["restitution_normal"]), double(j["contact_duration"]), max_overlap, opt.out_dir.c_str());
}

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
                   {"time", "revolutions", "kinetic_energy", "contacts", "intensity_of_segregation", "angle_of_repose_deg"});
  const double rev_period = 60.0 / scene.tumbler.rpm;
  std::vector<std::pair<double, double>> is_curve;
  double last_is = 0, last_angle = 0;
  auto analyse = [&]() {
    std::vector<double> x(size_t(hs.n())), y(size_t(hs.n())), r(size_t(hs.n()));
    std::vector<int> sp(size_t(hs.n()));
    for (index_t i = 0; i < hs.n(); ++i) { x[i] = hs.x(i, 0); y[i] = hs.x(i, 1); r[i] = hs.radius(i); sp[i] = hs.species(i); }
    last_is = intensityOfSegregation(x, y, r, sp, R, is_cell);
    last_angle = dynamicAngleOfRepose(x, y, r, R);
    series.row({sim.time(), sim.time() / rev_period, hs.kineticEnergy(), double(sim.contactCount()), last_is, last_angle});
    is_curve.emplace_back(sim.time() / rev_period, last_is);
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
  j["dynamic_angle_of_repose_deg"] = last_angle;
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

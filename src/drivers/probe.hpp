// The pair probe driver (kind = "probe"): a moving particle driven kinematically along a
// prescribed path of separation (and tangential displacement) against a fixed particle or a plane
// wall, recording the contact force of the scene's model at each configuration. Host-only (the
// path, the mirrors, the analysis, output); the kernels are the Simulation's. docs/probe.md.
//
// Kinematics. Before each step both bodies are put where the path was at the previous step, with
// the velocity that carries the moving one to the path's next point in one step, v = (X_{n+1} -
// X_n)/dt, no spin, and zero force and torque; the step's first half kick then adds nothing and
// its drift lands exactly on X_{n+1}, where the force pass evaluates the model with v (the path's
// velocity: damping and lubrication read it). The force on the moving particle after the step is
// the contact force at that configuration (gravity is off: the gather adds nothing else). The
// second half kick is overwritten before the next step: nothing the forces do moves the bodies.
//
// Frame (src/scene/probe_setup.hpp): the moving particle sits above its partner along +y. With a
// plane partner (y = 0, normal +y) the tangential displacement u moves it along +x. With a
// particle partner (centred at the origin) it moves on the circle of the current centre distance
// D, at the angle phi (phi advances by du/D), so that u displaces the contact point by exactly du
// without changing the overlap. The tangential force is measured along the circle's tangent.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/probe.hpp"
#include "drivers/common.hpp"
#include "model_factory.hpp"
#include "output/probe_figures.hpp"
#include "output/series.hpp"
#include "output/snapshot_writer.hpp"
#include "run.hpp"
#include "setup_scene.hpp"
#include "signals.hpp"
#include "simulation.hpp"

namespace dem {

template <class Exec>
void runProbe(const Scene& scene, const SceneSetup& su, const RunOptions& opt, const SimulationFactory<Exec>& make) {
  const ProbeSpec& ps = scene.probe;
  const bool plane = ps.partner == "plane";
  const int ns = int(scene.species.size());
  const double ra = scene.species[size_t(ps.species)].radius;
  const double rb = plane ? 0.0 : scene.species[size_t(ps.partner_species)].radius;
  const PairInfo pair = plane ? PairInfo{ps.species, ns, real(ra), real(0)}
                              : PairInfo{ps.species, ps.partner_species, real(ra), real(rb)};
  const std::unique_ptr<SimulationApi<Exec>> owned = make(scene, su, ns);
  SimulationApi<Exec>& sim = *owned;
  const std::string model_name = sim.modelName();
  const double range = sim.range(pair);  // the laws' own bound: what the contact detection uses too
  const double dt = su.params.dt;
  checkProbeSpeeds(scene, dt, range);  // before any output: a refused path writes nothing

  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<SimulationApi<Exec>> hs(sim.particles());
  hs.pull(sim.particles(), sim.liquid().film());
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));

  const gid_t g_move = plane ? gid_t(0) : gid_t(1);
  auto find = [&](gid_t g) { for (index_t i = 0; i < hs.n(); ++i) if (hs.gid(i) == g) return i; return index_t(0); };
  const ProbePath path(ps);
  const long total = std::max(1L, long(std::ceil(path.duration() / dt - 1e-9)));
  const long stride = std::max(1L, long(std::ceil(double(total) / double(ps.samples))));

  // The moving particle's centre for a path point (phi: the angle on the partner, particle only).
  double phi = 0;
  auto centre = [&](const ProbePath::Point& q, double ph, double X[3]) {
    if (plane) {
      X[0] = q.u; X[1] = ra + q.gap; X[2] = 0;
    } else {
      const double D = ra + rb + q.gap;
      X[0] = D * std::sin(ph); X[1] = D * std::cos(ph); X[2] = 0;
    }
  };
  ProbePath::Point prev = path.at(0.0);
  double Xp[3];
  centre(prev, phi, Xp);

  std::vector<ProbeSample> samples, rows;
  samples.reserve(size_t(total));
  Progress prog(total, opt.progress_seconds, opt.quiet);
  auto& P = sim.particles();
  StorageMirror<Particles<typename Exec::memory_space>> px(P);
  for (long s = 1; s <= total; ++s) {
    const ProbePath::Point cur = path.at(double(s) * dt);
    if (!plane) phi += (cur.u - prev.u) / (ra + rb + cur.gap);
    double X[3];
    centre(cur, phi, X);
    // Prescribe the state in the engine's storage order (hs is a copy in id order).
    px.pull(P);
    for (index_t i = 0; i < px.n(); ++i) {
      const bool moving = px.gid(i) == g_move;
      for (int k = 0; k < 3; ++k) {
        px.x(i, k) = moving ? Xp[k] : (plane ? px.x(i, k) : 0.0);
        px.v(i, k) = moving ? real((X[k] - Xp[k]) / dt) : real(0);
        px.w(i, k) = real(0);
        px.f(i, k) = real(0);
        px.t(i, k) = real(0);
      }
    }
    px.push(P);
    sim.step();
    hs.pull(P);

    // The measured configuration and the force on the moving particle.
    const index_t a = find(g_move);
    const Vec3 xa = {real(hs.x(a, 0)), real(hs.x(a, 1)), real(hs.x(a, 2))};
    Vec3 n = {0, -1, 0}, tdir = {1, 0, 0};
    double gap = hs.x(a, 1) - ra;
    if (!plane) {
      const index_t b = find(0);
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (hs.x(b, k) - hs.x(a, k)) * (hs.x(b, k) - hs.x(a, k));
      const double d = std::sqrt(d2);
      const Vec3 xb = {real(hs.x(b, 0)), real(hs.x(b, 1)), real(hs.x(b, 2))};
      n = (xb - xa) / real(d);
      gap = d - ra - rb;
      tdir = {real(std::cos(phi)), real(-std::sin(phi)), real(0)};
    }
    const Vec3 f = {hs.f(a, 0), hs.f(a, 1), hs.f(a, 2)};
    const bool acting = f.x != real(0) || f.y != real(0) || f.z != real(0);
    samples.push_back({sim.time(), cur.phase, gap, cur.u, -double(dot(f, n)), -double(dot(f, tdir)), acting});
    if (s % stride == 0 || s == total) rows.push_back(samples.back());
    prev = cur;
    for (int k = 0; k < 3; ++k) Xp[k] = X[k];
    prog.update(s, sim.time());
    if (stopRequested())  // probe runs are short: no checkpoint, just a clean stop
      throw Interrupted("stopped by signal " + std::to_string(stopSignal()) + " at step " + std::to_string(s) +
                        "; probe runs are not checkpointed: run the scene again");
  }
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));

  // probe.csv, the HDF5 tables, the figures.
  {
    CsvWriter csv(opt.out_dir + "/probe.csv", {"time", "phase", "gap", "tangential_displacement", "normal_force",
                                               "tangential_force"});
    for (const ProbeSample& r : rows) csv.row({r.time, double(int(r.phase)), r.gap, r.u, r.Fn, r.Ft});
  }
  const char* cols[] = {"time", "phase", "gap", "tangential_displacement", "normal_force", "tangential_force"};
  for (int c = 0; c < 6; ++c) {
    std::vector<double> col;
    col.reserve(rows.size());
    for (const ProbeSample& r : rows)
      col.push_back(c == 0 ? r.time : c == 1 ? double(int(r.phase)) : c == 2 ? r.gap : c == 3 ? r.u : c == 4 ? r.Fn : r.Ft);
    writer.writeTable(std::string("probe/") + cols[c], col, 1, {cols[c]});
  }
  const bool loop = ps.tangential_displacement > 0;
  const std::vector<std::string> figures = drawProbeFigures(opt.out_dir, rows, model_name, loop);

  const ProbeAnalysis an = analyzeProbe(samples);
  auto opt_json = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "probe";
  j["backend"] = backendName(opt.backend);
  j["model"] = model_name;
  j["dt"] = sim.dt();
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["interaction_range"] = range;
  j["path"] = {{"partner", ps.partner},
               {"species", scene.species[size_t(ps.species)].name},
               {"partner_species", plane ? nlohmann::json(nullptr) : nlohmann::json(scene.species[size_t(ps.partner_species)].name)},
               {"start_gap", ps.start_gap},
               {"max_overlap", ps.max_overlap > 0 ? nlohmann::json(ps.max_overlap) : nlohmann::json(nullptr)},
               {"min_gap", ps.min_gap >= 0 ? nlohmann::json(ps.min_gap) : nlohmann::json(nullptr)},
               {"approach_speed", ps.approach_speed},
               {"hold_time", ps.hold_time},
               {"tangential_displacement", ps.tangential_displacement},
               {"tangential_speed", ps.tangential_speed},
               {"retract_speed", ps.retract_speed},
               {"retract_gap", ps.retract_gap},
               {"duration", path.duration()}};
  const ProbeResolution res = probeResolution(ps, range);
  j["resolution"] = {{"normal_step", ps.approach_speed * dt}, {"retract_step", ps.retract_speed * dt},
                     {"normal_limit", res.normal}, {"normal_basis", res.normal_basis},
                     {"tangential_step", ps.tangential_speed * dt}, {"tangential_limit", res.tangential}};
  j["max_attraction"] = opt_json(an.max_attraction);
  j["max_attraction_gap"] = opt_json(an.max_attraction_gap);
  j["pull_off_force"] = opt_json(an.pull_off_force);
  j["pull_off_gap"] = opt_json(an.pull_off_gap);
  j["rupture_gap"] = opt_json(an.rupture_gap);
  j["rupture_gap_last_acting"] = opt_json(an.rupture_gap_last_acting);
  j["max_normal_force"] = an.max_normal_force;
  j["max_overlap"] = an.max_overlap;
  j["rows"] = rows.size();
  j["wall_seconds"] = prog.elapsed();
  hs.writeData(opt.out_dir + "/final.data", su, ns, finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"csv", "probe.csv"}, {"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"},
                {"tables", "particles.h5:/probe"}, {"final_data", "final.data"}};
  for (const std::string& fig : figures) j["files"][fig.substr(0, fig.find('.')) + "_plot"] = fig;
  j["accuracy"] = accuracyReport(scene, su.timestep.fraction);  // what these settings cost (issue 14)
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet) {
    auto txt = [](const std::optional<double>& v) {
      char b[40];
      std::snprintf(b, sizeof b, "%.6g", v ? *v : 0.0);
      return v ? std::string(b) : std::string("none");
    };
    std::fprintf(stderr, "[dem] probe done (%s, %ld steps): max attraction %s N, pull-off %s N, rupture gap %s m -> %s/summary.json\n",
                 model_name.c_str(), sim.stepCount(), txt(an.max_attraction).c_str(), txt(an.pull_off_force).c_str(),
                 txt(an.rupture_gap).c_str(), opt.out_dir.c_str());
  }
}

}  // namespace dem

// The rotating-drum driver (kind = "tumbler"), templated on the backend (the model is behind
// SimulationApi, src/simulation_api.hpp): insertion or a data file, the stepping loop, in-loop
// analysis (IS, Lacey, angle of repose, radial profile), snapshots, the end-of-run pictures and
// summary.json. Host only; instantiated through src/run_impl.hpp.
//
// Observables beside IS, at every series row (series.csv) and in summary.json:
// - drum_torque_Nm: the torque about +z (the drum axis) that the drive must apply to keep the drum
//   turning, = minus the torque of the particles on the drum wall, summed over the particles'
//   wall contacts of the step before the row (Simulation::recordWallLoads, in particle-id order:
//   bitwise the same on every backend). Positive when the bed resists the rotation (rolling bed:
//   about g * sum m_i x_i for a counter-clockwise drum). power_W = drum_torque_Nm * omega, the
//   power draw of the drive. NaN in the first row (its forces were computed before recording).
// - flowing_layer_thickness_m, surface_velocity_m_s: src/analysis/flow.hpp, depth bins and strip
//   half-width of one large diameter.
// - interacting_pairs: Simulation::interactingCount() (pairs with a non-zero force).
// Run until stationary (tumbler.until_stationary): see docs/scene-format.md and the loop below.
#pragma once
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis.hpp"
#include "analysis/flow.hpp"
#include "analysis/mixing.hpp"
#include "analysis/phase.hpp"
#include "analysis/profile.hpp"
#include "analysis/stationary.hpp"
#include "drivers/common.hpp"

namespace dem {

template <class Exec>
void runTumbler(const Scene& scene, const SceneSetup& su, const RunOptions& opt, const SimulationFactory<Exec>& make) {
  using Sim = SimulationApi<Exec>;
  const std::unique_ptr<SimulationApi<Exec>> owned = make(scene, su, int(scene.species.size()));
  SimulationApi<Exec>& sim = *owned;
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Sim> hs(sim.particles());
  const double R = su.drum_radius;
  double rmax = 0;
  for (const auto& sp : scene.species) rmax = std::max(rmax, sp.radius);
  const double is_cell = scene.tumbler.segregation_cells > 0 ? scene.tumbler.diameter / scene.tumbler.segregation_cells
                                                             : 3.0 * 2.0 * rmax;
  CsvWriter series(opt.out_dir + "/series.csv",
                   {"time", "revolutions", "kinetic_energy", "contacts", "intensity_of_segregation", "angle_of_repose_deg",
                    "is_li", "lacey_index", "drum_torque_Nm", "power_W", "flowing_layer_thickness_m",
                    "surface_velocity_m_s", "interacting_pairs"});
  const double rev_period = 60.0 / scene.tumbler.rpm;
  std::vector<std::pair<double, double>> is_curve;  // (revolutions, IS) of this run segment
  std::vector<double> is_li_curve;
  // Radial segregation: small-species concentration against distance from the centre of circulation.
  int small_species = 0;
  for (size_t k = 0; k < scene.species.size(); ++k)
    if (scene.species[k].radius < scene.species[size_t(small_species)].radius) small_species = int(k);
  CsvWriter profile_csv(opt.out_dir + "/radial_profile.csv", {"revolutions", "distance_m", "small_concentration", "particles"});
  std::vector<std::pair<double, RadialProfile>> profiles;
  double last_is = 0, last_is_li = 0, last_angle = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double omega = double(sim.walls().drum.omega);
  // Drum torque, power, flowing layer, surface velocity per series row (aligned with is_curve).
  std::vector<double> torque_curve, power_curve, thickness_curve, usurf_curve;
  double last_torque = nan, last_power = nan, last_thickness = nan, last_usurf = nan;
  long last_interacting = 0;
  auto analyse = [&]() {
    std::vector<double> x(size_t(hs.n())), y(size_t(hs.n())), r(size_t(hs.n())), vx(size_t(hs.n())), vy(size_t(hs.n()));
    std::vector<int> sp(size_t(hs.n()));
    for (index_t i = 0; i < hs.n(); ++i) {
      x[i] = hs.x(i, 0); y[i] = hs.x(i, 1); r[i] = hs.radius(i); sp[i] = hs.species(i);
      vx[i] = double(hs.v(i, 0)); vy[i] = double(hs.v(i, 1));
    }
    const SegregationStats st = segregationStats(x, y, r, sp, R, is_cell);
    last_is = st.is;
    last_is_li = st.is_li;
    last_angle = dynamicAngleOfRepose(x, y, r, R);
    last_torque = sim.wallLoadsRecorded() && sim.walls().has_drum ? -sim.wallLoads().back().torque_z : nan;
    last_power = last_torque * omega;
    const FlowProfile fp = flowProfile(x, y, vx, vy, r, R, omega, 2.0 * rmax, 2.0 * rmax);
    last_thickness = fp.thickness;
    last_usurf = fp.surface_velocity;
    last_interacting = long(sim.interactingCount());
    series.row({sim.time(), sim.time() / rev_period, hs.kineticEnergy(), double(sim.contactCount()), last_is, last_angle,
                st.is_li, laceyIndex(st), last_torque, last_power, last_thickness, last_usurf, double(last_interacting)});
    is_curve.emplace_back(sim.time() / rev_period, last_is);
    is_li_curve.push_back(st.is_li);
    torque_curve.push_back(last_torque);
    power_curve.push_back(last_power);
    thickness_curve.push_back(last_thickness);
    usurf_curve.push_back(last_usurf);
    const RadialProfile rp = radialProfile(x, y, r, sp, R, small_species, 2.0 * rmax);
    for (size_t k = 0; rp.ok && k < rp.r_mid.size(); ++k)
      if (rp.count[k] > 0) profile_csv.row({sim.time() / rev_period, rp.r_mid[k], rp.c_small[k], double(rp.count[k])});
    profiles.emplace_back(sim.time() / rev_period, rp);
  };
  auto draw = [&](const std::string& path) {
    char title[160];
    std::snprintf(title, sizeof title, "t = %.2f s, %.2f rev, IS = %.3f", sim.time(), sim.time() / rev_period, last_is);
    drawDrumCrossSection(path, R, int(hs.n()), hs.x.data(), hs.radius.data(), hs.species.data(), title);
  };
  SteppingLoop<Sim> loop(sim, scene, opt, writer);  // resumes from --resume if given
  hs.pull(sim);
  analyse();
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const double dt = sim.dt();
  const long total = long(std::ceil(su.end_time / dt));  // tumbler.revolutions
  // Run until stationary: past `total`, every half revolution (steps counted from t = 0, so a
  // resumed run checks at the same steps), stop when the IS (Li) series of this run segment is
  // stationary over the last half of it (windowStats, 8 blocks), or at the cap.
  const bool until = scene.tumbler.until_stationary;
  const long cap = until ? std::max(total, long(std::ceil(scene.tumbler.max_revolutions * rev_period / dt))) : total;
  const long half_rev = std::max(1L, long(std::llround(0.5 * rev_period / dt)));
  auto isCheckStep = [&](long s) { return until && s >= total && ((s - total) % half_rev == 0 || s == cap); };
  auto stationaryNow = [&]() {
    if (is_curve.size() < 2) return false;
    const double span = is_curve.back().first - is_curve.front().first;
    if (!(span > 0)) return false;
    std::vector<double> rev;
    for (const auto& c : is_curve) rev.push_back(c.first);
    return windowStats(rev, is_li_curve, 0.5 * span, 8).stationary;
  };
  std::string stopped_because = until ? "max_revolutions" : "revolutions";
  const long snap_every = scene.run.snapshot_interval > 0 ? std::max(1L, long(std::llround(scene.run.snapshot_interval / dt))) : total;
  const long series_every = scene.run.series_interval > 0 ? std::max(1L, long(std::llround(scene.run.series_interval / dt))) : std::max(1L, total / 100);
  Progress prog(cap, opt.progress_seconds, opt.quiet);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] tumbler: %d particles, dt = %.3g s (%.2f of Rayleigh, %.1f steps per collision), %ld steps, %s, %s\n",
                 int(hs.n()), dt, su.timestep.fraction, su.timestep.steps_per_collision, total, sim.modelName().c_str(),
                 backendName(opt.backend));
  double last_snap_time = sim.time();  // the snapshot just written (after a resume: not t = 0)
  for (long s = sim.stepCount() + 1; s <= cap; ++s) {
    const bool check = isCheckStep(s);
    bool last = s == cap;
    const bool ser = s % series_every == 0 || s == total || check || last;
    sim.recordWallLoads(ser);  // the wall loads of this step's force pass, for the row
    loop.step(last_snap_time);
    bool snap = s % snap_every == 0 || s == total || last;
    if (snap || ser) {
      hs.pull(sim);
      if (ser) analyse();
      if (check && stationaryNow()) {
        stopped_because = "stationary";
        last = snap = true;
      }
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
    if (last) break;
  }
  sim.recordWallLoads(false);
  draw(opt.out_dir + "/drum.png");
  PlotSeries is_series{"IS (eq. 6.11)", {}, {}};
  for (const auto& [rev, is] : is_curve) { is_series.x.push_back(rev); is_series.y.push_back(is); }
  plotSeries(opt.out_dir + "/segregation.png", "Intensity of segregation", "revolutions", "IS", {is_series});
  if (!profiles.empty()) {  // the first profile against the mean over the last half of the run
    const double rev_end = profiles.back().first, rev_from = 0.5 * (profiles.front().first + rev_end);
    PlotSeries first{"at " + std::to_string(profiles.front().first).substr(0, 4) + " rev", {}, {}};
    PlotSeries late{"mean over the last half", {}, {}};
    const RadialProfile& p0 = profiles.front().second;
    for (size_t k = 0; p0.ok && k < p0.r_mid.size(); ++k)
      if (p0.count[k] >= 5) { first.x.push_back(p0.r_mid[k] * 1e3); first.y.push_back(p0.c_small[k]); }
    std::vector<double> sum, n;
    for (const auto& [rev, p] : profiles) {
      if (rev < rev_from || !p.ok) continue;
      sum.resize(std::max(sum.size(), p.r_mid.size()), 0.0);
      n.resize(sum.size(), 0.0);
      for (size_t k = 0; k < p.r_mid.size(); ++k)
        if (p.count[k] >= 5) { sum[k] += p.c_small[k]; n[k] += 1; }
    }
    for (size_t k = 0; k < sum.size(); ++k)
      if (n[k] > 0) { late.x.push_back((k + 0.5) * 2.0 * rmax * 1e3); late.y.push_back(sum[k] / n[k]); }
    plotSeries(opt.out_dir + "/radial_profile.png", "Small species against distance from the centre of circulation",
               "distance [mm]", "small-species volume concentration", {first, late});
  }
  const double wall = prog.elapsed();
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "tumbler";
  j["backend"] = backendName(opt.backend);
  j["threads"] = Exec().concurrency();
  j["model"] = sim.modelName();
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
  j["stopped_because"] = stopped_because;
  j["until_stationary"] = until;
  if (until) j["max_revolutions"] = scene.tumbler.max_revolutions;
  j["final_drum_torque_Nm"] = last_torque;
  j["final_power_W"] = last_power;
  j["drum_omega_rad_s"] = omega;
  j["final_flowing_layer_thickness_m"] = last_thickness;
  j["final_surface_velocity_m_s"] = last_usurf;
  j["final_interacting_pairs"] = last_interacting;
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
                         {"intensity_of_segregation", stat(is)}, {"intensity_of_segregation_li", stat(isli)},
                         {"drum_torque_Nm", stat(torque_curve)}, {"power_W", stat(power_curve)},
                         {"flowing_layer_thickness_m", stat(thickness_curve)},
                         {"surface_velocity_m_s", stat(usurf_curve)}};
    }
  }
  if (scene.cohesion.capillary || scene.cohesion.van_der_waals || adhesiveNormal(scene)) {
    try {
      j["phase_prediction"] = nlohmann::json::parse(phase::reportsJson(phase::analyse(scene)));
    } catch (const SceneError& e) {  // e.g. not a binary mixture: say why instead of a prediction
      j["phase_prediction"] = {{"unavailable", e.what()}};
    }
  }
  j["final_contacts"] = sim.contactCount();
  j["final_listed_pairs"] = sim.listedPairs();
  const KineticEnergy ke = hs.kinetic();
  j["kinetic_energy"] = {{"translational", ke.translational}, {"rotational", ke.rotational}};
  j["final_kinetic_energy"] = ke.total();
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = double(hs.n()) * double(sim.stepCount()) / std::max(wall, 1e-9);
  j["timing"] = timingJson(loop.timer(), hs.n(), int(Exec().concurrency()), backendName(opt.backend));
  addPhaseTimes(j["timing"], sim, loop.timer(), wall);
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"series", "series.csv"},
                {"image", "drum.png"}, {"segregation_plot", "segregation.png"}, {"final_data", "final.data"},
                {"radial_profile", "radial_profile.csv"}, {"radial_profile_plot", "radial_profile.png"}};
  addLiquidJson(j, sim, su.init);
  addDecompositionJson(j, sim);
  j["accuracy"] = accuracyReport(scene, su.timestep.fraction);  // what these settings cost (issue 14)
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] done in %.1f s (%.3g particle-steps/s): IS %.3f -> %.3f; outputs in %s/\n", wall,
                 double(j["particle_steps_per_second"]), double(j["initial_intensity_of_segregation"]), last_is,
                 opt.out_dir.c_str());
  loop.finished();
}

}  // namespace dem

// The annular shear cell driver (kind = "shear_cell"), templated on the backend (the model is
// behind SimulationApi, src/simulation_api.hpp): the bed between a fixed rough floor and a rough
// lid that floats under its load and moves streamwise (src/scene/shear_cell_setup.hpp builds it;
// Simulation integrates the lid, BodyParams).
// Host only; instantiated through src/run_impl.hpp.
//
// Stresses (series.csv, summary.json), each the mean over the steps since the previous row
// (every step's body loads are summed in particle-id order, bitwise the same on every backend):
//   lid_normal_stress_Pa   = F_lid,y / A      (the particles push the lid up)
//   lid_shear_stress_Pa    = -F_lid,x / A     (they resist its motion)
//   floor_normal_stress_Pa = -F_floor,y / A
//   floor_shear_stress_Pa  = F_floor,x / A
//   side_shear_stress_Pa   = (F_side0,x + F_side1,x) / A   (the drag of the side walls, per floor area)
// with A = L W. Steady shear: lid_shear = floor_shear + side_shear (the bed's streamwise momentum
// balance); at rest: floor_normal = lid load / A + bed weight / A - side-wall friction.
#pragma once
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/phase.hpp"
#include "analysis/shear.hpp"
#include "analysis/stationary.hpp"
#include "drivers/common.hpp"
#include "output/shear_figures.hpp"

namespace dem {

/// Running means of the body loads between series rows.
struct BodyLoadMean {
  double lid_n = 0, lid_t = 0, floor_n = 0, floor_t = 0, side_t = 0, height = 0;
  long n = 0;
  void add(const BodyState& b, double area) {
    lid_n += b.force_lid[1] / area;
    lid_t += -b.force_lid[0] / area;
    floor_n += -b.force_fixed[1] / area;
    floor_t += b.force_fixed[0] / area;
    side_t += (b.force_side[0][0] + b.force_side[1][0]) / area;
    height += b.lid_height;
    ++n;
  }
  std::vector<double> take() {
    const double k = n > 0 ? 1.0 / double(n) : std::numeric_limits<double>::quiet_NaN();
    std::vector<double> v = {height * k, lid_n * k, lid_t * k, floor_n * k, floor_t * k, side_t * k};
    *this = BodyLoadMean{};
    return v;
  }
};

template <class Exec>
void runShearCell(const Scene& scene, const SceneSetup& su, const RunOptions& opt, const SimulationFactory<Exec>& make) {
  using Sim = SimulationApi<Exec>;
  const Scene es = withMoldSpecies(scene);  // bed species + floor and lid beads
  const ShearLayout& lay = su.shear;
  const ShearCellSpec& sc = scene.shear;
  const std::unique_ptr<SimulationApi<Exec>> owned = make(es, su, int(es.species.size()));
  SimulationApi<Exec>& sim = *owned;
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Sim> hs(sim.particles());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double rmax = 0;
  int small = 0, large = 0;
  for (size_t k = 0; k < scene.species.size(); ++k) {
    rmax = std::max(rmax, scene.species[k].radius);
    if (scene.species[k].radius < scene.species[size_t(small)].radius) small = int(k);
    if (scene.species[k].radius > scene.species[size_t(large)].radius) large = int(k);
  }
  const bool binary = scene.species.size() == 2 && small != large;
  const double dmax = 2 * rmax;
  const int bins = sc.profile_bins > 0 ? sc.profile_bins : 0;  // 0: one per large diameter (set per sample)
  const double is_cell = sc.segregation_cells > 0 ? sc.length / sc.segregation_cells : 3.0 * dmax;
  CsvWriter series(opt.out_dir + "/series.csv",
                   {"time", "shearing", "lid_height_m", "lid_velocity_y_m_s", "lid_normal_stress_Pa",
                    "lid_shear_stress_Pa", "floor_normal_stress_Pa", "floor_shear_stress_Pa", "side_shear_stress_Pa",
                    "kinetic_energy", "contacts", "intensity_of_segregation", "is_li", "small_height_ratio",
                    "shear_rate_1_s", "shear_band_m"});
  CsvWriter profile_csv(opt.out_dir + "/profiles.csv",
                        {"time", "height_m", "height_norm", "u_m_s", "u_norm", "solid_fraction", "small_concentration",
                         "small_concentration_norm", "particles"});
  BodyLoadMean mean;
  std::vector<double> t_curve, is_curve, isli_curve, rate_curve, height_curve, lidt_curve, floort_curve, sidet_curve,
      lidn_curve, floorn_curve;
  double last_is = nan, last_isli = nan, last_rate = nan;
  std::vector<ShearProfiles> late_profiles;  // profiles of the samples while shearing
  ShearProfiles first_profile;
  bool have_first = false;
  // The host state for the analysis: every particle, the bed marked (beads are ignored).
  auto hostState = [&]() {
    ShearState b;
    const size_t n = size_t(hs.n());
    b.x.resize(n); b.y.resize(n); b.z.resize(n); b.vx.resize(n); b.radius.resize(n); b.species.resize(n); b.bed.resize(n);
    for (size_t i = 0; i < n; ++i) {
      b.x[i] = hs.x(index_t(i), 0); b.y[i] = hs.x(index_t(i), 1); b.z[i] = hs.x(index_t(i), 2);
      b.vx[i] = double(hs.v(index_t(i), 0));
      b.radius[i] = double(hs.radius(index_t(i)));
      b.species[i] = hs.species(index_t(i));
      b.bed[i] = index_t(hs.gid(index_t(i))) < lay.n_bed ? 1 : 0;
    }
    return b;
  };
  auto bedKinetic = [&]() {
    double e = 0;
    for (index_t i = 0; i < hs.n(); ++i) {
      if (index_t(hs.gid(i)) >= lay.n_bed) continue;
      const double m = double(hs.mass(i)), I = sphereInertia(double(hs.mass(i)), double(hs.radius(i)));
      for (int k = 0; k < 3; ++k)
        e += 0.5 * m * double(hs.v(i, k)) * double(hs.v(i, k)) + 0.5 * I * double(hs.w(i, k)) * double(hs.w(i, k));
    }
    return e;
  };
  const double L = sc.length, W = sc.width;
  int nb_shear = -1;
  auto analyse = [&](bool row) {
    const BodyState& b = sim.bodyState();
    const ShearCellGeometry geom{L, W, b.lid_height, b.lid_vx};  // H: the lid plane's height
    const ShearState state = hostState();
    const int nb = bins > 0 ? bins : std::max(3, int(std::floor(b.lid_height / dmax)));
    const ShearProfiles p = shearProfiles(state, geom, nb, small);
    const ShearRate fit = shearRate(p);
    ShearSegregation is;
    if (binary) is = shearSegregation(state, geom, small, is_cell);
    last_is = binary ? is.cells.is : nan;
    last_isli = binary ? is.cells.is_li : nan;
    last_rate = fit.ok ? fit.slope : nan;
    const bool settled = sim.time() >= sc.settle_time;  // the samples the asymptotic state is taken from
    const bool shearing = settled && sc.lid_speed > 0;
    std::vector<double> m = mean.take();
    if (!row) return;
    series.row({sim.time(), shearing ? 1.0 : 0.0, b.lid_height, b.lid_vy, m[1], m[2], m[3], m[4], m[5], bedKinetic(),
                double(sim.contactCount()), last_is, last_isli, binary ? is.com_ratio : nan, last_rate,
                fit.ok ? fit.band_thickness : nan});
    for (size_t k = 0; k < p.y_mid.size(); ++k)
      profile_csv.row({sim.time(), p.y_mid[k], p.y_norm[k], p.u[k], p.u_norm[k], p.solid_fraction[k], p.c_small[k],
                       p.c_norm[k], double(p.count[k])});
    if (!have_first) { first_profile = p; have_first = true; }
    if (settled) {
      t_curve.push_back(sim.time() - sc.settle_time);
      is_curve.push_back(last_is); isli_curve.push_back(last_isli); rate_curve.push_back(last_rate);
      height_curve.push_back(m[0]); lidn_curve.push_back(m[1]); lidt_curve.push_back(m[2]);
      floorn_curve.push_back(m[3]); floort_curve.push_back(m[4]); sidet_curve.push_back(m[5]);
      if (p.bins() == nb_shear || nb_shear < 0) {  // the average needs one bin count
        nb_shear = p.bins();
        late_profiles.push_back(p);
      }
    }
  };
  SteppingLoop<Sim> loop(sim, scene, opt, writer);  // resumes from --resume if given
  hs.pull(sim.particles(), sim.liquid().film());
  mean.add(sim.bodyState(), lay.area);
  analyse(true);
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const double dt = sim.dt();
  const long settle = long(std::ceil(sc.settle_time / dt));
  const long total = settle + long(std::ceil(scene.run.duration / dt));
  const bool until = sc.until_stationary;
  const long cap = until ? std::max(total, settle + long(std::ceil(sc.max_duration / dt))) : total;
  const long series_every = scene.run.series_interval > 0 ? std::max(1L, long(std::llround(scene.run.series_interval / dt)))
                                                          : std::max(1L, (total - settle > 0 ? total - settle : total) / 100);
  const long snap_every = scene.run.snapshot_interval > 0 ? std::max(1L, long(std::llround(scene.run.snapshot_interval / dt))) : cap;
  const long check_every = std::max(series_every, (total - settle) / 8);
  auto stationaryNow = [&]() {
    if (t_curve.size() < 16) return false;
    const double span = t_curve.back() - t_curve.front();
    return span > 0 && windowStats(t_curve, isli_curve, 0.5 * span, 8).stationary;
  };
  std::string stopped_because = until ? "max_duration" : "duration";
  Progress prog(cap, opt.progress_seconds, opt.quiet);
  if (!opt.quiet) {
    std::fprintf(stderr,
                 "[dem] shear cell: %d bed particles, dt = %.3g s (%.2f of Rayleigh), %ld steps (%ld settling), lid %.4g m/s "
                 "under %.4g Pa, %s, %s\n",
                 lay.n_bed, dt, su.timestep.fraction, cap, settle, lay.lid_speed, lay.lid_load / lay.area,
                 sim.modelName().c_str(), backendName(opt.backend));
  }
  double last_snap_time = sim.time();
  for (long s = sim.stepCount() + 1; s <= cap; ++s) {
    loop.step(last_snap_time);
    mean.add(sim.bodyState(), lay.area);
    bool last = s == cap;
    const bool check = until && s >= total && (s - total) % check_every == 0;
    const bool ser = s % series_every == 0 || s == settle || s == total || last || check;
    bool snap = s % snap_every == 0 || s == settle || last;
    if (ser || snap) {
      hs.pull(sim.particles(), sim.liquid().film());
      if (ser) analyse(true);
      if (check && stationaryNow()) {
        stopped_because = "stationary";
        last = snap = true;
      }
      if (snap) {
        writer.write(hs.snapshot(sim.time(), sim.stepCount()));
        last_snap_time = sim.time();
      }
    }
    if (s == settle && sc.lid_speed > 0 && !sim.bodyState().landed && !opt.quiet)
      std::fprintf(stderr, "[dem] warning: shearing starts at t = %.4g s but the lid has not landed yet (the bed does not "
                   "carry its full load): raise shear_cell.settle_time or shear_cell.approach_speed\n", sim.time());
    loop.afterStep(s);
    char extra[128];
    std::snprintf(extra, sizeof extra, "lid %.4g mm  IS %.3f", 1e3 * sim.bodyState().lid_height, last_is);
    prog.update(s, sim.time(), extra);
    if (last) break;
  }
  hs.pull(sim.particles(), sim.liquid().film());
  const double wall = prog.elapsed();

  // Pictures: the side view, the profiles, IS against time.
  {
    char title[200];
    std::snprintf(title, sizeof title, "t = %.3f s (%.3f s sheared), IS = %.3f", sim.time(),
                  std::max(0.0, sim.time() - sc.settle_time), last_is);
    drawShearCellSideView(opt.out_dir + "/side.png", hostState(),
                          ShearCellGeometry{L, W, sim.bodyState().lid_height, sim.bodyState().lid_vx}, title);
  }
  // Profiles: the start against the mean over the last half of the shearing samples.
  const bool have_late = !late_profiles.empty();
  const ShearProfiles avg = have_late ? averageShearProfiles(std::vector<ShearProfiles>(
                                            late_profiles.begin() + long(late_profiles.size() / 2), late_profiles.end()))
                                      : first_profile;
  if (have_first) {
    std::vector<NamedShearProfile> named = {{"start", first_profile}};
    if (have_late) named.push_back({"mean over the last half", avg});
    plotShearProfiles(opt.out_dir + "/profiles.png", "Small beads and velocity against height", named,
                      have_late && sc.lid_speed > 0 ? ShearProfileQuantity::Both : ShearProfileQuantity::Concentration);
  }
  if (have_late) {
    CsvWriter mean_csv(opt.out_dir + "/profile_mean.csv", {"height_norm", "u_norm", "solid_fraction", "small_concentration",
                                                          "small_concentration_norm", "particle_samples"});
    for (size_t k = 0; k < avg.y_mid.size(); ++k)
      mean_csv.row({avg.y_norm[k], avg.u_norm[k], avg.solid_fraction[k], avg.c_small[k], avg.c_norm[k], double(avg.count[k])});
  }
  if (!t_curve.empty()) {
    PlotSeries s1{"IS (eq. 6.11)", t_curve, is_curve};
    plotSeries(opt.out_dir + "/segregation.png", "Intensity of segregation while shearing", "sheared time [s]", "IS", {s1});
  }
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "shear_cell";
  j["backend"] = backendName(opt.backend);
  j["threads"] = Exec().concurrency();
  j["model"] = sim.modelName();
  j["particles"] = hs.n();
  j["bed_particles"] = lay.n_bed;
  j["floor_beads"] = lay.n_floor_beads;
  j["lid_beads"] = lay.n_lid_beads;
  j["dt"] = dt;
  j["dt_rayleigh"] = su.timestep.rayleigh;
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["sheared_time"] = std::max(0.0, sim.time() - sc.settle_time);
  j["neighbour_rebuilds"] = sim.rebuilds();
  j["lid"] = {{"speed_m_s", lay.lid_speed}, {"mass_kg", lay.lid_mass}, {"load_N", lay.lid_load},
              {"load_Pa", lay.lid_load / lay.area}, {"initial_height_m", lay.lid_height0},
              {"final_height_m", sim.bodyState().lid_height}, {"predicted_load_overlap", lay.load_overlap},
              {"landed", sim.bodyState().landed}, {"landed_time_s", sim.bodyState().landed_time}};
  j["area_m2"] = lay.area;
  j["bed_mass_kg"] = lay.bed_mass;
  j["stopped_because"] = stopped_because;
  j["until_stationary"] = until;
  j["final_intensity_of_segregation"] = last_is;
  j["final_intensity_of_segregation_li"] = last_isli;
  j["final_shear_rate_1_s"] = last_rate;
  {
    const double span = t_curve.empty() ? 0.0 : t_curve.back() - t_curve.front();
    if (span > 0 && t_curve.size() >= 16) {
      auto stat = [&](const std::vector<double>& v) {
        const WindowStats w = windowStats(t_curve, v, 0.5 * span, 8);
        return nlohmann::json{{"mean", w.mean}, {"standard_error", w.sem}, {"drift", w.drift},
                              {"drift_standard_error", w.drift_se}, {"samples", w.samples}, {"stationary", w.stationary}};
      };
      j["asymptotic"] = {{"window_sheared_time_s", {t_curve.back() - 0.5 * span, t_curve.back()}}, {"blocks", 8},
                         {"intensity_of_segregation", stat(is_curve)}, {"intensity_of_segregation_li", stat(isli_curve)},
                         {"shear_rate_1_s", stat(rate_curve)}, {"lid_height_m", stat(height_curve)},
                         {"lid_normal_stress_Pa", stat(lidn_curve)}, {"floor_normal_stress_Pa", stat(floorn_curve)},
                         {"lid_shear_stress_Pa", stat(lidt_curve)}, {"floor_shear_stress_Pa", stat(floort_curve)},
                         {"side_shear_stress_Pa", stat(sidet_curve)}};
      if (scene.cohesion.capillary) {
        const double rate = windowStats(t_curve, rate_curve, 0.5 * span, 8).mean;
        try {
          phase::Options po;
          po.shear_rate = rate > 0 ? rate : 0.0;
          j["phase_prediction_measured_shear"] = nlohmann::json::parse(phase::reportsJson(phase::analyse(scene, po)));
        } catch (const SceneError& e) {
          j["phase_prediction_measured_shear"] = {{"unavailable", e.what()}};
        }
      }
    }
  }
  if (scene.cohesion.capillary || scene.cohesion.van_der_waals || adhesiveNormal(scene)) {
    try {
      j["phase_prediction"] = nlohmann::json::parse(phase::reportsJson(phase::analyse(scene)));
    } catch (const SceneError& e) {
      j["phase_prediction"] = {{"unavailable", e.what()}};
    }
  }
  j["final_contacts"] = sim.contactCount();
  j["final_interacting_pairs"] = sim.interactingCount();
  j["final_bed_kinetic_energy"] = bedKinetic();
  j["wall_seconds"] = wall;
  j["timing"] = timingJson(loop.timer(), hs.n(), int(Exec().concurrency()), backendName(opt.backend));
  addPhaseTimes(j["timing"], sim, loop.timer(), wall);
  hs.writeData(opt.out_dir + "/final.data", su, int(es.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"series", "series.csv"},
                {"profiles", "profiles.csv"}, {"profile_mean", "profile_mean.csv"}, {"image", "side.png"}, {"profiles_plot", "profiles.png"},
                {"segregation_plot", "segregation.png"}, {"final_data", "final.data"}};
  addLiquidJson(j, sim, su.init);
  j["accuracy"] = accuracyReport(scene, su.timestep.fraction);  // what these settings cost (issue 14)
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] shear cell done in %.1f s: lid %.4g -> %.4g mm, IS %.3f; outputs in %s/\n", wall,
                 1e3 * lay.lid_height0, 1e3 * sim.bodyState().lid_height, last_is, opt.out_dir.c_str());
  loop.finished();
}

}  // namespace dem

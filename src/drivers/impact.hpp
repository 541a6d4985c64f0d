// The impact scene driver (kind = "impact"): a projectile on a plane wall or on a sphere at rest.
// Host-only (mirrors, the end-of-impact decision, output); the kernels are the Simulation's.
//
// When an impact ends. The pair interacts while the model acts on it: a contact force (normal or
// tangential) that is not exactly zero, or a surface gap S = -overlap below the model's
// interaction range (Model::range: 0 for dry laws, the JKR separation bound of thornton_ning,
// a capillary bridge's rupture distance S_c, the van der Waals / lubrication / Coulomb cut-off).
// The interaction starts at the first step with a force or an overlap; it is over once a step
// has no force AND S >= range, and it ended at the first step of that force-free stretch: an
// adhesive neck stretched to negative overlap, or a liquid bridge until it ruptures, keeps the
// impact going; geometric separation alone does not end it. The rebound velocities are those of
// that first force-free step (nothing has acted on the pair since).
//
// run.duration is a minimum: a pair still interacting at run.duration runs on, up to
// kImpactDurationCap x run.duration in all; a projectile still attached then is *captured*
// (restitution 0). A pair that has not started interacting by run.duration stops there
// (separated and captured both false, with a warning).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/common.hpp"
#include "model_factory.hpp"
#include "output/images.hpp"
#include "output/snapshot_writer.hpp"
#include "run.hpp"
#include "setup_scene.hpp"
#include "signals.hpp"
#include "simulation.hpp"

namespace dem {

/// The longest an impact may run while its pair still interacts, in units of run.duration.
constexpr double kImpactDurationCap = 10.0;

/// One step's view of the projectile-target pair, as the end-of-impact decision needs it.
struct ImpactSample {
  double time;     ///< simulated time after the step [s]
  double overlap;  ///< r_a + r_b - distance (plane: r_a - height) [m]; < 0 is a gap
  double Fn;       ///< normal contact force on the projectile, > 0 repulsive [N]
  bool acting;     ///< the pair exerts any force (normal or tangential) on the projectile
};

/// The record of one impact: when it started, touched, first separated geometrically and ended;
/// the force-overlap curve of the whole interaction; its extremes. Pure host logic (tested).
class ImpactRecord {
 public:
  explicit ImpactRecord(double range) : range_(std::max(range, 0.0)) {}

  /// Feed the state after each step, in order. Once ended() the record no longer changes.
  void add(const ImpactSample& s) {
    if (ended_) return;
    const bool touching = s.overlap > 0;
    if (!started_ && (s.acting || touching)) started_ = true;
    if (!started_) return;
    if (touching && t_touch_ < 0) t_touch_ = s.time;
    if (!touching && t_touch_ >= 0 && t_surface_sep_ < 0) t_surface_sep_ = s.time;
    if (s.acting || touching) {
      t_quiet_ = -1;
    } else if (t_quiet_ < 0) {
      t_quiet_ = s.time;  // the first step with nothing acting (the end, if it lasts)
    }
    if (!s.acting && -s.overlap >= range_) {  // no force, beyond the law's reach: over
      ended_ = true;
      t_end_ = t_quiet_;
      return;
    }
    if (t_quiet_ >= 0) return;  // a broken neck still inside the range: no point to draw
    curve_.push_back(s.overlap);
    curve_.push_back(s.Fn);
    max_overlap_ = std::max(max_overlap_, s.overlap);
    min_overlap_ = std::min(min_overlap_, s.overlap);
    max_force_ = std::max(max_force_, s.Fn);
    min_force_ = std::min(min_force_, s.Fn);
  }

  double range() const { return range_; }
  bool started() const { return started_; }
  bool touched() const { return t_touch_ >= 0; }
  bool ended() const { return ended_; }
  /// Still interacting at `now` (the end of the run): captured.
  bool attached() const { return started_ && !ended_; }
  /// When the interaction ended: the first step of the stretch with no force and no overlap that
  /// lasted until the gap passed the range (an adhesive range bounds the gap generously) [s].
  double endTime() const { return t_end_; }
  /// The first step of the current stretch with nothing acting; -1 while the pair acts.
  double quietSince() const { return t_quiet_; }
  /// From first touch to the end of the interaction, or to `now` while still attached [s].
  double attachedTime(double now) const {
    if (!touched()) return 0.0;
    return (ended_ ? t_end_ : now) - t_touch_;
  }
  /// From first touch to the first step with a gap again (the old "contact duration"); -1 if none.
  double surfaceContactTime() const { return t_surface_sep_ >= 0 ? t_surface_sep_ - t_touch_ : -1.0; }
  /// (overlap, normal force) of every step with a force or an overlap, negative overlaps included.
  const std::vector<double>& curve() const { return curve_; }
  double maxOverlap() const { return max_overlap_; }
  double minOverlap() const { return min_overlap_; }
  double maxForce() const { return max_force_; }
  double minForce() const { return min_force_; }

 private:
  double range_;
  bool started_ = false, ended_ = false;
  double t_touch_ = -1, t_surface_sep_ = -1, t_end_ = -1, t_quiet_ = -1;
  std::vector<double> curve_;
  double max_overlap_ = 0, min_overlap_ = 0, max_force_ = 0, min_force_ = 0;
};

template <class Exec>
void runImpact(const Scene& scene, const SceneSetup& su, const RunOptions& opt, const SimulationFactory<Exec>& make) {
  const std::unique_ptr<SimulationApi<Exec>> owned = make(scene, su, int(scene.species.size()));
  SimulationApi<Exec>& sim = *owned;
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<SimulationApi<Exec>> hs(sim.particles());
  hs.pull(sim.particles(), sim.liquid().film());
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
  // The pair's interaction range (the law's own bound: what the contact detection also uses).
  const index_t a0 = find(gid_t(ip));
  const PairInfo pair = plane ? PairInfo{hs.species(a0), int(scene.species.size()), hs.radius(a0), real(0)}
                              : PairInfo{hs.species(a0), hs.species(find(0)), hs.radius(a0), hs.radius(find(0))};
  ImpactRecord rec(sim.range(pair));

  const Kin before = kin();
  const Vec3 g = {real(scene.run.gravity[0]), real(scene.run.gravity[1]), real(scene.run.gravity[2])};
  const long total = long(std::ceil(su.end_time / sim.dt()));
  const long cap = std::max(total, long(std::ceil(kImpactDurationCap * su.end_time / sim.dt())));
  Progress prog(total, opt.progress_seconds, opt.quiet);
  Kin rebound = before;  // the state at the first step with nothing acting (quietSince)
  long s = 0;
  for (; s < cap; ++s) {
    if (s >= total && !rec.attached()) break;  // past run.duration only while still interacting
    sim.step();
    hs.pull(sim.particles(), sim.liquid().film());
    const Kin k = kin();
    const index_t a = find(gid_t(ip));
    // The gather adds m g to the contact forces last, so this is exactly zero without a contact force.
    const Vec3 fc = Vec3{hs.f(a, 0), hs.f(a, 1), hs.f(a, 2)} - real(hs.mass(a)) * g;
    const bool acting = fc.x != real(0) || fc.y != real(0) || fc.z != real(0);
    rec.add({sim.time(), k.overlap, -double(dot(fc, k.n)), acting});
    if (rec.quietSince() == sim.time()) rebound = k;
    prog.update(s + 1, sim.time());
    if (stopRequested())  // impact runs last seconds: no checkpoint, just a clean stop
      throw Interrupted("stopped by signal " + std::to_string(stopSignal()) + " at step " + std::to_string(s + 1) +
                        "; impact runs are not checkpointed (they last seconds): run the scene again");
    if (rec.ended()) break;
  }
  // The rebound is the state when the pair stopped acting (nothing has acted on it since).
  const Kin after = rec.ended() ? rebound : kin();
  const bool separated = rec.ended(), captured = rec.attached();
  const bool extended = sim.stepCount() > total;
  if (!opt.quiet && !rec.started())
    std::fprintf(stderr, "[dem] impact: the projectile has not reached the target within run.duration = %.6g s "
                 "(raise run.duration)\n", su.end_time);
  if (!opt.quiet && extended)
    std::fprintf(stderr, "[dem] impact: still interacting at run.duration = %.6g s; ran on to t = %.6g s%s\n",
                 su.end_time, sim.time(), captured ? " (the cap, kImpactDurationCap x run.duration): captured" : "");
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const std::vector<double>& curve = rec.curve();
  writer.writeTable("impact/force_overlap", curve, 2, {"overlap", "force"});
  if (curve.size() >= 4) {  // the force-displacement curve as a picture (the source's figs. 31-35)
    PlotSeries fo{sim.modelName(), {}, {}};
    for (size_t q = 0; q + 1 < curve.size(); q += 2) {
      fo.x.push_back(curve[q]);
      fo.y.push_back(curve[q + 1]);
    }
    PlotOptions po;
    po.markers = false;
    plotSeries(opt.out_dir + "/force_overlap.png", "Normal force against overlap (whole interaction)",
               "overlap [m] (< 0: gap)", "normal force [N] (< 0: attractive)", {fo}, po);
  }
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "impact";
  j["backend"] = backendName(opt.backend);
  j["model"] = sim.modelName();
  j["dt"] = sim.dt();
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["extended"] = extended;
  j["impact_speed"] = scene.impact.speed;
  j["interaction_range"] = rec.range();
  j["separated"] = separated;
  j["captured"] = captured;
  j["attached_time"] = rec.attachedTime(sim.time());
  j["restitution_normal"] = separated ? -after.vn / before.vn : 0.0;
  auto ratio = [&](double x, double y) { return separated && std::abs(y) > 0 ? x / y : 0.0; };
  j["restitution_tangential"] = {{"contact_point", ratio(after.vt_cp, before.vt_cp)},
                                 {"centre", ratio(after.vt_centre, before.vt_centre)}};
  j["rebound_angular_velocity"] = after.wz;
  j["contact_duration"] = rec.attachedTime(sim.time());
  if (rec.surfaceContactTime() >= 0) j["surface_contact_duration"] = rec.surfaceContactTime();
  else j["surface_contact_duration"] = nullptr;  // the surfaces never parted
  j["max_overlap"] = rec.maxOverlap();
  j["min_overlap"] = rec.minOverlap();
  j["max_normal_force"] = rec.maxForce();
  j["min_normal_force"] = rec.minForce();
  j["wall_seconds"] = prog.elapsed();
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"final_data", "final.data"}};
  if (curve.size() >= 4) j["files"]["force_overlap_plot"] = "force_overlap.png";
  j["accuracy"] = accuracyReport(scene, su.timestep.fraction);  // what these settings cost (issue 14)
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet) {
    if (captured)
      std::fprintf(stderr, "[dem] impact done: captured (attached for %.3g s), max overlap %.3g m -> %s/summary.json\n",
                   double(j["attached_time"]), rec.maxOverlap(), opt.out_dir.c_str());
    else
      std::fprintf(stderr, "[dem] impact done: e_n = %.4f, contact %.3g s, max overlap %.3g m -> %s/summary.json\n",
                   double(j["restitution_normal"]), double(j["contact_duration"]), rec.maxOverlap(), opt.out_dir.c_str());
  }
}

}  // namespace dem

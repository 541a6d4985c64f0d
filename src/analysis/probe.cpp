#include "analysis/probe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace dem {

const char* probePhaseName(ProbePhase p) {
  switch (p) {
    case ProbePhase::Approach: return "approach";
    case ProbePhase::Hold: return "hold";
    case ProbePhase::Loading: return "loading";
    case ProbePhase::Unloading: return "unloading";
    case ProbePhase::Reloading: return "reloading";
    case ProbePhase::Retract: return "retract";
  }
  return "?";
}

ProbePath::ProbePath(const ProbeSpec& spec) : s_(spec) {
  g1_ = spec.min_gap >= 0 ? spec.min_gap : -spec.max_overlap;
  const double A = spec.tangential_displacement;
  const double loop = A > 0 ? A / spec.tangential_speed : 0.0;  // time for one amplitude
  end_[0] = (spec.start_gap - g1_) / spec.approach_speed;
  end_[1] = end_[0] + spec.hold_time;
  end_[2] = end_[1] + loop;
  end_[3] = end_[2] + 2 * loop;
  end_[4] = end_[3] + 2 * loop;
  end_[5] = end_[4] + (spec.retract_gap - g1_) / spec.retract_speed;
}

ProbePath::Point ProbePath::at(double t) const {
  const double A = s_.tangential_displacement, vt = s_.tangential_speed;
  if (t < end_[0]) return {s_.start_gap - s_.approach_speed * t, 0.0, ProbePhase::Approach};
  if (t < end_[1]) return {g1_, 0.0, ProbePhase::Hold};
  if (t < end_[2]) return {g1_, vt * (t - end_[1]), ProbePhase::Loading};
  if (t < end_[3]) return {g1_, A - vt * (t - end_[2]), ProbePhase::Unloading};
  if (t < end_[4]) return {g1_, -A + vt * (t - end_[3]), ProbePhase::Reloading};
  const double g = std::min(g1_ + s_.retract_speed * (t - end_[4]), s_.retract_gap);
  return {g, A, ProbePhase::Retract};
}

ProbeAnalysis analyzeProbe(const std::vector<ProbeSample>& samples) {
  ProbeAnalysis a;
  double fmin = 0, tension = 0;
  bool retract_acted = false;
  std::optional<std::size_t> last_acting;  // in the retraction
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const ProbeSample& s = samples[k];
    a.max_normal_force = std::max(a.max_normal_force, s.Fn);
    a.max_overlap = std::max(a.max_overlap, -s.gap);
    if (s.Fn < fmin) {
      fmin = s.Fn;
      a.max_attraction = s.Fn;
      a.max_attraction_gap = s.gap;
    }
    if (s.phase != ProbePhase::Retract) continue;
    if (s.acting) {
      retract_acted = true;
      last_acting = k;
    }
    if (-s.Fn > tension) {
      tension = -s.Fn;
      a.pull_off_force = tension;
      a.pull_off_gap = s.gap;
    }
  }
  if (retract_acted && *last_acting + 1 < samples.size()) {
    a.rupture_gap_last_acting = samples[*last_acting].gap;
    a.rupture_gap = samples[*last_acting + 1].gap;
  }
  return a;
}

namespace {
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

ProbeResolution probeResolution(const ProbeSpec& p, double range) {
  ProbeResolution r;
  r.normal = std::numeric_limits<double>::infinity();
  if (range > 0) {
    r.normal = range / kProbeStepsPerRange;
    r.normal_basis = "the law's interaction range " + num(range) + " m / " + num(kProbeStepsPerRange);
  }
  if (p.max_overlap > 0 && p.max_overlap / kProbeStepsPerOverlap < r.normal) {
    r.normal = p.max_overlap / kProbeStepsPerOverlap;
    r.normal_basis = "probe.max_overlap " + num(p.max_overlap) + " m / " + num(kProbeStepsPerOverlap);
  }
  if (!std::isfinite(r.normal)) {
    const double g1 = p.min_gap >= 0 ? p.min_gap : -p.max_overlap;
    r.normal = (p.retract_gap - g1) / kProbeStepsPerOverlap;
    r.normal_basis = "the retraction distance " + num(p.retract_gap - g1) + " m / " + num(kProbeStepsPerOverlap);
  }
  if (p.tangential_displacement > 0) r.tangential = p.tangential_displacement / kProbeStepsPerOverlap;
  return r;
}

void checkProbeSpeeds(const Scene& s, double dt, double range) {
  const ProbeSpec& p = s.probe;
  const ProbeResolution res = probeResolution(p, range);
  auto check = [&](const char* key, double v, double h, const std::string& basis) {
    if (v * dt <= h * (1 + 1e-12)) return;
    throw SceneError(s.source + ": key 'probe." + key + "': value " + num(v) +
                     " m/s is not allowed: one time step (dt = " + num(dt) + " s) moves the pair " + num(v * dt) +
                     " m, coarser than the path's resolution " + num(h) + " m (" + basis +
                     "); the probe must be quasi-static: probe." + key + " <= " + num(h / dt) + " m/s");
  };
  check("approach_speed", p.approach_speed, res.normal, res.normal_basis);
  check("retract_speed", p.retract_speed, res.normal, res.normal_basis);
  if (p.tangential_displacement > 0)
    check("tangential_speed", p.tangential_speed, res.tangential,
          "probe.tangential_displacement " + num(p.tangential_displacement) + " m / " + num(kProbeStepsPerOverlap));
  const double steps = ProbePath(p).duration() / dt;
  if (!(steps <= kProbeMaxSteps))
    throw SceneError(s.source + ": key 'probe': the path lasts " + num(ProbePath(p).duration()) + " s = " +
                     num(steps) + " steps of dt = " + num(dt) + " s; at most " + num(kProbeMaxSteps) +
                     " are allowed: raise the speeds (up to the resolution limits: approach and retract <= " +
                     num(res.normal / dt) + " m/s), shorten probe.hold_time or the distances");
}

double mindlinBranch(double muFn, double k0, double F_r, double d, double Delta) {
  const double D = muFn - d * F_r;
  if (!(D > 0)) return F_r;
  const double w = 1.0 - 2.0 * k0 * Delta / (3.0 * D);
  if (!(w > 0)) return d * muFn;
  return F_r + d * D * (1.0 - std::pow(w, 1.5));
}

}  // namespace dem

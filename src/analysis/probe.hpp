// The pair probe's path and its analysis (kind = "probe"; host only, no Kokkos; docs/probe.md).
//
// Path. Surface gap g(t) (= -overlap) and tangential displacement u(t) of the moving particle
// relative to its partner, with g0 = start_gap, g1 = min_gap or -max_overlap (the turning point),
// g2 = retract_gap, A = tangential_displacement, speeds v_a, v_r, v_t:
//   approach   0  <= t < T1:  g = g0 - v_a t,             T1 = (g0 - g1)/v_a,      u = 0
//   hold       T1 <= t < T2:  g = g1,                     T2 = T1 + hold_time,     u = 0
//   loading    T2 <= t < T3:  g = g1, u = v_t (t - T2),   T3 = T2 + A/v_t          (0 -> +A)
//   unloading  T3 <= t < T4:  g = g1, u = A - v_t (t - T3), T4 = T3 + 2A/v_t       (+A -> -A)
//   reloading  T4 <= t < T5:  g = g1, u = -A + v_t (t - T4), T5 = T4 + 2A/v_t      (-A -> +A)
//   retract    T5 <= t <= T6: g = g1 + v_r (t - T5),      T6 = T5 + (g2 - g1)/v_r, u = A
// (the three loop phases have zero length when A = 0). After T6 the path stays at (g2, A).
//
// Analysis (of every step, not only of the rows written):
//  * max_attraction: the most negative normal force of the whole path (null: never attractive);
//  * pull_off_force: the largest tensile force -Fn during the retraction (null: never tensile);
//  * rupture_gap: the gap at which the force vanished on retraction, i.e. the gap of the first
//    retraction sample without any force after the last one with a force (null if the pair still
//    acted at the end of the retraction, or never acted while retracting). It is bracketed by the
//    last acting gap, 'rupture_gap_last_acting', within one step's travel v_r dt.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"

namespace dem {

enum class ProbePhase : int { Approach = 0, Hold = 1, Loading = 2, Unloading = 3, Reloading = 4, Retract = 5 };

/// The phase's name as written in summary.json and the docs ("approach", ..., "retract").
const char* probePhaseName(ProbePhase p);

/// The prescribed path of a [probe] (pure function of time).
class ProbePath {
 public:
  explicit ProbePath(const ProbeSpec& spec);
  struct Point {
    double gap;     ///< surface gap g [m] (< 0: overlap)
    double u;       ///< tangential displacement [m]
    ProbePhase phase;
  };
  Point at(double t) const;
  double turnGap() const { return g1_; }
  /// The end of each phase: T1 ... T6 [s] (index = phase).
  double phaseEnd(ProbePhase p) const { return end_[static_cast<int>(p)]; }
  double duration() const { return end_[5]; }

 private:
  ProbeSpec s_;
  double g1_;
  double end_[6];
};

/// One step of a probe run: the state after the step.
struct ProbeSample {
  double time;   ///< [s]
  ProbePhase phase;
  double gap;    ///< measured surface gap (from the positions) [m]
  double u;      ///< prescribed tangential displacement [m]
  double Fn;     ///< normal force on the moving particle, > 0 repulsive [N]
  double Ft;     ///< tangential force resisting +u: -(force on the moving particle) . t [N]
  bool acting;   ///< any contact force on the moving particle (exactly zero otherwise)
};

struct ProbeAnalysis {
  std::optional<double> max_attraction, max_attraction_gap;  ///< min Fn (< 0) and its gap
  std::optional<double> pull_off_force, pull_off_gap;        ///< max -Fn (> 0) in the retraction
  std::optional<double> rupture_gap, rupture_gap_last_acting;
  double max_normal_force = 0;  ///< the largest repulsive force [N]
  double max_overlap = 0;       ///< the deepest measured overlap (0 if never in contact) [m]
};

ProbeAnalysis analyzeProbe(const std::vector<ProbeSample>& samples);

/// Resolution of the path (quasi-static sampling, docs/probe.md): one step of dt may move the
/// surfaces at most h_n = min(range / kProbeStepsPerRange, max_overlap / kProbeStepsPerOverlap)
/// normally (range = the law's interaction range for the pair, 0 for dry laws; without either,
/// the retraction distance / kProbeStepsPerOverlap) and A / kProbeStepsPerOverlap tangentially;
/// the path may take at most kProbeMaxSteps steps.
constexpr double kProbeStepsPerRange = 1000;
constexpr double kProbeStepsPerOverlap = 200;
constexpr double kProbeMaxSteps = 2e7;
struct ProbeResolution {
  double normal = 0;      ///< h_n [m]
  double tangential = 0;  ///< h_t [m] (0 without a loop)
  std::string normal_basis;  ///< what sets h_n, for messages ("the law's range 1.7e-4 m / 1000")
};
ProbeResolution probeResolution(const ProbeSpec& p, double range);
/// SceneError naming the key (probe.approach_speed, probe.retract_speed, probe.tangential_speed),
/// the value and the largest allowed speed h/dt, or the path's step count when over kProbeMaxSteps.
void checkProbeSpeeds(const Scene& s, double dt, double range);

/// The Mindlin-Deresiewicz (Walton-Braun incremental form, include/dem/laws/mindlin.hpp) force
/// at a constant normal force Fn for a tangential displacement Delta >= 0 since the last reversal,
/// which was at the signed force F_r, moving in the sense d (+1 loading, -1 unloading):
///   T = F_r + d D [1 - (1 - 2 k0 Delta / (3 D))^{3/2}],  D = mu Fn - d F_r   (T = d mu Fn beyond).
/// Virgin loading (F_r = 0, d = +1) is Mindlin's T = mu Fn [1 - (1 - delta/delta_s)^{3/2}],
/// delta_s = 3 mu Fn/(2 k0). Exposed for the tests and docs/probe.md.
double mindlinBranch(double muFn, double k0, double F_r, double d, double Delta);

}  // namespace dem

// Where a run's stepping time goes (summary.json "timing.phases", issue 18): a clock the step reads
// at the end of each phase, after a fence of the execution space (a no-op on the host backends,
// whose parallel loops return finished; a device backend would otherwise time its launches only).
// One steady_clock read per phase, ~20 ns, against a step of 1e5-1e6 ns in a tumbler.
//
// Phases (src/simulation.hpp, Simulation::step):
//   integrate   the two velocity-Verlet kicks and the drift, the lid body, the walls' motion (on
//               an ordinary step the first kick-drift also measures the rebuild test's
//               displacement, and the second kick runs inside the gather: fused passes,
//               SimulationParams::fuse_particle_passes)
//   detection   the rebuild test (its own pass only where it is not fused); on a rebuild, periodic
//               wrap, cell binning, pair detection
//   remap       on a rebuild: the reorder by cell and the carrying over of contact and wall history
//   pair_pass   the pair kernel (laws and effects of every listed pair, one force per slot)
//   gather      the per-particle sum of the slot forces, gravity and every wall (walls are evaluated
//               inside the gather, so they are not a phase of their own); fused, also the second
//               kick and the per-particle guard
//   liquid      conserved liquid's exchange between films and bridges (zero without it)
//   guards      the overlap guard (every guard_every steps) and the per-particle guard where it is
//               not fused into the gather
//   communication  decomposed runs only (issue 16): the ghosts' refresh, the ranks' agreement on a
//               rebuild and on the guards
//   migration   decomposed runs only: at a rebuild, particles and their histories to their new ranks
#pragma once
#include <array>
#include <chrono>

namespace dem {

enum class Phase : int { Integrate, Detection, Remap, PairPass, Gather, Liquid, Guards, Comm, Migrate, Count };

class PhaseClock {
 public:
  static constexpr int count = int(Phase::Count);
  static const char* name(int k) {
    static const char* names[count] = {"integrate", "detection", "remap", "pair_pass", "gather", "liquid", "guards", "communication", "migration"};
    return names[k];
  }
  /// Laps count between start() and stop() only (a rebuild or force pass outside a step, e.g. in
  /// the constructor, is not timed).
  void start() {
    running_ = true;
    t_ = std::chrono::steady_clock::now();
  }
  void stop() { running_ = false; }
  /// The time since the last start() or lap() goes to phase p; `exec` is fenced first.
  template <class Exec>
  void lap(const Exec& exec, Phase p) {
    if (!running_) return;
    exec.fence();
    const auto t = std::chrono::steady_clock::now();
    seconds_[size_t(p)] += std::chrono::duration<double>(t - t_).count();
    t_ = t;
  }
  double seconds(int k) const { return seconds_[size_t(k)]; }
  double total() const {
    double s = 0;
    for (double v : seconds_) s += v;
    return s;
  }

 private:
  std::array<double, count> seconds_{};
  std::chrono::steady_clock::time_point t_{};
  bool running_ = false;
};

}  // namespace dem

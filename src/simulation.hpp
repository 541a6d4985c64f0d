// One simulation: particle state, neighbour machinery, contact history, walls, and the step.
// Templated on the Kokkos execution space and the (normal, tangential) contact model;
// instantiated once per (backend, model) of src/dispatch.hpp, in dem_core
// (src/simulation_instances.hpp); the drivers see it as a SimulationApi (src/simulation_api.hpp).
// The cohesive effects a scene names are a runtime CohesionSet (include/dem/cohesion_set.hpp) with
// their own per-contact history, allocated only when a named effect keeps one. Host code (scene,
// I/O) stays out.
#pragma once
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "simulation_api.hpp"
#include "dem/bodies.hpp"
#include "dem/cohesion_set.hpp"
#include "dem/rolling_set.hpp"
#include "effect_history.hpp"
#include "lid_body.hpp"
#include "phase_clock.hpp"
#include "liquid_films.hpp"
#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/history_store.hpp"
#include "dem/materials.hpp"
#include "dem/model.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "kernels/bodies.hpp"
#include "kernels/cell_list.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/forces.hpp"
#include "kernels/guards.hpp"
#include "kernels/history_remap.hpp"
#include "kernels/integrate.hpp"
#include "io/id_order.hpp"
#include "kernels/reorder.hpp"
#include "parallel/decomposition.hpp"

namespace dem {

/// Host-side description of the initial state (what insertion or a data file produces).
struct InitialState {
  std::vector<double> x, v, w;  ///< xyz interleaved, n*3
  std::vector<double> radius, density;
  std::vector<int> species;
  std::vector<double> liquid;  ///< conserved liquid: film volume per particle [m^3] (empty otherwise)
};

/// A runtime guard fired: the message names the step, the particle or pair, the quantity and
/// what to change. The state at the last completed snapshot is what the caller should keep.
struct GuardError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SimulationParams {
  double dt = 0;
  double skin = 0;          ///< absolute skin distance [m]
  int reorder_every = 20;   ///< reorder by cell every k-th rebuild (0 = never)
  Vec3 gravity = {0, 0, 0};
  double max_overlap_fraction = 0.3;  ///< guard: a pair overlap beyond this x the smaller radius
  double escape_fraction = 0.5;       ///< guard: centre this x radius beyond a wall or the box
  int guard_every = 10;               ///< steps between overlap guards (particle guards: every step)
  bool guards = true;                 ///< runtime guards on (the default; off only to measure their cost)
  /// Fewer passes over the particles per step, bitwise the same as the separate passes: the
  /// neighbour list's displacement test inside the first kick-drift (kickDriftDisplacement), the
  /// second kick and the per-particle guard inside the force gather (GatherTail). Off: the
  /// separate passes, for the tests that show the identity and to measure the fusion.
  bool fuse_particle_passes = true;
  /// The gather skips a wall a particle does not touch while its history there is at rest
  /// (kernels/forces.hpp `wall_live`), bitwise the same as evaluating it. Off: every wall for
  /// every particle, for the test that shows the identity and to measure the skip.
  bool skip_resting_walls = true;
  BodyParams bodies{};                ///< rigid bodies (shear cell); none by default
};

/// Copy a host InitialState into freshly allocated Particles (mass and inertia of solid spheres,
/// gids 0..n-1). Shared by the Simulation and the benchmarks.
template <class Mem>
void fillParticles(Particles<Mem>& p, const InitialState& init) {
  const index_t n = index_t(init.radius.size());
  p.allocate(n);
  auto hx = Kokkos::create_mirror_view(p.x);
  auto hv = Kokkos::create_mirror_view(p.v);
  auto hw = Kokkos::create_mirror_view(p.w);
  auto hr = Kokkos::create_mirror_view(p.radius);
  auto hm = Kokkos::create_mirror_view(p.mass);
  auto hI = Kokkos::create_mirror_view(p.inertia);
  auto hs = Kokkos::create_mirror_view(p.species);
  auto hg = Kokkos::create_mirror_view(p.gid);
  for (index_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      hx(i, k) = init.x[3 * i + k];
      hv(i, k) = real(init.v[3 * i + k]);
      hw(i, k) = real(init.w[3 * i + k]);
    }
    const double r = init.radius[i];
    const double m = 4.0 / 3.0 * M_PI * r * r * r * init.density[i];
    hr(i) = real(r);
    hm(i) = real(m);
    hI(i) = real(0.4 * m * r * r);
    hs(i) = init.species[i];
    hg(i) = gid_t(i);
  }
  Kokkos::deep_copy(p.x, hx); Kokkos::deep_copy(p.v, hv); Kokkos::deep_copy(p.w, hw);
  Kokkos::deep_copy(p.radius, hr); Kokkos::deep_copy(p.mass, hm); Kokkos::deep_copy(p.inertia, hI);
  Kokkos::deep_copy(p.species, hs); Kokkos::deep_copy(p.gid, hg);
}

/// ModelT is Model<Normal, Tangential> with the cohesion given as a CohesionSet, or (tests, a
/// compile-time composition) Model<Normal, Tangential, Effects...>, whose effects become the set.
template <class Exec, class ModelT>
class Simulation final : public SimulationApi<Exec> {
 public:
  using exec_space = Exec;
  using mem = typename Exec::memory_space;
  using Model = ::dem::Model<typename ModelT::normal_law, typename ModelT::tangential_law>;
  using History = typename Model::History;
  using CohHistory = typename CohesionSet::History;
  template <class T> using View = Kokkos::View<T, mem>;

  Simulation(const InitialState& init, const Domain& dom, const WallSet& walls,
             const std::vector<PairMaterial>& table, int n_species, const SimulationParams& prm,
             const ModelT& model = ModelT{}, const CohesionSet& cohesion = CohesionSet{},
             const RollingSet& rolling = RollingSet{});

  /// Advance one velocity-Verlet step.
  void step() override;

  /// Seconds per phase of this process's steps (src/phase_clock.hpp).
  const PhaseClock& phases() const override { return clock_; }

  /// Record the wall loads in the force pass of the following steps (until called with false);
  /// a step without it pays one uniform branch per wall contact.
  void recordWallLoads(bool on) override {
    record_walls_ = on;
    if (on) allocateWallLoads();
  }

  /// The bodies after the last force pass (forces of that pass, velocities of the last kick).
  const BodyState& bodyState() const override { return lid_.state(); }
  /// Change the lid's full load W [N] or its damping rate gamma [1/s] from the next step on.
  void setLidLoad(double load_newton) override { lid_.setLoad(load_newton); }
  void setLidDamping(double gamma) override { lid_.setDamping(gamma); }
  /// True when the last completed step recorded the wall loads.
  bool wallLoadsRecorded() const override {
    return loads_step_ == step_ && step_ >= 0 && (dd_ || wall_load_.extent(0) > 0);  // decomposed: a rank may be empty
  }
  /// The loads of the last recorded step, one per wall (planes first, then the drum), each summed
  /// on the host over the particles in ascending particle id: bitwise the same for every backend
  /// and thread count. Throws std::logic_error when the last step did not record them.
  std::vector<WallLoad> wallLoads() const override;

  /// Throws GuardError when the state is non-finite, a particle has escaped, or (every
  /// guard_every steps) a contact is deeper than max_overlap_fraction of the smaller radius.
  /// `fused`: the per-particle guard ran inside this step's gather and found `fused_bad` (-1:
  /// none); else it is a pass of its own, here.
  /// Decomposed: the particle guard looks at this rank's own particles, and every rank stops when
  /// any rank's guard fires.
  void checkGuards(bool fused, index_t fused_bad) const;

  // --- checkpoints: everything that decides the future of the run, bit for bit ---
  // (src/simulation_checkpoint.hpp)
  void save(Checkpoint& c) const override;
  /// Continue from a checkpoint of the same scene and model (throws std::runtime_error if not).
  void restore(const Checkpoint& c) override;

  // --- state access (host side reads through mirrors made by the caller) ---
  const Particles<mem>& particles() const override { return p_; }
  Particles<mem>& particles() override { return p_; }
  const ContactList<mem>& contacts() const override { return cl_; }
  /// The pair forces of the last force pass, one row per listed slot (force on `first`).
  const SlotForces<mem>& slotForces() const override { return slot_forces_; }
  const HistoryStore<History, mem>& history() const { return hist_; }
  const View<History**>& wallHistory() const { return wall_hist_; }
  /// The gather's per (particle, wall) flags: 0 = history at rest there (kernels/forces.hpp).
  const View<std::uint8_t**>& wallLive() const { return wall_live_; }
  WallSet& walls() override { return walls_; }
  const Domain& domain() const override { return dom_; }
  double time() const override { return time_; }
  long stepCount() const override { return step_; }
  double dt() const override { return prm_.dt; }
  long rebuilds() const override { return rebuilds_; }
  /// The cohesive effects this run evaluates (mask 0: none).
  const CohesionSet& cohesion() const override { return coh_; }
  /// The named effects' per-slot and per-wall history (empty when no named effect keeps one).
  const EffectHistory<Exec, CohHistory>& cohesionHistory() const { return coh_h_; }
  /// The rolling resistance this run evaluates (kind None: none).
  const RollingSet& rolling() const override { return roll_; }
  /// Conserved liquid: the films (off: empty) and where the liquid is (film, bridges).
  const LiquidFilms<Exec>& liquid() const override { return liquid_; }
  LiquidTotals liquidTotals() const override;
  /// "thornton+mindlin+capillary+lubrication": the laws, the named effects in registry order, then
  /// the rolling law ("+rolling=epsd") when there is one, and "+liquid=conserved" with conserved
  /// liquid (so a checkpoint never resumes under the other liquid model).
  std::string modelName() const override;
  /// Largest surface gap at which the model or a named effect acts for this pair (0: contact only).
  double range(const PairInfo& pair) const override;

  /// Number of listed pairs in actual contact (overlap > 0). Decomposed: over every rank, each
  /// pair once (collective).
  index_t contactCount() const override;
  /// Number of listed pairs the model acts on (non-zero pair force in the last force pass): also
  /// adhesive necks and liquid bridges at a gap, not a plastic contact unloaded to zero force.
  index_t interactingCount() const override;
  /// Number of listed pairs (over every rank when decomposed; collective then).
  index_t listedPairs() const override { return total(ownSlots()); }

  // --- several ranks (src/simulation_parallel.hpp; src/parallel/decomposition.hpp) ---
  /// Split the run over the ranks of `comm`. Every rank must hold the same whole state: just
  /// constructed, or restored from one checkpoint. Throws std::runtime_error for what a decomposed
  /// run cannot do (rigid bodies, conserved liquid). Collective.
  void decompose(const Comm& comm, const DecompositionOptions& opt) override;
  bool decomposed() const override { return bool(dd_); }
  const Decomposition* decomposition() const override { return dd_.get(); }
  /// Bitwise OR of `flags` over the ranks (the flags themselves on one process).
  std::uint32_t agree(std::uint32_t flags) const override { return dd_ ? dd_->comm().anyOf(flags) : flags; }
  /// The whole run's checkpoint on every rank: save() on one process (collective when decomposed).
  void saveWhole(Checkpoint& c) const override;
  /// Every particle of the run (this rank's own storage when not decomposed), for outputs; with
  /// conserved liquid `film` gets the films. Collective when decomposed.
  void wholeParticles(Particles<mem>& out, View<real*>& film) const override;

 private:
  // --- several ranks (src/simulation_parallel.hpp) ---
  /// The particles this process integrates: all of them, or a rank's owned ones (stored first;
  /// the ghosts' forces, kicks and wall histories are their owners' business, and the ghosts' state
  /// is refreshed from the owners every step).
  Particles<mem> own() const {
    Particles<mem> q = p_;
    if (dd_) q.n = index_t(dd_->owned());
    return q;
  }
  void restoreResized(const Checkpoint& c);
  void migrate();
  void refreshGhosts();
  /// Slots [0, ownSlots()) have a first particle this rank owns (all slots on one process).
  index_t ownSlots() const;
  index_t total(index_t local) const { return dd_ ? index_t(dd_->comm().sum((long long)local)) : local; }
  /// Every rank's rows (row-major, ids.size() rows) and ids, concatenated in rank order.
  void gatherRows(std::vector<real>& rows, std::vector<std::int64_t>& ids) const;

  void allocateWallLoads() {
    const size_t cols = size_t(wall_load_columns) * size_t(walls_.count());
    if (wall_load_.extent(0) != size_t(p_.n) || wall_load_.extent(1) != cols)
      wall_load_ = View<real**>("dem::Simulation::wall_load", p_.n, cols);
  }

  void advanceWalls() {
    for (int k = 0; k < walls_.n_planes; ++k)
      for (int d = 0; d < 3; ++d) walls_.planes[k].point[d] += prm_.dt * walls_.planes[k].velocity[d];
  }

  /// The force passes; with `fuse_tail` the gather also applies the second kick and, with the
  /// guards on, returns the first particle the per-particle guard rejects (else -1).
  index_t computeForces(bool record_walls = false, bool fuse_tail = false);

  /// Host copy of row i of a View (one particle or slot), for messages.
  template <class V>
  static auto at(const V& v, index_t i) {
    if constexpr (V::rank == 2)
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                 Kokkos::subview(v, std::make_pair(i, i + 1), Kokkos::ALL()));
    else
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(v, std::make_pair(i, i + 1)));
  }
  std::string where() const;
  std::string describeParticle(index_t i) const;
  std::string describeContact(index_t s) const;

  /// Interaction range beyond contact of each species pair present, at the species' largest radii
  /// (row-major ns x ns; 0 for a species with no particle; host side: the laws' range() is
  /// host-callable). A dry model gives zeros.
  std::vector<double> pairRanges(const InitialState& init, int n_species) const;
  /// The largest of pairRanges: the halo of a decomposed run and the cell size.
  double interactionRange(const InitialState& init, int n_species) const;

  /// Wrap periodic coordinates, bin, maybe reorder by cell, detect, and carry history over.
  void rebuild(bool force_reorder);
  /// The wall histories were written or moved outside the gather: every (particle, wall) flag to
  /// "not known at rest", so the next gather evaluates each wall once and sets them again.
  void wallHistoriesUnknown(index_t n);

  void wrapPositions();

  Particles<mem> p_;
  Domain dom_;
  WallSet walls_;
  SimulationParams prm_;
  MaterialTable<mem> mat_;
  Model model_{};
  CohesionSet coh_;
  RollingSet roll_;

  ContactDetector<Exec> det_;
  Reorderer<Exec> reo_;
  ContactList<mem> cl_;
  HistoryStore<History, mem> hist_, hist_spare_;
  View<History**> wall_hist_, wall_scratch_;
  View<std::uint8_t**> wall_live_;  ///< the gather's "wall history not known to be at rest" flags
  EffectHistory<Exec, CohHistory> coh_h_{"history/cohesion"};
  EffectHistory<Exec, typename RollingSet::History> roll_h_{"history/rolling"};
  LiquidFilms<Exec> liquid_;
  View<index_t*> inv_;
  SlotForces<mem> slot_forces_;
  View<real**> wall_load_;      ///< per-particle wall loads of a recorded step (recordWallLoads)
  bool record_walls_ = false;
  bool has_bodies_ = false;     ///< prm_.bodies has body species (shear cell)
  LidBody<Exec> lid_;
  long loads_step_ = -1;        ///< the step whose force pass recorded wall_load_ (-1: none)
  double time_ = 0;
  long step_ = 0;
  long rebuilds_ = 0;
  Exec exec_;
  PhaseClock clock_;
  std::unique_ptr<Decomposition> dd_;  ///< this rank's part of a decomposed run (null: one process)
};

}  // namespace dem

#include "simulation_checkpoint.hpp"
#include "simulation_parallel.hpp"
#include "simulation_step.hpp"
#include "simulation_instances.hpp"

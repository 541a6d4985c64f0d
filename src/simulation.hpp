// One simulation: particle state, neighbour machinery, contact history, walls, and the step.
// Templated on the Kokkos execution space and the (normal, tangential) contact model;
// instantiated once per (backend, model) of src/dispatch.hpp. The cohesive effects a scene names
// are a runtime CohesionSet (include/dem/cohesion_set.hpp) with their own per-contact history,
// allocated only when a named effect keeps one. Host code (scene, I/O) stays out.
#pragma once
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint.hpp"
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
  BodyParams bodies{};                ///< rigid bodies (shear cell); none by default
};

/// The particles' load on one wall, summed over every particle (Simulation::wallLoads()).
struct WallLoad {
  double force[3] = {0, 0, 0};  ///< force of the particles on the wall [N]
  double torque_z = 0;          ///< their torque on the wall about the drum axis [N m] (0 for a plane)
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
class Simulation {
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
             const RollingSet& rolling = RollingSet{})
      : dom_(dom), walls_(walls), prm_(prm), coh_(cohesion), roll_(rolling) {
    model_.normal = model.normal;
    model_.tangential = model.tangential;
    if constexpr (!ModelT::is_dry) {
      if (cohesion.any()) throw std::logic_error("Simulation: cohesion given both in the model type and as a set");
      coh_ = cohesionSetOf(model.cohesion);
    }
    fillParticles(p_, init);
    const index_t n = p_.n;

    mat_.n_species = n_species;
    mat_.pair = View<PairMaterial**>("dem::Materials::pair", n_species + 1, n_species + 1);
    auto hp = Kokkos::create_mirror_view(mat_.pair);
    for (int a = 0; a <= n_species; ++a)
      for (int b = 0; b <= n_species; ++b) hp(a, b) = table[size_t(a) * (n_species + 1) + b];
    Kokkos::deep_copy(mat_.pair, hp);

    det_.skin = prm_.skin;
    det_.range = interactionRange(init, n_species);
    if (det_.range > 0) det_.setPairRanges(pairRanges(init, n_species), n_species);
    wall_hist_ = View<History**>("dem::History::walls", Model::has_history ? n : 0,
                                 Model::has_history ? walls_.count() : 0);
    coh_h_.init(coh_.keepsHistory(), n, walls_.count());
    roll_h_.init(roll_.keepsHistory(), n, walls_.count());
    liquid_.init(coh_, init.liquid, n);
    lid_ = LidBody<Exec>(prm_.bodies);
    has_bodies_ = lid_.any();
    if (has_bodies_) allocateWallLoads();
    rebuild(/*force_reorder=*/true);
    computeForces(has_bodies_);
    if (has_bodies_) lid_.update(p_, wall_load_, walls_, prm_.gravity, 0.0);
  }

  /// Advance one velocity-Verlet step.
  void step() {
    const bool rec = record_walls_ || has_bodies_;
    clock_.start();
    double displacement = -1;  // measured by the fused kick-drift, else by the rebuild test's own pass
    if (has_bodies_) {
      lid_.halfKick(prm_.dt, time_, walls_);
      kickBodies<Exec>(p_, real(prm_.dt), lid_.motion(), /*drift=*/true);
    } else if (prm_.fuse_particle_passes && det_.tracks(p_)) {
      displacement = kickDriftDisplacement<Exec>(own(), real(prm_.dt), det_.xRef(), dom_);
    } else {
      kickDrift<Exec>(own(), real(prm_.dt));
    }
    advanceWalls();
    clock_.lap(exec_, Phase::Integrate);
    if (dd_) refreshGhosts();  // the ghosts move with their owners
    clock_.lap(exec_, Phase::Comm);
    bool again = displacement >= 0 ? det_.needsRebuildAfter(displacement) : det_.needsRebuild(p_, dom_);
    if (dd_) {
      again = agree(again ? 1u : 0u) != 0;  // exact: one particle anywhere decides
      clock_.lap(exec_, Phase::Comm);
      if (again) migrate();
      clock_.lap(exec_, Phase::Migrate);
    }
    if (again) rebuild(false);
    clock_.lap(exec_, Phase::Detection);
    // Without bodies the second kick and the per-particle guard run inside the gather (one pass
    // over the particles instead of three: SimulationParams::fuse_particle_passes); with bodies the
    // lid's motion, which the kick needs, comes from the wall loads of the whole gather, so they
    // stay separate passes.
    const bool fuse = prm_.fuse_particle_passes && !has_bodies_;
    const index_t fused_bad = computeForces(rec, fuse);
    if (has_bodies_) {
      lid_.update(p_, wall_load_, walls_, prm_.gravity, time_ + prm_.dt);
      lid_.halfKick(prm_.dt, time_, walls_);
      kickBodies<Exec>(p_, real(prm_.dt), lid_.motion(), /*drift=*/false);
    } else if (!fuse) {
      kick<Exec>(own(), real(prm_.dt));
    }
    time_ += prm_.dt;
    ++step_;
    if (rec) loads_step_ = step_;
    clock_.lap(exec_, Phase::Integrate);
    checkGuards(fuse, fused_bad);
    clock_.lap(exec_, Phase::Guards);
    clock_.stop();
  }

  /// Seconds per phase of this process's steps (src/phase_clock.hpp).
  const PhaseClock& phases() const { return clock_; }

  /// Record the wall loads in the force pass of the following steps (until called with false);
  /// a step without it pays one uniform branch per wall contact.
  void recordWallLoads(bool on) {
    record_walls_ = on;
    if (on) allocateWallLoads();
  }

  /// The bodies after the last force pass (forces of that pass, velocities of the last kick).
  const BodyState& bodyState() const { return lid_.state(); }
  /// Change the lid's full load W [N] or its damping rate gamma [1/s] from the next step on.
  void setLidLoad(double load_newton) { lid_.setLoad(load_newton); }
  void setLidDamping(double gamma) { lid_.setDamping(gamma); }
  /// True when the last completed step recorded the wall loads.
  bool wallLoadsRecorded() const {
    return loads_step_ == step_ && step_ >= 0 && (dd_ || wall_load_.extent(0) > 0);  // decomposed: a rank may be empty
  }
  /// The loads of the last recorded step, one per wall (planes first, then the drum), each summed
  /// on the host over the particles in ascending particle id: bitwise the same for every backend
  /// and thread count. Throws std::logic_error when the last step did not record them.
  std::vector<WallLoad> wallLoads() const {
    if (!wallLoadsRecorded()) throw std::logic_error("wallLoads(): the last step did not record the wall loads");
    Kokkos::fence();
    const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_load_);
    const auto g = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
    const index_t n = dd_ ? index_t(dd_->owned()) : p_.n;
    std::vector<real> rows(h.data(), h.data() + size_t(n) * h.extent(1));
    std::vector<std::int64_t> ids(g.data(), g.data() + n);
    if (dd_) gatherRows(rows, ids);
    std::vector<WallLoad> out(size_t(walls_.count()));
    const size_t w = h.extent(1);
    for (const std::int64_t i : storageOrderById([&](size_t k) { return ids[k]; }, ids.size()))
      for (int k = 0; k < walls_.count(); ++k) {
        const size_t c = size_t(wall_load_columns * k);
        for (int d = 0; d < 3; ++d) out[size_t(k)].force[d] += double(rows[size_t(i) * w + c + size_t(d)]);
        out[size_t(k)].torque_z += double(rows[size_t(i) * w + c + 3]);
      }
    return out;
  }

  /// Throws GuardError when the state is non-finite, a particle has escaped, or (every
  /// guard_every steps) a contact is deeper than max_overlap_fraction of the smaller radius.
  /// `fused`: the per-particle guard ran inside this step's gather and found `fused_bad` (-1:
  /// none); else it is a pass of its own, here.
  /// Decomposed: the particle guard looks at this rank's own particles, and every rank stops when
  /// any rank's guard fires.
  void checkGuards(bool fused, index_t fused_bad) const {
    if (!prm_.guards) return;
    const index_t bad = fused ? fused_bad : firstBadParticle<Exec>(own(), dom_, walls_, real(prm_.escape_fraction));
    index_t s = -1;
    if (prm_.guard_every > 0 && step_ % prm_.guard_every == 0)
      s = firstDeepContact<Exec>(p_, cl_, dom_, real(prm_.max_overlap_fraction));
    if (dd_ && agree(bad >= 0 || s >= 0 ? 1u : 0u) != 0 && bad < 0 && s < 0)
      throw GuardError("guard: " + where() + ": a guard fired on another rank (its message is above)");
    if (bad >= 0) throw GuardError(describeParticle(bad));
    if (s >= 0) throw GuardError(describeContact(s));
  }

  void run(long steps) { for (long s = 0; s < steps; ++s) step(); }

  // --- checkpoints: everything that decides the future of the run, bit for bit ---
  // (src/simulation_checkpoint.hpp)
  void save(Checkpoint& c) const;
  /// Continue from a checkpoint of the same scene and model (throws std::runtime_error if not).
  void restore(const Checkpoint& c);

  // --- state access (host side reads through mirrors made by the caller) ---
  const Particles<mem>& particles() const { return p_; }
  Particles<mem>& particles() { return p_; }
  const ContactList<mem>& contacts() const { return cl_; }
  /// The pair forces of the last force pass, one row per listed slot (force on `first`).
  const SlotForces<mem>& slotForces() const { return slot_forces_; }
  const HistoryStore<History, mem>& history() const { return hist_; }
  const View<History**>& wallHistory() const { return wall_hist_; }
  WallSet& walls() { return walls_; }
  const Domain& domain() const { return dom_; }
  double time() const { return time_; }
  long stepCount() const { return step_; }
  double dt() const { return prm_.dt; }
  long rebuilds() const { return rebuilds_; }
  /// The cohesive effects this run evaluates (mask 0: none).
  const CohesionSet& cohesion() const { return coh_; }
  /// The rolling resistance this run evaluates (kind None: none).
  const RollingSet& rolling() const { return roll_; }
  /// Conserved liquid: the films (off: empty) and where the liquid is (film, bridges).
  const LiquidFilms<Exec>& liquid() const { return liquid_; }
  LiquidTotals liquidTotals() const { return liquid_.totals(cl_, coh_h_); }
  /// "thornton+mindlin+capillary+lubrication": the laws, the named effects in registry order, then
  /// the rolling law ("+rolling=epsd") when there is one, and "+liquid=conserved" with conserved
  /// liquid (so a checkpoint never resumes under the other liquid model).
  std::string modelName() const {
    return Model::name() + (coh_.any() ? "+" + coh_.names() : std::string()) +
           (roll_.any() ? "+rolling=" + roll_.name() : std::string()) +
           (coh_.conservesLiquid() ? "+liquid=conserved" : std::string());
  }
  /// Largest surface gap at which the model or a named effect acts for this pair (0: contact only).
  double range(const PairInfo& pair) const {
    double r = double(coh_.range(pair));
    if constexpr (HasRange<typename Model::normal_law>::value)
      r = std::max(r, double(model_.normal.range(pair.si, pair.sj, pair.Ri, pair.Rj)));
    return r;
  }

  /// Number of listed pairs in actual contact (overlap > 0). Decomposed: over every rank, each
  /// pair once (collective).
  index_t contactCount() const { return total(countContacts<Exec>(p_, cl_, dom_, ownSlots())); }
  /// Number of listed pairs the model acts on (non-zero pair force in the last force pass): also
  /// adhesive necks and liquid bridges at a gap, not a plastic contact unloaded to zero force.
  index_t interactingCount() const { return total(countActingSlots<Exec>(slot_forces_.f, ownSlots())); }
  /// Number of listed pairs (over every rank when decomposed; collective then).
  index_t listedPairs() const { return total(ownSlots()); }

  // --- several ranks (src/simulation_parallel.hpp; src/parallel/decomposition.hpp) ---
  /// Split the run over the ranks of `comm`. Every rank must hold the same whole state: just
  /// constructed, or restored from one checkpoint. Throws std::runtime_error for what a decomposed
  /// run cannot do (rigid bodies, conserved liquid). Collective.
  void decompose(const Comm& comm, const DecompositionOptions& opt);
  bool decomposed() const { return bool(dd_); }
  const Decomposition* decomposition() const { return dd_.get(); }
  /// Bitwise OR of `flags` over the ranks (the flags themselves on one process).
  std::uint32_t agree(std::uint32_t flags) const { return dd_ ? dd_->comm().anyOf(flags) : flags; }
  /// The whole run's checkpoint on every rank: save() on one process (collective when decomposed).
  void saveWhole(Checkpoint& c) const;
  /// Every particle of the run (this rank's own storage when not decomposed), for outputs; with
  /// conserved liquid `film` gets the films. Collective when decomposed.
  void wholeParticles(Particles<mem>& out, View<real*>& film) const;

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
  index_t computeForces(bool record_walls = false, bool fuse_tail = false) {
    slot_forces_.resize(cl_.n_slots);
    const EffectPasses<mem> fx{coh_, coh_h_.pairs(), coh_h_.walls(), roll_, roll_h_.pairs(), roll_h_.walls()};
    pairForces<Exec>(p_, cl_, dom_, mat_, model_, real(prm_.dt), hist_, slot_forces_, fx);
    clock_.lap(exec_, Phase::PairPass);
    const GatherTail tail{fuse_tail, fuse_tail && prm_.guards, dom_, real(prm_.escape_fraction)};
    const index_t bad = gatherForces<Exec>(own(), cl_, slot_forces_, walls_, mat_, model_, prm_.gravity, real(prm_.dt),
                                           wall_hist_, wall_load_, record_walls, fx, tail);
    clock_.lap(exec_, Phase::Gather);
    liquid_.exchange(p_, cl_, coh_h_);
    clock_.lap(exec_, Phase::Liquid);
    return bad;
  }

  /// Host copy of row i of a View (one particle or slot), for messages.
  template <class V>
  static auto at(const V& v, index_t i) {
    if constexpr (V::rank == 2)
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                 Kokkos::subview(v, std::make_pair(i, i + 1), Kokkos::ALL()));
    else
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(v, std::make_pair(i, i + 1)));
  }
  std::string where() const {
    return "step " + std::to_string(step_) + " (t = " + std::to_string(time_) + " s)";
  }
  std::string describeParticle(index_t i) const {
    const auto x = at(p_.x, i), v = at(p_.v, i), w = at(p_.w, i), f = at(p_.f, i), t = at(p_.t, i);
    const auto g = at(p_.gid, i), r = at(p_.radius, i), sp = at(p_.species, i);
    auto vec = [](const auto& a) {
      char b[160];
      std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g)", double(a(0, 0)), double(a(0, 1)), double(a(0, 2)));
      return std::string(b);
    };
    auto finite = [](const auto& a) {
      return std::isfinite(double(a(0, 0))) && std::isfinite(double(a(0, 1))) && std::isfinite(double(a(0, 2)));
    };
    std::string what;
    if (!finite(x)) what = "position is not finite";
    else if (!finite(v)) what = "velocity is not finite";
    else if (!finite(w)) what = "angular velocity is not finite";
    else if (!finite(f)) what = "force is not finite";
    else if (!finite(t)) what = "torque is not finite";
    else what = "left its walls or the domain";
    return "guard: " + where() + ": particle id " + std::to_string(g(0)) + " (species " + std::to_string(sp(0)) +
           ", radius " + std::to_string(double(r(0))) + " m) " + what + ": x = " + vec(x) + " m, v = " + vec(v) +
           " m/s, force = " + vec(f) + " N. The time step is probably too large for this collision (lower "
           "run.dt_fraction or raise run.max_impact_speed so the check is stricter), or the initial state overlaps.";
  }
  std::string describeContact(index_t s) const {
    const auto a = at(cl_.first, s)(0), b = at(cl_.second, s)(0);
    const auto xa = at(p_.x, a), xb = at(p_.x, b);
    const auto ra = at(p_.radius, a)(0), rb = at(p_.radius, b)(0);
    const auto ga = at(p_.gid, a)(0), gb = at(p_.gid, b)(0);
    const double pa[3] = {xa(0, 0), xa(0, 1), xa(0, 2)}, pb[3] = {xb(0, 0), xb(0, 1), xb(0, 2)};
    const double ov = double(ra + rb) - double(norm(dom_.separation(pa, pb)));
    return "guard: " + where() + ": contact between particle ids " + std::to_string(ga) + " and " +
           std::to_string(gb) + " overlaps by " + std::to_string(ov) + " m = " +
           std::to_string(ov / std::min(double(ra), double(rb))) + " x the smaller radius (limit " +
           std::to_string(prm_.max_overlap_fraction) + "). The particles are too soft for the impact speeds, "
           "or the time step is too large: lower run.dt_fraction, or raise youngs_modulus.";
  }

  /// Interaction range beyond contact of each species pair present, at the species' largest radii
  /// (row-major ns x ns; 0 for a species with no particle; host side: the laws' range() is
  /// host-callable). A dry model gives zeros.
  std::vector<double> pairRanges(const InitialState& init, int n_species) const {
    std::vector<double> out(size_t(n_species) * size_t(n_species), 0.0);
    if (!coh_.any() && !HasRange<typename Model::normal_law>::value) return out;
    std::vector<double> rmax(size_t(n_species), 0.0);
    for (size_t i = 0; i < init.radius.size(); ++i)
      rmax[size_t(init.species[i])] = std::max(rmax[size_t(init.species[i])], init.radius[i]);
    for (int a = 0; a < n_species; ++a)
      for (int b = 0; b < n_species; ++b)
        if (rmax[a] > 0 && rmax[b] > 0)  // the larger of the two orders: the list is symmetric
          out[size_t(a) * n_species + b] = std::max(range(PairInfo{a, b, real(rmax[a]), real(rmax[b])}),
                                                    range(PairInfo{b, a, real(rmax[b]), real(rmax[a])}));
    return out;
  }
  /// The largest of pairRanges: the halo of a decomposed run and the cell size.
  double interactionRange(const InitialState& init, int n_species) const {
    const std::vector<double> r = pairRanges(init, n_species);
    return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
  }

  /// Wrap periodic coordinates, bin, maybe reorder by cell, detect, and carry history over.
  void rebuild(bool force_reorder) {
    wrapPositions();
    clock_.lap(exec_, Phase::Detection);
    const bool reorder = force_reorder || (prm_.reorder_every > 0 && rebuilds_ % prm_.reorder_every == 0);
    if (reorder) {
      // The storage order from cells of the whole cutoff: blocks of particles that touch. (From
      // the search's half-size cells the settled bed's pair pass and gather ran 1.3x slower.)
      det_.buildCells(p_, dom_, 1.0);
      reo_.reorder(det_.cells, p_);
      remapWallHistory<Exec>(wall_hist_, reo_.perm, p_.n, wall_scratch_);
      coh_h_.reordered(reo_.perm, p_.n);
      roll_h_.reordered(reo_.perm, p_.n);
      liquid_.reordered(reo_.perm, p_.n);
    }
    clock_.lap(exec_, Phase::Remap);
    det_.buildCells(p_, dom_);
    det_.detect(p_, dom_);
    if (dd_) det_.keyByIndex(p_.n);  // a rank's ids are sparse; its storage did not move since the last list
    clock_.lap(exec_, Phase::Detection);
    if constexpr (Model::has_history) {
      if (rebuilds_ == 0) {
        hist_ = HistoryStore<History, mem>("dem::History::pairs", det_.list().n_slots);
      } else {
        remapHistory<Exec>(det_.previousList(), hist_, det_.previousGid(), det_.list(), det_.gid(), hist_spare_, inv_);
        std::swap(hist_, hist_spare_);
      }
    }
    coh_h_.detected(det_, rebuilds_ == 0, inv_);
    roll_h_.detected(det_, rebuilds_ == 0, inv_);
    cl_ = det_.list();
    ++rebuilds_;
    clock_.lap(exec_, Phase::Remap);
  }

  void wrapPositions() {
    const auto x = p_.x;
    const Domain dom = dom_;
    if (!(dom.periodic[0] || dom.periodic[1] || dom.periodic[2])) return;
    Kokkos::parallel_for("dem::Simulation::wrap", Kokkos::RangePolicy<Exec>(0, p_.n), KOKKOS_LAMBDA(const index_t i) {
      for (int k = 0; k < 3; ++k) x(i, k) = dom.wrap(k, x(i, k));
    });
  }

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

// Simulation's construction and step: the members that launch the kernels (the step, the force
// passes, the rebuild, the guards) and the host helpers around them. Defined outside the class so
// that the `extern template` declarations of src/simulation_instances.hpp keep every file but
// dem_core's src/run_*.cpp from compiling them again. Included by src/simulation.hpp.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace dem {

template <class Exec, class ModelT>
Simulation<Exec, ModelT>::Simulation(const InitialState& init, const Domain& dom, const WallSet& walls,
                                     const std::vector<PairMaterial>& table, int n_species,
                                     const SimulationParams& prm, const ModelT& model, const CohesionSet& cohesion,
                                     const RollingSet& rolling)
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
  wallHistoriesUnknown(n);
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

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::step() {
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
  // lid's motion, which the kick needs, comes from the wall loads of the whole gather, so the kick
  // stays a pass of its own, and the guard runs inside it.
  const bool fuse = prm_.fuse_particle_passes && !has_bodies_;
  index_t fused_bad = computeForces(rec, fuse);
  const bool fuse_body_guard = has_bodies_ && prm_.fuse_particle_passes && prm_.guards;
  if (has_bodies_) {
    lid_.update(p_, wall_load_, walls_, prm_.gravity, time_ + prm_.dt);
    lid_.halfKick(prm_.dt, time_, walls_);
    const KickGuard guard{fuse_body_guard ? own().n : 0, dom_, walls_, real(prm_.escape_fraction)};
    const index_t body_bad = kickBodies<Exec>(p_, real(prm_.dt), lid_.motion(), /*drift=*/false, guard);
    if (fuse_body_guard) fused_bad = body_bad;
  } else if (!fuse) {
    kick<Exec>(own(), real(prm_.dt));
  }
  time_ += prm_.dt;
  ++step_;
  if (rec) loads_step_ = step_;
  clock_.lap(exec_, Phase::Integrate);
  checkGuards(fuse || fuse_body_guard, fused_bad);
  clock_.lap(exec_, Phase::Guards);
  clock_.stop();
}

template <class Exec, class ModelT>
std::vector<WallLoad> Simulation<Exec, ModelT>::wallLoads() const {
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

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::checkGuards(bool fused, index_t fused_bad) const {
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

template <class Exec, class ModelT>
LiquidTotals Simulation<Exec, ModelT>::liquidTotals() const { return liquid_.totals(cl_, coh_h_); }

template <class Exec, class ModelT>
std::string Simulation<Exec, ModelT>::modelName() const {
  return Model::name() + (coh_.any() ? "+" + coh_.names() : std::string()) +
         (roll_.any() ? "+rolling=" + roll_.name() : std::string()) +
         (coh_.conservesLiquid() ? "+liquid=conserved" : std::string());
}

template <class Exec, class ModelT>
double Simulation<Exec, ModelT>::range(const PairInfo& pair) const {
  double r = double(coh_.range(pair));
  if constexpr (HasRange<typename Model::normal_law>::value)
    r = std::max(r, double(model_.normal.range(pair.si, pair.sj, pair.Ri, pair.Rj)));
  return r;
}

template <class Exec, class ModelT>
index_t Simulation<Exec, ModelT>::contactCount() const { return total(countContacts<Exec>(p_, cl_, dom_, ownSlots())); }

template <class Exec, class ModelT>
index_t Simulation<Exec, ModelT>::interactingCount() const { return total(countActingSlots<Exec>(slot_forces_.f, ownSlots())); }

template <class Exec, class ModelT>
index_t Simulation<Exec, ModelT>::computeForces(bool record_walls, bool fuse_tail) {
  slot_forces_.resize(cl_.n_slots);
  const EffectPasses<mem> fx{coh_, coh_h_.pairs(), coh_h_.walls(), roll_, roll_h_.pairs(), roll_h_.walls()};
  pairForces<Exec>(p_, cl_, dom_, mat_, model_, real(prm_.dt), hist_, slot_forces_, fx);
  clock_.lap(exec_, Phase::PairPass);
  const GatherTail tail{fuse_tail, fuse_tail && prm_.guards, dom_, real(prm_.escape_fraction)};
  const index_t bad = gatherForces<Exec>(own(), cl_, slot_forces_, walls_, mat_, model_, prm_.gravity, real(prm_.dt),
                                         wall_hist_, wall_load_, record_walls, fx, tail, wall_live_);
  clock_.lap(exec_, Phase::Gather);
  liquid_.exchange(p_, cl_, coh_h_);
  clock_.lap(exec_, Phase::Liquid);
  return bad;
}

template <class Exec, class ModelT>
std::string Simulation<Exec, ModelT>::where() const {
  return "step " + std::to_string(step_) + " (t = " + std::to_string(time_) + " s)";
}

template <class Exec, class ModelT>
std::string Simulation<Exec, ModelT>::describeParticle(index_t i) const {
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

template <class Exec, class ModelT>
std::string Simulation<Exec, ModelT>::describeContact(index_t s) const {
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

template <class Exec, class ModelT>
std::vector<double> Simulation<Exec, ModelT>::pairRanges(const InitialState& init, int n_species) const {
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

template <class Exec, class ModelT>
double Simulation<Exec, ModelT>::interactionRange(const InitialState& init, int n_species) const {
  const std::vector<double> r = pairRanges(init, n_species);
  return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::wallHistoriesUnknown(index_t n) {
  if (!(Model::rest_out_of_contact && prm_.skip_resting_walls && walls_.count() > 0)) {
    wall_live_ = View<std::uint8_t**>();
    return;
  }
  if (index_t(wall_live_.extent(0)) != n || int(wall_live_.extent(1)) != walls_.count())
    wall_live_ = View<std::uint8_t**>(Kokkos::view_alloc("dem::History::walls_live", Kokkos::WithoutInitializing), n,
                                      walls_.count());
  Kokkos::deep_copy(exec_, wall_live_, std::uint8_t(1));
}

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::rebuild(bool force_reorder) {
  wrapPositions();
  clock_.lap(exec_, Phase::Detection);
  const bool reorder = force_reorder || (prm_.reorder_every > 0 && rebuilds_ % prm_.reorder_every == 0);
  if (reorder) {
    // The storage order from cells of the whole cutoff: blocks of particles that touch. (From
    // the search's half-size cells the settled bed's pair pass and gather ran 1.3x slower.)
    det_.buildCells(p_, dom_, 1.0);
    reo_.reorder(det_.cells, p_);
    remapWallHistory<Exec>(wall_hist_, reo_.perm, p_.n, wall_scratch_);
    wallHistoriesUnknown(p_.n);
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

template <class Exec, class ModelT>
void Simulation<Exec, ModelT>::wrapPositions() {
  const auto x = p_.x;
  const Domain dom = dom_;
  if (!(dom.periodic[0] || dom.periodic[1] || dom.periodic[2])) return;
  Kokkos::parallel_for("dem::Simulation::wrap", Kokkos::RangePolicy<Exec>(0, p_.n), KOKKOS_LAMBDA(const index_t i) {
    for (int k = 0; k < 3; ++k) x(i, k) = dom.wrap(k, x(i, k));
  });
}

}  // namespace dem

// Rolling resistance laws: the torque a contact exerts against the relative rolling of its two bodies
// (J. Ai, J.-F. Chen, J. M. Rotter & J. Y. Ooi, "Assessment of rolling resistance models in discrete
// element simulations", Powder Technol. 206 (2011) 269-282; their models A and C). Units: torques
// [N m], angular velocities [rad/s], stiffness k_r [N m/rad], inertia [kg m^2]. See
// docs/rolling-resistance.md for when to use which.
//
// Shared definitions (both laws):
//  * omega_r = (w_i - w_j) - ((w_i - w_j).n) n : the ROLLING part of the relative angular velocity,
//    i.e. perpendicular to the contact normal n. Ai et al. write the relative angular velocity
//    w_i - w_j; in 3-D its component along n is twisting (torsion), which a rolling law must not resist,
//    so only the rolling part is kept here (the two coincide in planar motion). The returned torque is perpendicular
//    to n and acts on i; the partner j receives -M (a pure couple: no force, and the pair's angular
//    momentum is conserved).
//  * R_r = R_i R_j / (R_i + R_j), the rolling radius (Ai et al.'s choice); wall (R_j -> infinity): R_r = R_i.
//  * I_r = 1 / (1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)), the equivalent rolling inertia
//    (Ai et al.'s definition, each body's moment of inertia about its contact point); wall: I_r = I_i + m_i R_i^2.
//  * M_m = mu_r R_r Fn, the limiting rolling torque. Fn <= 0 (no load, or adhesive tension) gives no
//    rolling resistance and clears the history.
//
// ConstantTorqueRolling ("constant_torque", Ai et al. model A, after Zhou et al., Physica A 269
// (1999) 536, and others):
//      M = -M_m omega_r / |omega_r|
//    Regularisation (no division by zero, no torque at omega_r = 0): the unit vector is replaced by
//      omega_r / max(|omega_r|, omega_c),   omega_c = M_m dt / I_r,
//    i.e. M = -min(M_m, I_r |omega_r| / dt) omega_r/|omega_r|: the torque never removes more relative
//    rolling velocity in one step than there is (for an isolated contact). A sphere rolling on a plane
//    therefore stops in finite time with omega exactly 0 instead of chattering. I_r <= 0 or dt <= 0
//    falls back to the bare sign (omega_c = 0; exactly zero torque at omega_r = 0 only).
//    Consequence, inherent to model A (Ai et al.'s main criticism of it): the torque does not depend on the
//    rotation history, so it cannot hold a static torque without motion. Under a driving torque T below
//    M_m (a sphere on a slope below its rolling angle) the regularised law creeps at the steady
//    omega_r = T dt / I_r (vanishing with dt, but never zero); the bare sign law oscillates about
//    omega_r = 0 with an amplitude ~ M_m dt / I_r. Both are measured in tests/test_rolling_law.cpp.
//
// EpsdRolling ("epsd", elastic-plastic spring-dashpot, Ai et al. model C, after Iwashita & Oda,
// J. Eng. Mech. 124 (1998) 285):
//      M = M_k + M_d
//      M_k <- R(M_k) - k_r omega_r dt,  |M_k| <= M_m   (spring, truncated at M_m: full mobilisation)
//      k_r = 2.25 kn mu_r^2 R_r^2                        (Ai et al.'s choice)
//      M_d = -C_r omega_r   while |R(M_k) - k_r omega_r dt| < M_m,   0 once the spring is at its limit
//      C_r = eta_r 2 sqrt(I_r k_r)                        (damping switched off at the limit: their f = 0)
//    kn [N/m] is the normal stiffness at the current overlap, supplied by the caller (the normal law
//    knows it): the linear spring constant, or the tangent stiffness dFn/dalpha = (3/2) Fn/alpha =
//    2 E* a for Hertz. R(M_k) rotates the stored spring torque onto the plane normal to the current n and
//    rescales it to its old magnitude (the same rotation the tangential springs of linear_coulomb.hpp and
//    mindlin.hpp apply to Ft). The spring holds a static torque: a sphere on a slope with tan(alpha) <
//    mu_r comes to rest with |M_k| = m g R sin(alpha) (and rolls, at constant M_m, above it).
//    Explicit stability needs dt < 2 / sqrt(k_r / I_r) (with damping somewhat less); for a sphere on a
//    plane sqrt(k_r / I_r) = 1.27 mu_r sqrt(kn / m), below the normal contact frequency for mu_r < 0.8,
//    so the normal law's time step suffices.
//
// Both laws return a finite torque for any finite input (norms and directions are taken with
// rollingNorm / rollingUnit, which, unlike detail::safeNorm / safeUnit, also handle subnormal vectors).
// In single precision the incremental spring cannot resolve increments k_r |omega_r| dt below about
// eps |M_k| (eps = 1.2e-7): a resting contact may creep at up to ~2 eps |M_k| / (k_r dt) (measured in the
// tests: ~1e-7 rad/s for a 1 mm bead with dt = 1 us).
//
// Per-pair coefficients: mu_r[si][sj] (and eta_r[si][sj] for epsd), index n_species = the wall, built on
// the host from per-species values by the ARITHMETIC MEAN, x_ij = (x_i + x_j)/2 (the wall's own value
// for species-wall pairs). Rationale: mu_r R_r is the lever arm by which the normal force's centre is
// displaced from the centre line by the asperities and shape deviations of both surfaces; both bodies
// contribute, and a rough body keeps half its resistance against an ideally smooth one (a min or
// geometric-mean rule would switch it off). A like pair gets its species' value exactly.
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/contact.hpp"
#include "dem/laws/linear_coulomb.hpp"

namespace dem {

/// What a rolling law sees of a contact, filled by the engine each step.
struct RollingState {
  Vec3 n = {0, 0, 1};        ///< unit normal i -> j (particle -> wall)
  Vec3 w_rel = {0, 0, 0};    ///< w_i - w_j [rad/s] (wall: w_i - the wall's); the law keeps the rolling part
  real R_star = 0;           ///< rolling radius R_i R_j/(R_i + R_j); wall: R_i [m]
  real Fn = 0;               ///< normal force magnitude on i, repulsive > 0 [N]
  real kn = 0;               ///< normal stiffness dFn/dalpha at the current overlap [N/m] (epsd only)
  real I_r = 0;              ///< equivalent rolling inertia (rollingInertia) [kg m^2]
  real dt = 0;               ///< time step [s]
};

namespace detail {
/// |v| for any finite v, subnormal components included (detail::safeNorm divides by the largest
/// component, whose reciprocal overflows when it is subnormal: NaN). Non-finite v gives a non-finite
/// result.
KOKKOS_INLINE_FUNCTION real rollingNorm(Vec3 v) {
  real s = math::max(math::abs(v.x), math::max(math::abs(v.y), math::abs(v.z)));
  if (!(s > real(0)) || !math::isfinite(s)) return s;
  const real n2 = norm2(v);
  if (n2 > kNorm2Lo && n2 < kNorm2Hi) return math::sqrt(n2);
  constexpr real kUp = real(18446744073709551616.0);  // 2^64, exact; 1/s stays finite after it
  const bool tiny = s < real(1) / kUp;
  if (tiny) {
    v = v * kUp;
    s = s * kUp;
  }
  const real r = s * norm(v * (real(1) / s));
  return tiny ? r * (real(1) / kUp) : r;
}
/// v / |v| for finite non-zero v (subnormal included); zero otherwise.
KOKKOS_INLINE_FUNCTION Vec3 rollingUnit(Vec3 v) {
  const real s = math::max(math::abs(v.x), math::max(math::abs(v.y), math::abs(v.z)));
  if (!(s > real(0)) || !math::isfinite(s)) return zero3();
  constexpr real kUp = real(18446744073709551616.0);
  const Vec3 w = s < real(1) / kUp ? v * kUp : v;
  const Vec3 u = w * (real(1) / math::max(math::abs(w.x), math::max(math::abs(w.y), math::abs(w.z))));
  return u * (real(1) / norm(u));
}
/// Rolling radius R_i R_j / (R_i + R_j); Rj <= 0 means a wall (infinite radius): R_i.
KOKKOS_INLINE_FUNCTION real rollingRadius(real Ri, real Rj) {
  if (!(Rj > real(0))) return Ri;
  const real s = Ri + Rj;
  return s > real(0) ? Ri * Rj / s : real(0);
}
/// Moment of inertia of a body about its contact point, I + m R^2 [kg m^2].
KOKKOS_INLINE_FUNCTION real contactPointInertia(real I, real m, real R) { return I + m * R * R; }
/// Equivalent rolling inertia 1/(1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)); Jj <= 0 means a wall
/// (infinite inertia): Ji. Arguments are the contact-point inertias (contactPointInertia).
KOKKOS_INLINE_FUNCTION real rollingInertia(real Ji, real Jj) {
  if (!(Jj > real(0))) return Ji;
  if (!(Ji > real(0))) return Jj;
  return Ji * (Jj / (Ji + Jj));
}
}  // namespace detail

/// No rolling resistance (the empty default of a model's rolling slot).
struct NoRolling {
  static constexpr const char* name = "none";
  static constexpr bool needs_stiffness = false;
  using History = NoHistory;
  KOKKOS_INLINE_FUNCTION Vec3 torque(int, int, const RollingState&, History&) const { return zero3(); }
};

/// Ai et al. (2011) model A: constant-magnitude torque against the relative rolling velocity.
struct ConstantTorqueRolling {
  static constexpr const char* name = "constant_torque";
  static constexpr bool needs_stiffness = false;  ///< RollingState::kn is not read
  static constexpr int kMaxPairs = 5;             ///< kMaxSpecies (4) + the wall
  using History = NoHistory;

  real mu_r[kMaxPairs][kMaxPairs] = {};  ///< rolling friction coefficient per pair [-]; index n_species = wall

  /// The law for a given coefficient: rolling resistance torque on i [N m].
  KOKKOS_INLINE_FUNCTION static Vec3 torqueFor(real mu, const RollingState& s) {
    const real Mm = mu * s.R_star * s.Fn;
    if (!(Mm > real(0))) return zero3();
    const Vec3 w = tangential(s.w_rel, s.n);
    const real wn = detail::rollingNorm(w);
    if (!(wn > real(0)) || !math::isfinite(wn)) return zero3();  // at rest (or no direction): no torque
    const bool capped = s.I_r > real(0) && s.dt > real(0);
    const real wc = capped ? Mm * s.dt / s.I_r : real(0);  // regularisation scale omega_c
    if (wn > wc) return -Mm * detail::rollingUnit(w);     // the model A torque
    return w * (-s.I_r / s.dt);                            // below omega_c: -I_r omega_r / dt
  }

  KOKKOS_INLINE_FUNCTION Vec3 torque(int si, int sj, const RollingState& s, History&) const {
    return torqueFor(mu_r[si][sj], s);
  }
};

/// Ai et al. (2011) model C: elastic-plastic spring-dashpot rolling resistance.
struct EpsdRolling {
  static constexpr const char* name = "epsd";
  static constexpr bool needs_stiffness = true;  ///< RollingState::kn must be filled
  static constexpr int kMaxPairs = 5;            ///< kMaxSpecies (4) + the wall

  struct History {
    Vec3 Mk;  ///< spring torque on i [N m], perpendicular to the normal it was last evaluated with
    /// i <-> j: the torque on the new i is -M_k (n and omega_r change sign too, so the law is unchanged).
    KOKKOS_FORCEINLINE_FUNCTION void flip() { Mk = -Mk; }
  };

  real mu_r[kMaxPairs][kMaxPairs] = {};   ///< rolling friction coefficient per pair [-]; index n_species = wall
  real eta_r[kMaxPairs][kMaxPairs] = {};  ///< rolling damping ratio per pair [-] (0.3 is a common choice)

  /// Rolling stiffness k_r = 2.25 kn mu_r^2 R_r^2 [N m/rad] (Ai et al. 2011).
  KOKKOS_INLINE_FUNCTION static real stiffness(real mu, real kn, real R) {
    return real(2.25) * kn * (mu * R) * (mu * R);
  }

  /// The law for given coefficients: total rolling torque on i [N m]; h.Mk is updated to the new
  /// spring torque (the damping part is not stored).
  KOKKOS_INLINE_FUNCTION static Vec3 torqueFor(real mu, real eta, const RollingState& s, History& h) {
    const real Mm = mu * s.R_star * s.Fn;
    if (!(Mm > real(0))) {
      h.Mk = zero3();
      return zero3();
    }
    const Vec3 w = tangential(s.w_rel, s.n);
    const real kr = stiffness(mu, math::max(s.kn, real(0)), s.R_star);
    const Vec3 trial = detail::rotateOntoPlane(h.Mk, s.n) - (kr * s.dt) * w;
    const real T = detail::rollingNorm(trial);
    const bool full = !(T < Mm);  // full mobilisation: spring at its limit, no damping
    Vec3 Mk = trial;
    if (full) {  // truncate, keeping the direction (or, if the trial overflowed, against the rolling)
      const Vec3 e = math::isfinite(T) ? detail::rollingUnit(trial) : -detail::rollingUnit(w);
      Mk = Mm * e;
    }
    h.Mk = Mk;
    if (full) return Mk;
    const real Cr = eta * real(2) * math::sqrt(math::max(s.I_r, real(0)) * kr);
    return Mk - Cr * w;
  }

  KOKKOS_INLINE_FUNCTION Vec3 torque(int si, int sj, const RollingState& s, History& h) const {
    return torqueFor(mu_r[si][sj], eta_r[si][sj], s, h);
  }
};

namespace detail {
inline void checkRollingSpecies(std::size_t n, const char* who) {
  constexpr std::size_t kMax = ConstantTorqueRolling::kMaxPairs - 1;
  if (n < 1 || n > kMax)
    throw std::invalid_argument(std::string(who) + ": need 1.." + std::to_string(kMax) + " species, got " +
                                std::to_string(n));
}
inline void checkRollingCoefficient(double x, const char* who, const char* what) {
  if (!(x >= 0) || !std::isfinite(x))
    throw std::invalid_argument(std::string(who) + ": " + what + " must be finite and >= 0");
}
/// t[i][j] = (v_i + v_j)/2 over species + wall (index n = wall; the wall-wall entry is unused, 0).
template <int N>
void meanTable(real (&t)[N][N], const std::vector<double>& v, double wall) {
  const int n = int(v.size());
  auto val = [&](int i) { return i == n ? wall : v[std::size_t(i)]; };
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      t[i][j] = (i > n || j > n || (i == n && j == n)) ? real(0) : real(0.5 * (val(i) + val(j)));
}
}  // namespace detail

/// Host builder: rolling friction coefficient per species and of the walls; pairs by the arithmetic mean.
inline ConstantTorqueRolling makeConstantTorqueRolling(const std::vector<double>& mu_r_species, double wall_mu_r) {
  const char* who = "constant_torque rolling";
  detail::checkRollingSpecies(mu_r_species.size(), who);
  for (double m : mu_r_species) detail::checkRollingCoefficient(m, who, "rolling friction");
  detail::checkRollingCoefficient(wall_mu_r, who, "wall rolling friction");
  ConstantTorqueRolling law;
  detail::meanTable(law.mu_r, mu_r_species, wall_mu_r);
  return law;
}

/// Host builder: rolling friction and damping ratio per species and of the walls; pairs by the
/// arithmetic mean of each. One damping ratio per species, or a single value for all species.
inline EpsdRolling makeEpsdRolling(const std::vector<double>& mu_r_species, double wall_mu_r,
                                   const std::vector<double>& eta_r_species, double wall_eta_r) {
  const char* who = "epsd rolling";
  detail::checkRollingSpecies(mu_r_species.size(), who);
  for (double m : mu_r_species) detail::checkRollingCoefficient(m, who, "rolling friction");
  detail::checkRollingCoefficient(wall_mu_r, who, "wall rolling friction");
  std::vector<double> eta = eta_r_species;
  if (eta.size() == 1) eta.assign(mu_r_species.size(), eta_r_species[0]);
  if (eta.size() != mu_r_species.size())
    throw std::invalid_argument("epsd rolling: one rolling damping ratio per species (or one for all)");
  for (double e : eta) detail::checkRollingCoefficient(e, who, "rolling damping ratio");
  detail::checkRollingCoefficient(wall_eta_r, who, "wall rolling damping ratio");
  EpsdRolling law;
  detail::meanTable(law.mu_r, mu_r_species, wall_mu_r);
  detail::meanTable(law.eta_r, eta, wall_eta_r);
  return law;
}

}  // namespace dem

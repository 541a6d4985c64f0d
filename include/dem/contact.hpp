// What a contact law sees: host-computed pair material constants and the per-step contact
// geometry/kinematics the force kernel builds. Laws never see a View or an index.
//
// Conventions (all laws):
//  * n is the unit normal pointing from particle i to particle j (or from the particle to
//    the wall), overlap alpha = R_i + R_j - |x_j - x_i| (> 0 in contact).
//  * v_rel is the velocity of i's contact point relative to j's contact point, including
//    rotation; vt = tangential part of v_rel. The tangential displacement increment of i
//    relative to j in one step is ds = vt * dt.
//  * A normal law returns the normal force magnitude Fn acting on i along -n (repulsive > 0,
//    attractive < 0). A tangential law returns the tangential force vector acting on i.
//  * History structs are trivially copyable and are stored per contact slot "as seen from i".
//    When the pair order flips (i<->j after a reorder) the remap kernel calls `flip()`, which
//    negates vector quantities that are defined as "on i".
#pragma once
#include "dem/vec3.hpp"

namespace dem {

/// Constants of a species pair (or species-wall pair), computed on the host once.
struct PairMaterial {
  real E_star = 0;        ///< 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2              (eq. 4.6) [Pa]
  real G_star = 0;        ///< 1/G* = (2-nu1)/G1 + (2-nu2)/G2 (Mindlin)               [Pa]
  real mu = 0;            ///< Coulomb sliding friction coefficient
  real yield_stress = 0;  ///< contact yield pressure p_y (Thornton's sigma_y); 0 = elastic [Pa]
};

/// Per-contact, per-step geometry and kinematics.
struct ContactState {
  real overlap = 0;       ///< alpha [m]
  real overlap_rate = 0;  ///< d(alpha)/dt [m/s] (positive when approaching)
  real R_star = 0;        ///< effective radius (eq. 4.7); for a concave wall 1/R* = 1/R - 1/R_wall
  real m_star = 0;        ///< effective mass [kg]
  Vec3 n = {0, 0, 1};     ///< unit normal i -> j
  Vec3 vt = {0, 0, 0};    ///< tangential relative velocity of i w.r.t. j at the contact [m/s]
  real dt = 0;            ///< time step [s]
};

/// What the branch-free law forms (`forceFast`, see include/dem/model.hpp) report: how many
/// checks failed, i.e. where the fast form gave up and the reference law must evaluate the
/// slot. A real rather than a bool so that it stays an ordinary vector value in the vectorised
/// pair pass (gcc 12 cannot vectorise selects between AVX-512 mask registers).
struct FastStatus {
  real failed = 0;
  /// Count a failure unless c holds.
  KOKKOS_FORCEINLINE_FUNCTION void require(bool c) { failed += c ? real(0) : real(1); }
  KOKKOS_FORCEINLINE_FUNCTION bool ok() const { return failed == real(0); }
};

/// An empty history for laws that keep none.
struct NoHistory {
  KOKKOS_FORCEINLINE_FUNCTION void flip() {}
};

}  // namespace dem

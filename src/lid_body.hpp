// The shear cell's rigid bodies on the host: the lid's equation of motion and the bodies' loads
// (BodyParams below; the kernels are kernels/bodies.hpp and the body-aware integrator in
// kernels/integrate.hpp). Simulation calls halfKick() around each step's kicks, update() after
// each force pass, and pack()/unpack() for checkpoints; a scene without bodies has none of it.
#pragma once
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "dem/bodies.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "kernels/bodies.hpp"

namespace dem {

/// The rigid bodies of a shear cell (include/dem/bodies.hpp): which species are frozen into the
/// fixed floor and into the lid, the planes that back them, and the lid's equation of motion. The
/// lid moves streamwise (+x) at `lid_speed` from `shear_start` on and is free along y:
///   M dV/dt = F_y - r(t) W - gamma M V,   r(t) = min(1, t / load_ramp)  (1 when load_ramp = 0),
/// V >= -approach_speed until the bed carries the full load (the lid is lowered, not dropped),
/// F_y the particles' force on the lid (its beads and its plane), W = M g + P A its full load
/// (weight plus the applied pressure), integrated by velocity Verlet with the particles.
struct BodyParams {
  BodyMotion motion;          ///< species roles (no body species: no bodies, nothing is paid)
  int fixed_plane = -1;       ///< wall index of the plane backing the fixed body (-1: none)
  int lid_plane = -1;         ///< wall index of the lid's plane (-1: none); it moves with the lid
  int side_walls[2] = {-1, -1};  ///< walls whose loads are reported too (-1: none)
  double lid_mass = 0;        ///< M [kg] (> 0 when the lid has particles or a plane)
  double lid_load = 0;        ///< W: the full downward load on the lid [N]
  double lid_damping = 0;     ///< gamma [1/s]
  double load_ramp = 0;       ///< [s]
  double lid_speed = 0;       ///< U [m/s]
  double shear_start = 0;     ///< time the lid starts moving streamwise [s]
  double speed_ramp = 0;      ///< the streamwise speed rises linearly from 0 to U over this time [s]
  /// Until it has landed the lid is lowered, not dropped: its downward speed is capped at this
  /// (0 = no cap), as a ring is set down on the bed. Landed: the particles carry its full load
  /// (F_y >= W once the load ramp is over); from then on it is free.
  double approach_speed = 0;
  bool any() const { return motion.any(); }
};

/// The state of the bodies after the last force pass (Simulation::bodyState()).
struct BodyState {
  double lid_height = 0;          ///< the lid plane's y [m] (NaN without a lid plane)
  double lid_vx = 0, lid_vy = 0;  ///< [m/s]
  double lid_load = 0;            ///< the load r(t) W acting now [N]
  bool landed = false;            ///< the particles have carried the lid's full load (approach over)
  double landed_time = -1;        ///< when [s] (-1: not yet)
  double force_lid[3] = {0, 0, 0};    ///< force of the particles on the lid [N]
  double force_fixed[3] = {0, 0, 0};  ///< force of the particles on the fixed body (floor) [N]
  double force_side[2][3] = {};       ///< force of the particles on each side wall [N]
};

/// The lid's integration state and the bodies' last loads. All host side but the load sums.
template <class Exec>
class LidBody {
 public:
  using mem = typename Exec::memory_space;

  LidBody() = default;
  explicit LidBody(const BodyParams& b) : b_(b) {}
  bool any() const { return b_.any(); }
  /// The species roles and the lid's velocity, as the integrator reads them.
  const BodyMotion& motion() const { return b_.motion; }
  const BodyState& state() const { return body_state_; }
  void setLoad(double load_newton) { b_.lid_load = load_newton; }
  void setDamping(double gamma) { b_.lid_damping = gamma; }

  /// Half a velocity-Verlet kick of the lid's vertical velocity (capped while it is being lowered:
  /// BodyParams::approach_speed), then its velocity at the step's start time `time` onto the
  /// kernels and the lid's plane.
  void halfKick(double dt, double time, WallSet& walls) {
    const BodyParams& b = b_;
    lid_vy_ += 0.5 * dt * lid_ay_;
    if (b.approach_speed > 0 && !body_state_.landed && lid_vy_ < -b.approach_speed) lid_vy_ = -b.approach_speed;
    setVelocity(time, walls);
  }

  /// The lid's integration state and the last body loads, for checkpoints (bitwise restarts).
  std::vector<double> pack() const {
    const BodyState& st = body_state_;
    std::vector<double> v = {lid_vy_, lid_ay_, st.lid_height, st.lid_vx, st.lid_vy, st.lid_load, st.landed ? 1.0 : 0.0,
                             st.landed_time};
    for (int d = 0; d < 3; ++d) v.insert(v.end(), {st.force_lid[d], st.force_fixed[d], st.force_side[0][d], st.force_side[1][d]});
    return v;
  }
  void unpack(const std::vector<double>& v) {
    if (v.size() != 20) throw std::runtime_error("checkpoint bodies/lid has the wrong size");
    BodyState& st = body_state_;
    lid_vy_ = v[0]; lid_ay_ = v[1]; st.lid_height = v[2]; st.lid_vx = v[3]; st.lid_vy = v[4]; st.lid_load = v[5];
    st.landed = v[6] != 0.0;
    st.landed_time = v[7];
    for (int d = 0; d < 3; ++d) {
      st.force_lid[d] = v[size_t(8 + 4 * d)];
      st.force_fixed[d] = v[size_t(9 + 4 * d)];
      st.force_side[0][d] = v[size_t(10 + 4 * d)];
      st.force_side[1][d] = v[size_t(11 + 4 * d)];
    }
  }

  /// Sum the loads of the last force pass on the bodies and the lid's acceleration at time t
  /// from them: (F_y - r(t) W) / M - gamma V.
  void update(const Particles<mem>& p, const Kokkos::View<real**, mem>& wall_load, const WallSet& walls, Vec3 gravity,
              double t) {
    const BodyParams& b = b_;
    bodyLoads<Exec>(p, b.motion, wall_load, b.fixed_plane, b.lid_plane, b.side_walls,
                    (b.side_walls[0] >= 0) + (b.side_walls[1] >= 0), gravity, body_scratch_, body_out_);
    const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), body_out_);
    BodyState& st = body_state_;
    for (int d = 0; d < 3; ++d) {
      st.force_fixed[d] = h(body_load_fixed + d);
      st.force_lid[d] = h(body_load_lid + d);
      for (int k = 0; k < 2; ++k) st.force_side[k][d] = b.side_walls[k] >= 0 ? h(body_load_extra + 3 * k + d) : 0.0;
    }
    const double ramp = b.load_ramp > 0 ? std::min(1.0, t / b.load_ramp) : 1.0;
    st.lid_load = ramp * b.lid_load;
    st.lid_height = b.lid_plane >= 0 ? walls.planes[b.lid_plane].point[1] : std::nan("");
    if (!st.landed && ramp >= 1.0 && b.lid_load > 0 && st.force_lid[1] >= b.lid_load) {
      st.landed = true;
      st.landed_time = t;
    }
    if (b.lid_mass > 0) lid_ay_ = (st.force_lid[1] - st.lid_load) / b.lid_mass - b.lid_damping * lid_vy_;
  }

 private:
  /// The lid's velocity at time t (streamwise once shearing, vertical from the integration), into
  /// the motion the kernels read and onto the lid's plane.
  void setVelocity(double t, WallSet& walls) {
    BodyParams& b = b_;
    const double ramp = b.speed_ramp > 0 ? std::min(1.0, (t - b.shear_start) / b.speed_ramp) : 1.0;
    const double vx = t >= b.shear_start ? b.lid_speed * ramp : 0.0;
    b.motion.lid_v[0] = real(vx);
    b.motion.lid_v[1] = real(lid_vy_);
    b.motion.lid_v[2] = real(0);
    if (b.lid_plane >= 0) {
      PlaneWall& pl = walls.planes[b.lid_plane];
      pl.velocity[0] = real(vx);
      pl.velocity[1] = real(lid_vy_);
      pl.velocity[2] = real(0);
    }
    body_state_.lid_vx = vx;
    body_state_.lid_vy = lid_vy_;
  }

  BodyParams b_;
  double lid_vy_ = 0, lid_ay_ = 0;  ///< the lid's vertical velocity [m/s] and acceleration [m/s^2]
  BodyState body_state_;
  Kokkos::View<double**, mem> body_scratch_;
  Kokkos::View<double*, mem> body_out_;
};

}  // namespace dem

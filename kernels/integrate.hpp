// Velocity-Verlet (Stormer) integration of translation and rotation (eq. 4.1-4.2), split as
// kick-drift before the force evaluation and kick after it. Spheres: the inertia tensor is
// isotropic, so dw/dt = T / I.
#pragma once
#include <Kokkos_Core.hpp>
#include <cmath>

#include "dem/bodies.hpp"
#include "dem/particles.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/guards.hpp"

namespace dem {

template <class Exec>
void kickDrift(const Particles<typename Exec::memory_space>& p, real dt) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "dem::Integrate::kickDrift", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
        for (int k = 0; k < 3; ++k) {
          pt.v(i, k) += h * pt.f(i, k) * im;
          pt.w(i, k) += h * pt.t(i, k) * iI;
          pt.x(i, k) += double(dt) * double(pt.v(i, k));
        }
      });
}

/// kickDrift() and, in the same pass, the neighbour list's rebuild test: the largest displacement
/// since the last build (x_ref, minimum image), as maxDisplacement() measures it. The arithmetic
/// of both, so the same bits and the same rebuild decision without a pass of its own (the fused
/// step, SimulationParams::fuse_particle_passes). x_ref must hold p.n rows.
template <class Exec>
double kickDriftDisplacement(const Particles<typename Exec::memory_space>& p, real dt,
                             const Kokkos::View<double* [3], typename Exec::memory_space>& x_ref, const Domain& dom) {
  const auto pt = p;
  const auto xr = x_ref;
  const real h = real(0.5) * dt;
  const MinImage img(dom);
  double m2 = 0;
  Kokkos::parallel_reduce(
      "dem::Integrate::kickDrift+displacement", Kokkos::RangePolicy<Exec>(0, p.n),
      KOKKOS_LAMBDA(const index_t i, double& m) {
        const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          pt.v(i, k) += h * pt.f(i, k) * im;
          pt.w(i, k) += h * pt.t(i, k) * iI;
          pt.x(i, k) += double(dt) * double(pt.v(i, k));
          const double d = img(k, pt.x(i, k) - xr(i, k));
          d2 += d * d;
        }
        if (d2 > m) m = d2;
      },
      Kokkos::Max<double>(m2));
  return std::sqrt(m2);
}

/// The second kick. Ordinary steps apply it inside the force gather instead (kernels/forces.hpp,
/// GatherTail: the same arithmetic); this pass serves steps with rigid bodies and the tests.
template <class Exec>
void kick(const Particles<typename Exec::memory_space>& p, real dt) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "dem::Integrate::kick", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
        for (int k = 0; k < 3; ++k) {
          pt.v(i, k) += h * pt.f(i, k) * im;
          pt.w(i, k) += h * pt.t(i, k) * iI;
        }
      });
}

/// kickDrift (drift = true) or kick (drift = false) for a state with rigid bodies (BodyMotion):
/// free particles as kickDrift / kick; a body's particles take the body's velocity (0 for the
/// fixed body, lid_v for the lid) and no spin, and drift with it. Scenes without bodies use
/// kickDrift and kick and pay nothing for this branch.
/// With `guard.n` > 0, the per-particle guard (firstBadParticle's test, after the kick) of the
/// particles i < guard.n in the same pass: the first one it rejects is returned, else -1.
struct KickGuard {
  index_t n = 0;  ///< guard the particles below this index (the owned ones); 0: no guard
  Domain dom{};
  WallSet walls{};
  real escape_fraction = 0;
};

template <class Exec>
index_t kickBodies(const Particles<typename Exec::memory_space>& p, real dt, const BodyMotion& bodies, bool drift,
                   const KickGuard& guard = {}) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  const BodyMotion b = bodies;
  const KickGuard g = guard;
  index_t bad = p.n;
  Kokkos::parallel_reduce(
      "dem::Integrate::kickBodies", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i, index_t& m) {
        const int role = b.roleOf(pt.species(i));
        if (role == kFree) {
          const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
          for (int k = 0; k < 3; ++k) {
            pt.v(i, k) += h * pt.f(i, k) * im;
            pt.w(i, k) += h * pt.t(i, k) * iI;
          }
        } else {
          for (int k = 0; k < 3; ++k) {
            pt.v(i, k) = role == kLidBody ? b.lid_v[k] : real(0);
            pt.w(i, k) = real(0);
          }
        }
        if (drift)
          for (int k = 0; k < 3; ++k) pt.x(i, k) += double(dt) * double(pt.v(i, k));
        if (i < g.n && i < m && !particleOk(pt, i, g.dom, g.walls, g.escape_fraction)) m = i;
      },
      Kokkos::Min<index_t>(bad));
  return bad < p.n ? bad : -1;
}

}  // namespace dem

// Particle state as structure-of-arrays Kokkos Views. Device Views are the only truth;
// host mirrors are made at the I/O and analysis edge only.
#pragma once
#include <Kokkos_Core.hpp>
#include <string>

#include "dem/types.hpp"
#include "dem/vec3.hpp"

namespace dem {

template <class MemSpace>
struct Particles {
  using memory_space = MemSpace;
  template <class T> using View = Kokkos::View<T, MemSpace>;

  index_t n = 0;
  View<double* [3]> x;     ///< position [m] (always double: absolute coordinates)
  View<real* [3]> v;       ///< velocity [m/s]
  View<real* [3]> w;       ///< angular velocity [rad/s]
  View<real* [3]> f;       ///< force [N]
  View<real* [3]> t;       ///< torque [N m]
  View<real*> radius;      ///< [m]
  View<real*> mass;        ///< [kg]
  View<real*> inertia;     ///< moment of inertia (2/5 m R^2 for a solid sphere) [kg m^2]
  View<int*> species;      ///< material/species index
  View<gid_t*> gid;        ///< global id, 0..n-1, stable across reorders

  Particles() = default;
  explicit Particles(index_t n_) { allocate(n_); }

  void allocate(index_t n_) {
    n = n_;
    x = View<double* [3]>("dem::Particles::x", n);
    v = View<real* [3]>("dem::Particles::v", n);
    w = View<real* [3]>("dem::Particles::w", n);
    f = View<real* [3]>("dem::Particles::f", n);
    t = View<real* [3]>("dem::Particles::t", n);
    radius = View<real*>("dem::Particles::radius", n);
    mass = View<real*>("dem::Particles::mass", n);
    inertia = View<real*>("dem::Particles::inertia", n);
    species = View<int*>("dem::Particles::species", n);
    gid = View<gid_t*>("dem::Particles::gid", n);
  }
};

/// Load a row of a [n][3] View as a Vec3 (device-callable).
template <class V>
KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const V& view, index_t i) {
  return {real(view(i, 0)), real(view(i, 1)), real(view(i, 2))};
}
template <class V>
KOKKOS_FORCEINLINE_FUNCTION void store3(const V& view, index_t i, Vec3 a) {
  view(i, 0) = a.x;
  view(i, 1) = a.y;
  view(i, 2) = a.z;
}

}  // namespace dem

// A tiny POD 3-vector for kernels (Eigen stays on the host).
#pragma once
#include "dem/math.hpp"
#include "dem/types.hpp"

namespace dem {

struct Vec3 {
  real x, y, z;
};

KOKKOS_FORCEINLINE_FUNCTION Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(real s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(Vec3 a, real s) { return {s * a.x, s * a.y, s * a.z}; }
/// One division and three multiplications (the reciprocal may differ from a.x / s in the last bit).
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator/(Vec3 a, real s) {
  const real r = real(1) / s;
  return {a.x * r, a.y * r, a.z * r};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3& operator+=(Vec3& a, Vec3 b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
KOKKOS_FORCEINLINE_FUNCTION Vec3& operator-=(Vec3& a, Vec3 b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
KOKKOS_FORCEINLINE_FUNCTION real dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
KOKKOS_FORCEINLINE_FUNCTION real norm2(Vec3 a) { return dot(a, a); }
KOKKOS_FORCEINLINE_FUNCTION real norm(Vec3 a) { return math::sqrt(dot(a, a)); }
/// Component of a in the plane normal to the unit vector n.
KOKKOS_FORCEINLINE_FUNCTION Vec3 tangential(Vec3 a, Vec3 n) { return a - dot(a, n) * n; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 zero3() { return {real(0), real(0), real(0)}; }

}  // namespace dem

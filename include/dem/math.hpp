// Math shims: Kokkos 3.4 keeps the device math functions in Kokkos::Experimental; 3.6+ moved
// them to Kokkos::. Everything device-side calls dem::math::*, never std:: directly.
#pragma once
#include <Kokkos_Core.hpp>

#include <type_traits>

namespace dem {
namespace math {
#if KOKKOS_VERSION >= 30600
namespace km = ::Kokkos;
#else
namespace km = ::Kokkos::Experimental;
#endif

template <class T> KOKKOS_FORCEINLINE_FUNCTION T sqrt(T x) { return km::sqrt(x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T cbrt(T x) { return km::cbrt(x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T pow(T x, T y) { return km::pow(x, y); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T exp(T x) { return km::exp(x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T log(T x) { return km::log(x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T abs(T x) { return x < T(0) ? -x : x; }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T min(T a, T b) { return a < b ? a : b; }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T max(T a, T b) { return a > b ? a : b; }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION bool isfinite(T x) { return km::isfinite(x); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T sq(T x) { return x * x; }
/// x^{3/2} for x >= 0 (returns 0 for x <= 0).
template <class T> KOKKOS_FORCEINLINE_FUNCTION T pow32(T x) { return x > T(0) ? x * km::sqrt(x) : T(0); }
template <class T> KOKKOS_FORCEINLINE_FUNCTION T floor(T x) { return km::floor(x); }

/// Cube root of x >= 0 in plain arithmetic (no libm call), so that a loop using it can be
/// vectorised: an exponent-bit first guess (the most significant 32 bits of x divided by 3 plus
/// a bias, as in fdlibm's cbrt; relative error < 4 %; 32-bit integers, which vector units
/// divide by a constant) refined by three Halley steps y <- y (y^3 + 2x) / (2 y^3 + x), whose
/// error cubes each time (4e-2 -> 1e-5 -> 1e-15 -> ulp). Measured: max relative error a few ulp
/// against std::cbrt over [1e-300, 1e300] in double and [1e-36, 1e36] in float
/// (tests/test_laws.cpp). Returns 0 for x <= 0 and for x below the smallest normal number;
/// valid up to 1e307 (2 y^3 must not overflow).
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T cbrtPositive(T x) {
  static_assert(sizeof(T) == 8 || sizeof(T) == 4, "float or double");
  constexpr T tiny = sizeof(T) == 8 ? T(2.2250738585072014e-308) : T(1.17549435e-38f);
  const bool ok = x >= tiny;
  const T xs = ok ? x : T(1);
  T y;
  if constexpr (sizeof(T) == 8) {
    unsigned long long i;
    __builtin_memcpy(&i, &xs, sizeof(T));
    const unsigned int hi = (unsigned int)(i >> 32) / 3u + 0x2a9f7893u;
    i = (unsigned long long)hi << 32;
    __builtin_memcpy(&y, &i, sizeof(T));
  } else {
    unsigned int i;
    __builtin_memcpy(&i, &xs, sizeof(T));
    i = i / 3u + 0x2a5137a0u;
    __builtin_memcpy(&y, &i, sizeof(T));
  }
  for (int k = 0; k < 3; ++k) {
    const T y3 = y * y * y;
    y *= (y3 + T(2) * xs) / (T(2) * y3 + xs);  // the ratio first: no overflow of y x
  }
  return ok ? y : T(0);
}

/// Largest finite value of float or double.
template <class T>
KOKKOS_FORCEINLINE_FUNCTION constexpr T finiteMax() {
  static_assert(sizeof(T) == 8 || sizeof(T) == 4, "float or double");
  if constexpr (sizeof(T) == 8) return T(1.7976931348623157e308);
  else return T(3.40282347e38f);
}

constexpr double pi = 3.14159265358979323846;
}  // namespace math
}  // namespace dem

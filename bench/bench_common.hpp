// Shared pieces of the benchmarks: a dense periodic test bed, manual timing with fences, and the
// counters every benchmark reports.
//
// Test bed ("jittered overlapping simple-cubic lattice"): n = m^3 spheres on a simple-cubic lattice
// of spacing a in a periodic cube of side m a, radii r_i = r0 (1 + 0.02 u_i), u_i ~ U(-1, 1), with
// 2 r0 = 1.04 a (each of the 6 lattice neighbours overlaps by ~4% of a) and Gaussian position
// jitter sigma = 0.02 a per axis (clipped at 3 sigma). Solid fraction
//     phi = (4/3) pi r0^3 / a^3 = (pi/6) 1.04^3 ~= 0.589,
// ~5.5 contacts per particle (a pair touches when a + Delta < r_i + r_j, Delta ~ N(0, 0.028 a)),
// like a settled bed; generated in O(n) (1e6 particles in well under a second). Unlike a random
// packing, next-nearest neighbours sit at sqrt(2) a, beyond the skin, so the list holds ~1.1 listed
// pairs per contact (a random bed: ~1.5-2) and a cell holds ~1.5 particles. Units: r0 = 1 mm,
// soft glass-like material (E = 5 MPa, nu = 0.3, rho = 2500 kg/m^3, mu = 0.5, Thornton yield
// pressure p_y = 0.127 E*, i.e. yield overlap alpha_y = 0.04 R*, so most contacts are plastic).
// Time step: 0.2 x the Rayleigh step dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (eq. 4.3 of
// the dissertation, as in src/timestep.hpp). Skin 0.1 x the smallest diameter (as the peers run).
#pragma once
#include <Kokkos_Core.hpp>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dem/domain.hpp"
#include "dem/materials.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "simulation.hpp"

namespace dem::bench {

template <class Exec> inline const char* backendName();
#if defined(KOKKOS_ENABLE_SERIAL)
template <> inline const char* backendName<Kokkos::Serial>() { return "serial"; }
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
template <> inline const char* backendName<Kokkos::OpenMP>() { return "openmp"; }
#endif

struct BedSpec {
  double r0 = 1e-3;          ///< nominal radius [m]
  double overlap = 0.04;     ///< 2 r0 = (1 + overlap) a
  double jitter = 0.02;      ///< position jitter / a
  double poly = 0.02;        ///< radius half-width / r0
  double density = 2500;     ///< [kg/m^3]
  BodyMaterial body{5e6, 0.3, 0.5, 0};  ///< yield stress set in materials()
  unsigned seed = 12345;
};

/// The whole host-side description of the bed: what a Simulation is built from.
struct BedSetup {
  InitialState init;
  Domain dom;
  std::vector<PairMaterial> table;  ///< 2 x 2: species 0 and the wall
  double dt = 0, skin = 0, drum_radius = 0;
  index_t n = 0;
};

/// Lattice side m = round(cbrt(n_target)); n = m^3.
inline BedSetup makeBed(long n_target, const BedSpec& s = {}) {
  BedSetup b;
  const int m = std::max(3, int(std::lround(std::cbrt(double(n_target)))));
  const index_t n = index_t(m) * m * m;
  b.n = n;
  const double a = 2 * s.r0 / (1 + s.overlap), L = m * a;
  for (int k = 0; k < 3; ++k) {
    b.dom.lo[k] = 0;
    b.dom.hi[k] = L;
    b.dom.periodic[k] = true;
  }
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto& in = b.init;
  in.x.resize(3 * size_t(n));
  in.v.assign(3 * size_t(n), 0.0);
  in.w.assign(3 * size_t(n), 0.0);
  in.radius.resize(n);
  in.density.assign(n, s.density);
  in.species.assign(n, 0);
  double rmin = 1e300;
  size_t i = 0;
  for (int iz = 0; iz < m; ++iz)
    for (int iy = 0; iy < m; ++iy)
      for (int ix = 0; ix < m; ++ix, ++i) {
        const int c[3] = {ix, iy, iz};
        for (int k = 0; k < 3; ++k) {
          const double g = std::max(-3.0, std::min(3.0, gauss(rng)));
          in.x[3 * i + k] = b.dom.wrap(k, (c[k] + 0.5 + s.jitter * g) * a);
        }
        in.radius[i] = s.r0 * (1 + s.poly * uni(rng));
        rmin = std::min(rmin, in.radius[i]);
      }
  // Materials: Thornton yield overlap alpha_y = (pi p_y / (2 E*))^2 R* = 0.04 R*.
  BodyMaterial body = s.body;
  body.yield_stress = 0;
  const double E_star = combine(body, body).E_star;
  body.yield_stress = 0.4 * E_star / M_PI;  // pi p_y / (2 E*) = 0.2
  b.table = {combine(body, body), combine(body, body), combine(body, body), combine(body, body)};
  const double G = body.E / (2 * (1 + body.nu));
  b.dt = 0.2 * M_PI * rmin * std::sqrt(s.density / G) / (0.1631 * body.nu + 0.8766);
  b.skin = 0.1 * 2 * rmin;  // 0.1 d as in the peer comparison (the engine default is 0.05 d since 2026-12-12)
  // Drum about the box's z axis, slightly inside the xy square's circumcircle: only the corner
  // columns (~5% of the particles, like a tumbler's rim layer) touch it; everyone else evaluates
  // the drum geometry and the law's out-of-contact branch, as in a tumbler.
  b.drum_radius = 0.98 * std::sqrt(0.5) * L;
  return b;
}


/// One-at-a-time cache of a (large) fixture, keyed by a string: the benchmarks of one
/// (size, backend, model) run consecutively, so each bed is generated once and freed before the
/// next (a 1e6 bed with its lists is ~1 GB).
struct FixtureCache {
  std::string key;
  std::shared_ptr<void> obj;
  template <class T, class Make>
  T& get(const std::string& k, Make&& make) {
    if (k != key || !obj) {
      obj.reset();  // free the old one first
      key = k;
      obj = std::shared_ptr<void>(make());
    }
    return *static_cast<T*>(obj.get());
  }
  void clear() { obj.reset(); key.clear(); }
};
inline FixtureCache& cache() {
  static FixtureCache c;
  return c;
}

/// Wall-clock, process-CPU and calling-thread-CPU accumulators for the manually timed region.
struct Timer {
  double wall = 0, cpu = 0, cpu_main = 0;
  long iters = 0;
  static double clockNow(clockid_t id) {
    timespec ts;
    clock_gettime(id, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }
  /// Time f() between fences on Exec; reports the wall time to the benchmark.
  template <class Exec, class F>
  void time(benchmark::State& st, F&& f) {
    Exec().fence();
    const double c0 = clockNow(CLOCK_PROCESS_CPUTIME_ID), m0 = clockNow(CLOCK_THREAD_CPUTIME_ID);
    const auto t0 = std::chrono::steady_clock::now();
    f();
    Exec().fence();
    const auto t1 = std::chrono::steady_clock::now();
    cpu += clockNow(CLOCK_PROCESS_CPUTIME_ID) - c0;
    cpu_main += clockNow(CLOCK_THREAD_CPUTIME_ID) - m0;
    const double w = std::chrono::duration<double>(t1 - t0).count();
    wall += w;
    ++iters;
    st.SetIterationTime(w);
  }
};

/// The counters every kernel benchmark reports (plain values; repetition aggregates take medians):
///   N                      particles
///   ns_per_ps              wall ns per particle per call ("particle-step" for per-step kernels)
///   cpu_ns_per_ps          process CPU ns per particle per call (all threads; includes spinning)
///   cpu_main_ns_per_ps     CPU ns of the calling (master) thread per particle per call
///   Mps_per_s              million particle-calls per second
///   Mcontacts_per_s        million contacts (overlapping pairs) per second
///   contacts_per_p         contacts (overlapping pairs) per particle, C / N
///   coordination           contacts per particle counted at both ends, 2 C / N (z of a bed)
///   pairs_per_contact      listed pairs (slots) per contact
inline void setCounters(benchmark::State& st, const Timer& t, double n, double contacts, double slots) {
  if (t.iters == 0 || t.wall <= 0) return;
  const double per_call = t.wall / double(t.iters);
  st.counters["N"] = n;
  st.counters["ns_per_ps"] = 1e9 * per_call / n;
  st.counters["cpu_ns_per_ps"] = 1e9 * t.cpu / double(t.iters) / n;
  st.counters["cpu_main_ns_per_ps"] = 1e9 * t.cpu_main / double(t.iters) / n;
  st.counters["Mps_per_s"] = 1e-6 * n / per_call;
  st.counters["Mcontacts_per_s"] = 1e-6 * contacts / per_call;
  st.counters["contacts_per_p"] = contacts / n;
  st.counters["coordination"] = 2 * contacts / n;
  st.counters["pairs_per_contact"] = contacts > 0 ? slots / contacts : 0;
}

}  // namespace dem::bench

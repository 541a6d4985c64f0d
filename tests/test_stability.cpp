// Stability suite ("hard cases stay numerically stable"): short runs of few particles through the
// full Simulation step, each asserting a finite state, bounded energy (no gain where the physics
// only dissipates, conservation within a stated tolerance where it conserves), no particle
// through its walls, and momentum conservation for wall-free pairs. Cases and tolerances are
// documented in docs/stability.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dem/laws/capillary.hpp"
#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/lubrication.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/restitution.hpp"
#include "dem/laws/thornton.hpp"
#include "dem/laws/thornton_ning.hpp"
#include "model_factory.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"
#include "timestep.hpp"

namespace t_stability {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::Serial;  // few particles: thread start-up would dominate
using HM = Model<HertzNormal, MindlinTangential>;
using HC = Model<HertzNormal, LinearCoulombTangential>;
using HN = Model<HertzNormal, NoTangential>;
using TM = Model<ThorntonNormal, MindlinTangential>;
using TNY = Model<ThorntonNingNormal, ThorntonYinTangential>;
using WET = Model<ThorntonNormal, MindlinTangential, CapillaryBridge, Lubrication>;

std::string scenePath(const char* name) { return std::string(DEM_SOURCE_DIR) + "/scenes/" + name; }

// ---------------------------------------------------------------- host-side state and measures
struct Snap {
  index_t n = 0;
  std::vector<double> x, v, w, f;  // 3n each, in engine order
  std::vector<double> r, m, I;
  std::vector<long> gid;
  int of(long id) const { return int(std::find(gid.begin(), gid.end(), id) - gid.begin()); }
  double X(long id, int k) const { return x[3 * of(id) + k]; }
  double V(long id, int k) const { return v[3 * of(id) + k]; }
};

template <class Sim>
Snap snap(const Sim& sim) {
  const auto& p = sim.particles();
  Snap s;
  s.n = p.n;
  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.w);
  auto hf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.f);
  auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  auto hm = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.mass);
  auto hI = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.inertia);
  auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  for (index_t i = 0; i < p.n; ++i) {
    for (int k = 0; k < 3; ++k) {
      s.x.push_back(hx(i, k)); s.v.push_back(double(hv(i, k)));
      s.w.push_back(double(hw(i, k))); s.f.push_back(double(hf(i, k)));
    }
    s.r.push_back(double(hr(i))); s.m.push_back(double(hm(i))); s.I.push_back(double(hI(i)));
    s.gid.push_back(long(hg(i)));
  }
  return s;
}

/// Translational + rotational kinetic energy [J].
double kinetic(const Snap& s) {
  double e = 0;
  for (index_t i = 0; i < s.n; ++i)
    for (int k = 0; k < 3; ++k) e += 0.5 * s.m[i] * s.v[3 * i + k] * s.v[3 * i + k] + 0.5 * s.I[i] * s.w[3 * i + k] * s.w[3 * i + k];
  return e;
}
std::vector<double> momentum(const Snap& s) {
  std::vector<double> P(3, 0.0);
  for (index_t i = 0; i < s.n; ++i)
    for (int k = 0; k < 3; ++k) P[k] += s.m[i] * s.v[3 * i + k];
  return P;
}
bool finite(const Snap& s) {
  for (const auto* a : {&s.x, &s.v, &s.w, &s.f})
    for (double q : *a)
      if (!std::isfinite(q)) return false;
  return true;
}
/// Empty if every centre is on the inner side of every wall (and inside the domain on
/// non-periodic axes, with `slack` x radius tolerance), else a description of the first offender.
std::string outside(const Snap& s, const WallSet& walls, const Domain& dom, double max_wall_overlap_frac = 1.0) {
  for (index_t i = 0; i < s.n; ++i) {
    const double xi[3] = {s.x[3 * i], s.x[3 * i + 1], s.x[3 * i + 2]};
    for (int w = 0; w < walls.count(); ++w) {
      const double ov = double(walls.contact(w, xi, real(s.r[i])).overlap);
      if (!(ov < max_wall_overlap_frac * s.r[i]))
        return "particle id " + std::to_string(s.gid[i]) + " overlaps wall " + std::to_string(w) + " by " +
               std::to_string(ov / s.r[i]) + " radii";
    }
    for (int k = 0; k < 3; ++k)
      if (!dom.periodic[k] && !(xi[k] >= dom.lo[k] && xi[k] <= dom.hi[k]))
        return "particle id " + std::to_string(s.gid[i]) + " left the domain on axis " + std::to_string(k);
  }
  return "";
}
/// Largest pair overlap / smaller radius (brute force, minimum image; negative: a gap).
double maxPairOverlap(const Snap& s, const Domain& dom) {
  double q = -std::numeric_limits<double>::infinity();
  for (index_t i = 0; i < s.n; ++i)
    for (index_t j = i + 1; j < s.n; ++j) {
      const Vec3 d = dom.separation(&s.x[3 * i], &s.x[3 * j]);
      q = std::max(q, (s.r[i] + s.r[j] - double(norm(d))) / std::min(s.r[i], s.r[j]));
    }
  return q;
}
/// Hertz elastic energy (8/15) E* sqrt(R*) alpha^{5/2} of every pair and wall contact [J].
double hertzEnergy(const Snap& s, const Domain& dom, const WallSet& walls, double Es_pair, double Es_wall) {
  double U = 0;
  for (index_t i = 0; i < s.n; ++i) {
    for (index_t j = i + 1; j < s.n; ++j) {
      const Vec3 d = dom.separation(&s.x[3 * i], &s.x[3 * j]);
      const double a = s.r[i] + s.r[j] - double(norm(d));
      if (a > 0) U += 8.0 / 15.0 * Es_pair * std::sqrt(s.r[i] * s.r[j] / (s.r[i] + s.r[j])) * std::pow(a, 2.5);
    }
    for (int w = 0; w < walls.count(); ++w) {
      const double a = double(walls.contact(w, &s.x[3 * i], real(s.r[i])).overlap);
      if (a > 0) U += 8.0 / 15.0 * Es_wall * std::sqrt(s.r[i]) * std::pow(a, 2.5);
    }
  }
  return U;
}

// ---------------------------------------------------------------- set-up helpers
struct Body { double x, y, z, vx, vy, vz, r, rho; int sp; };
InitialState state(const std::vector<Body>& b) {
  InitialState s;
  for (const Body& q : b) {
    s.x.insert(s.x.end(), {q.x, q.y, q.z});
    s.v.insert(s.v.end(), {q.vx, q.vy, q.vz});
    s.w.insert(s.w.end(), {0.0, 0.0, 0.0});
    s.radius.push_back(q.r);
    s.density.push_back(q.rho);
    s.species.push_back(q.sp);
  }
  return s;
}
/// (n+1)^2 table, index n = the wall.
std::vector<PairMaterial> table(const std::vector<BodyMaterial>& sp, const BodyMaterial& wall) {
  std::vector<BodyMaterial> b = sp;
  b.push_back(wall);
  std::vector<PairMaterial> t;
  for (const auto& a : b)
    for (const auto& c : b) t.push_back(combine(a, c));
  return t;
}
Domain cube(double lo, double hi, bool periodic = false) {
  Domain d;
  for (int k = 0; k < 3; ++k) { d.lo[k] = lo; d.hi[k] = hi; d.periodic[k] = periodic; }
  return d;
}
PlaneWall plane(double px, double py, double pz, double nx, double ny, double nz) {
  return PlaneWall{{px, py, pz}, {real(nx), real(ny), real(nz)}, {0, 0, 0}};
}
/// Floor y = 0 and four side planes of the box [0, L] x [0, inf) x [0, L].
WallSet openBox(double L) {
  WallSet w;
  w.n_planes = 5;
  w.planes[0] = plane(0, 0, 0, 0, 1, 0);
  w.planes[1] = plane(0, 0, 0, 1, 0, 0);
  w.planes[2] = plane(L, 0, 0, -1, 0, 0);
  w.planes[3] = plane(0, 0, 0, 0, 0, 1);
  w.planes[4] = plane(0, 0, L, 0, 0, -1);
  return w;
}
double sphereMass(double r, double rho) { return 4.0 / 3.0 * M_PI * r * r * r * rho; }
double estar(const BodyMaterial& a, const BodyMaterial& b) { return double(combine(a, b).E_star); }

/// Random non-overlapping positions in [lo+r, hi-r] (x, z) x [ylo, yhi], radii given.
std::vector<Body> randomPack(const std::vector<double>& radii, const std::vector<int>& species, double rho,
                             double L, double ylo, double yhi, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Body> out;
  for (size_t k = 0; k < radii.size(); ++k) {
    const double r = radii[k];
    std::uniform_real_distribution<double> ux(r * 1.01, L - r * 1.01), uy(ylo + r * 1.01, yhi - r * 1.01);
    for (int tries = 0;; ++tries) {
      if (tries > 100000) throw std::runtime_error("randomPack: could not place particle");
      const Body b{ux(rng), uy(rng), ux(rng), 0, 0, 0, r, rho, species[k]};
      bool ok = true;
      for (const Body& o : out)
        ok = ok && std::hypot(b.x - o.x, b.y - o.y, b.z - o.z) > 1.02 * (b.r + o.r);
      if (ok) { out.push_back(b); break; }
    }
  }
  return out;
}

// ================================================================ 1. impacts far above yield
// Steel-like sphere (E = 215 GPa, nu = 0.3) with a yield pressure chosen so that even 500 V_y
// stays small-strain (alpha_max/R ~ 1.8 x (V/V_y) (p_y/E*)^2 = 0.016): the test is about the
// engine, not about the model's validity. Thornton's closed-form e(V/V_y) (restitution.hpp) is
// the reference for the normal rebound: it is exact for this force law, so the only error is the
// integration error at dt = t_c/200 (< 1e-3 in e, well inside the 3 % tolerance, which also covers
// the oblique cases where Mindlin couples in nothing normal).
struct ImpactResult { double e_n, ke_before, ke_after, max_overlap_frac; std::vector<double> P0, P1; bool ok; };

template <class M>
ImpactResult impact(bool sphere_target, double vn, double vt, const BodyMaterial& mat, double R, double rho,
                    double steps_per_tc = 200) {
  const BodyMaterial wall{mat.E, mat.nu, mat.mu, 0.0};
  const double m = sphereMass(R, rho);
  const double mstar = sphere_target ? m / 2 : m, Rstar = sphere_target ? R / 2 : R;
  const double Es = sphere_target ? estar(mat, mat) : estar(mat, wall);
  SimulationParams prm;
  prm.dt = hertzCollisionTime(mstar, Rstar, Es, vn) / steps_per_tc;
  prm.skin = 0.2 * R;
  const double gap = 1e-6 * R;
  std::vector<Body> b;
  WallSet walls;
  if (sphere_target) {
    b.push_back({0, 0, 0, 0, 0, 0, R, rho, 0});
    b.push_back({0, 2 * R + gap, 0, vt, -vn, 0, R, rho, 0});
  } else {
    b.push_back({0, R + gap, 0, vt, -vn, 0, R, rho, 0});
    walls.n_planes = 1;
    walls.planes[0] = plane(0, 0, 0, 0, 1, 0);
  }
  const Domain dom = cube(-50 * R, 50 * R);
  Simulation<Exec, M> sim(state(b), dom, walls, table({mat}, wall), 1, prm);
  ImpactResult res{};
  const Snap s0 = snap(sim);
  res.ke_before = kinetic(s0);
  res.P0 = momentum(s0);
  bool touched = false;
  res.ok = true;
  const long proj = sphere_target ? 1 : 0;
  for (long st = 0; st < 200000; ++st) {
    sim.step();
    const Snap s = snap(sim);
    if (!finite(s) || !outside(s, walls, dom).empty()) { res.ok = false; break; }
    const double ov = sphere_target ? maxPairOverlap(s, dom) : (R - s.X(proj, 1)) / R;
    res.max_overlap_frac = std::max(res.max_overlap_frac, ov);
    if (ov > 0) touched = true;
    if (touched && ov < -1e-3) break;
  }
  const Snap s1 = snap(sim);
  res.ke_after = kinetic(s1);
  res.P1 = momentum(s1);
  const double vrel = sphere_target ? s1.V(1, 1) - s1.V(0, 1) : s1.V(0, 1);
  res.e_n = vrel / vn;
  return res;
}

TEST(Stability, ImpactsFarAboveYieldThorntonMindlin) {
  const double R = 1e-4, rho = 7800;
  const BodyMaterial mat{2.15e11, 0.3, 0.35, 5.0e8};
  for (const bool sphere : {false, true}) {
    const double m = sphereMass(R, rho);
    const double mstar = sphere ? m / 2 : m, Rstar = sphere ? R / 2 : R;
    const double Es = sphere ? estar(mat, mat) : estar(mat, {mat.E, mat.nu, mat.mu, 0});
    const double Vy = thorntonYieldVelocity(mstar, Rstar, Es, mat.yield_stress);
    for (const double k : {100.0, 500.0})
      for (const double angle : {0.0, 45.0}) {
        SCOPED_TRACE((sphere ? "sphere-sphere " : "sphere-wall ") + std::to_string(k) + " V_y, " +
                     std::to_string(angle) + " deg");
        const double vn = k * Vy, vt = vn * std::tan(angle * M_PI / 180);
        const ImpactResult r = impact<TM>(sphere, vn, vt, mat, R, rho);
        ASSERT_TRUE(r.ok) << "non-finite state or a particle through the wall";
        EXPECT_NEAR(r.e_n / thorntonRestitution(k), 1.0, 0.03);
        EXPECT_GT(r.e_n, 0.0);
        EXPECT_LT(r.ke_after, r.ke_before);  // plastic + frictional: strictly dissipative
        EXPECT_LT(r.max_overlap_frac, 0.1);
        if (sphere) {  // no walls: pair forces are equal and opposite, so P is conserved to rounding
          // (float forces: ~1e-7 relative per step, a few hundred steps of contact)
          const double tol = (sizeof(real) == 8 ? 1e-12 : 1e-5) * m * vn;
          for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.P1[d], r.P0[d], tol) << "axis " << d;
        }
      }
  }
}

// The source's 10 um steel particle at 20 m/s (scenes/impact_plastic_steel.toml, ~32 V_y).
TEST(Stability, SteelParticleAt20msFromTheScene) {
  const Scene sc = loadScene(scenePath("impact_plastic_steel.toml"));
  const SceneSetup su = setupScene(sc);
  Simulation<Exec, TM> sim(su.init, su.domain, su.walls, su.materials, 1, su.params, buildModel<TM>(sc));
  const double R = sc.species[0].radius, v0 = sc.impact.speed;
  const PairMaterial pm = su.materials[1];  // species 0 with the wall
  const double Vy = thorntonYieldVelocity(sphereMass(R, sc.species[0].density), R, pm.E_star, pm.yield_stress);
  const double ke0 = kinetic(snap(sim));
  bool touched = false;
  double max_ov = 0;
  while (sim.time() < su.end_time) {
    sim.step();
    const Snap s = snap(sim);
    ASSERT_TRUE(finite(s));
    ASSERT_EQ(outside(s, su.walls, su.domain), "");
    const double ov = R - s.X(0, 1);
    max_ov = std::max(max_ov, ov);
    if (ov > 0) touched = true;
    if (touched && ov < -1e-3 * R) break;
  }
  const Snap s = snap(sim);
  ASSERT_TRUE(touched);
  EXPECT_GT(s.X(0, 1), R);  // it rebounded
  EXPECT_NEAR(s.V(0, 1) / v0 / thorntonRestitution(v0 / Vy), 1.0, 0.03);
  EXPECT_LT(kinetic(s), ke0);
  EXPECT_LT(max_ov, 0.1 * R);
}

// ================================================================ 2. adhesive capture
// 2.45 um particle at 0.6 m/s on the wall (scenes/impact_adhesive_capture.toml), Thornton-Ning +
// Thornton-Yin. It must stay captured: its surface never gets farther from the wall than the
// law's own interaction range (ThorntonNingNormal::range: separation at the capped R_p).
struct CaptureRun { double ke0, v0, range, max_gap, peak_early, peak_late, v_end, ke_end; bool finite_all; };

CaptureRun capture(double damping) {
  const Scene sc = loadScene(scenePath("impact_adhesive_capture.toml"),
                             {"adhesion.damping=" + std::to_string(damping)});
  const SceneSetup su = setupScene(sc);
  const TNY model = buildModel<TNY>(sc);
  Simulation<Exec, TNY> sim(su.init, su.domain, su.walls, su.materials, 1, su.params, model);
  const double R = sc.species[0].radius;
  CaptureRun c{};
  c.v0 = sc.impact.speed;
  c.ke0 = kinetic(snap(sim));
  c.range = double(model.normal.range(0, 1, real(R), real(0)));
  c.max_gap = -1;
  c.finite_all = true;
  const long n = long(su.end_time / su.params.dt);
  bool touched = false;
  for (long st = 0; st < n; ++st) {
    sim.step();
    const Snap s = snap(sim);
    if (!finite(s)) { c.finite_all = false; break; }
    const double gap = s.X(0, 1) - R;
    if (gap < 0) touched = true;
    if (touched) c.max_gap = std::max(c.max_gap, gap);
    const double ke = kinetic(s);
    // Oscillation amplitude: peak KE in the second and the last quarter of the run.
    if (st > n / 4 && st <= n / 2) c.peak_early = std::max(c.peak_early, ke);
    if (st > 3 * n / 4) c.peak_late = std::max(c.peak_late, ke);
  }
  const Snap s = snap(sim);
  c.v_end = std::sqrt(s.V(0, 0) * s.V(0, 0) + s.V(0, 1) * s.V(0, 1) + s.V(0, 2) * s.V(0, 2));
  c.ke_end = kinetic(s);
  return c;
}

TEST(Stability, AdhesiveParticleBelowCaptureVelocityStaysCapturedAndSettlesWithDamping) {
  const CaptureRun c = capture(0.05);
  ASSERT_TRUE(c.finite_all);
  EXPECT_LT(c.max_gap, c.range);       // never escaped the contact's reach
  EXPECT_LT(c.v_end, 0.01 * c.v0);     // damped: ~54 contact times reduce the speed below 1 %
  EXPECT_LE(c.peak_late, c.peak_early * (1 + 1e-9));  // amplitude decays
  EXPECT_LT(c.peak_early, c.ke0);      // no energy gain
}

TEST(Stability, AdhesiveParticleWithoutDampingOscillatesBoundedAndNeverEscapes) {
  const CaptureRun c = capture(0.0);
  ASSERT_TRUE(c.finite_all);
  EXPECT_LT(c.max_gap, c.range);
  // Undamped: the captured oscillation keeps its energy (no loss mechanism but plastic memory,
  // which is elastic after the first loading) but must not grow: late peak <= early peak + 2 %
  // (2 %: the peak KE sampled once per step of a ~70-step oscillation varies by a few 1e-3).
  EXPECT_LE(c.peak_late, 1.02 * c.peak_early);
  EXPECT_LT(c.peak_early, c.ke0);  // the captured oscillation holds less than the impact energy
}

// ================================================================ 3. dense packing: lid, deep bed
const BodyMaterial kSoft{1e7, 0.3, 0.4, 2e5};  // soft glass-like, yields at low speed (dissipative)

TEST(Stability, DensePackingLoadedByMovingLidStaysFiniteAndInside) {
  const double R = 1e-3, rho = 2500, L = 8 * R;
  std::vector<double> radii;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ur(0.9 * R, 1.1 * R);
  for (int k = 0; k < 30; ++k) radii.push_back(ur(rng));
  std::vector<Body> b = randomPack(radii, std::vector<int>(30, 0), rho, L, 0, 12 * R, 3);
  WallSet walls = openBox(L);
  const double lid0 = 12 * R;
  walls.n_planes = 6;
  walls.planes[5] = plane(0, lid0, 0, 0, -1, 0);
  const double vlid = 0.05;
  SimulationParams prm;
  SpeciesSpec sp; sp.radius = 0.9 * R; sp.density = rho; sp.youngs_modulus = kSoft.E; sp.poisson_ratio = kSoft.nu;
  prm.dt = 0.1 * rayleighStep(sp);
  prm.skin = 0.2 * R;
  prm.gravity = {0, -9.81, 0};
  const Domain dom = cube(-R, 20 * R);
  Simulation<Exec, TM> sim(state(b), dom, walls, table({kSoft}, {kSoft.E, kSoft.nu, kSoft.mu, 0}), 1, prm);
  // After 0.15 s of settling, push the lid down until it first touches the bed, then 0.2 R further (compressing the
  // packing: ~0.1 R per contact layer), then hold it for 2000 steps.
  double stop_at = -1;
  double max_ov = 0;
  long on_lid = 0;  // particle-steps in contact with the held lid
  long held = 0;
  const long settle = long(0.15 / prm.dt);  // let the bed fall and settle before the lid moves
  for (long st = 0; st < 80000 && held < 2000; ++st) {
    if (st == settle) sim.walls().planes[5].velocity[1] = real(-vlid);
    sim.step();
    const Snap s = snap(sim);
    ASSERT_TRUE(finite(s)) << "step " << st;
    ASSERT_EQ(outside(s, sim.walls(), dom, 0.3), "") << "step " << st;
    const double lid = sim.walls().planes[5].point[1];
    for (index_t i = 0; i < s.n; ++i) ASSERT_LT(s.x[3 * i + 1], lid);
    if (stop_at < 0)
      for (index_t i = 0; i < s.n; ++i)
        if (sim.walls().contact(5, &s.x[3 * i], real(s.r[i])).overlap > 0) stop_at = lid - 0.2 * R;
    if (stop_at > 0 && lid <= stop_at) { sim.walls().planes[5].velocity[1] = 0; ++held; }
    if (held > 0)
      for (index_t i = 0; i < s.n; ++i) on_lid += sim.walls().contact(5, &s.x[3 * i], real(s.r[i])).overlap > 0;
    max_ov = std::max(max_ov, maxPairOverlap(s, dom));
  }
  EXPECT_GT(held, 0) << "the lid never reached its stop";
  EXPECT_LT(max_ov, 0.3);  // the overlap guard's default limit
  EXPECT_GT(on_lid, 0);  // the held lid loaded the bed
}

TEST(Stability, DeepBedUnderGravitySettlesWithoutEscape) {
  const double R = 1e-3, rho = 2500, L = 6 * R;
  const int n = 60;
  std::vector<double> radii(n, R);
  std::vector<Body> b = randomPack(radii, std::vector<int>(n, 0), rho, L, 0, 40 * R, 11);
  const WallSet walls = openBox(L);
  SimulationParams prm;
  SpeciesSpec sp; sp.radius = R; sp.density = rho; sp.youngs_modulus = kSoft.E; sp.poisson_ratio = kSoft.nu;
  prm.dt = 0.2 * rayleighStep(sp);
  prm.skin = 0.2 * R;
  prm.gravity = {0, -9.81, 0};
  const Domain dom = cube(-R, 50 * R);
  Simulation<Exec, TM> sim(state(b), dom, walls, table({kSoft}, {kSoft.E, kSoft.nu, kSoft.mu, 0}), 1, prm);
  // Free fall of the top particle to the floor takes sqrt(2 x 40R / g) = 0.09 s; run 0.4 s
  // (~ 2000 Hertz collision times at 0.5 m/s: t_c ~ 1.9e-4 s).
  const long steps = long(0.4 / prm.dt);
  double ke_peak = 0, ke_end = 0;
  for (long st = 0; st < steps; ++st) {
    sim.step();
    if (st % 50 == 0) {
      const Snap s = snap(sim);
      ASSERT_TRUE(finite(s));
      ASSERT_EQ(outside(s, walls, dom, 0.3), "") << "step " << st;
      ke_peak = std::max(ke_peak, kinetic(s));
      ke_end = kinetic(s);
    }
  }
  // Settled: the remaining KE is below 1 % of the peak (the fall's energy is dissipated by
  // plastic impacts and microslip; the residual is elastic vibration of the contact network).
  EXPECT_LT(ke_end, 0.01 * ke_peak);
  EXPECT_LT(maxPairOverlap(snap(sim), dom), 0.3);
}

// ================================================================ 4. grazing impacts with friction
// Hertz (elastic) normal + a frictional tangential law: the only energy source could be the
// tangential spring. Total KE after <= before + the normal integration error: the Hertz rebound
// at dt = t_c/1000 returns its normal KE to ~1e-6 relative (second-order scheme; test_engine sees
// 1e-4 in e at t_c/2000 as its tolerance), so the allowance is 1e-5 x the normal KE.
template <class M>
void grazing(double angle_deg) {
  const double R = 1e-3, rho = 2500, v = 1.0;
  const BodyMaterial mat{1e8, 0.3, 0.3, 0};
  const double vn = v * std::cos(angle_deg * M_PI / 180), vt = v * std::sin(angle_deg * M_PI / 180);
  const ImpactResult r = impact<M>(false, vn, vt, mat, R, rho, 1000);
  ASSERT_TRUE(r.ok);
  const double ke_normal = 0.5 * sphereMass(R, rho) * vn * vn;
  EXPECT_LE(r.ke_after, r.ke_before + 1e-5 * ke_normal) << "energy gain " << (r.ke_after - r.ke_before) / ke_normal
                                                         << " x the normal KE";
  EXPECT_GT(r.e_n, 0.99);  // elastic normal: the rebound happened
}
TEST(Stability, GrazingImpactsGainNoEnergyMindlin) {
  for (double a : {80.0, 85.0, 89.0}) { SCOPED_TRACE(a); grazing<HM>(a); }
}
TEST(Stability, GrazingImpactsGainNoEnergyLinearCoulomb) {
  for (double a : {80.0, 85.0, 89.0}) { SCOPED_TRACE(a); grazing<HC>(a); }
}

// ================================================================ 5. size and stiffness ratios
void settleMix(const std::vector<BodyMaterial>& mats, const std::vector<double>& radii, const std::vector<int>& species,
               double L, double H) {
  const double rho = 2500;
  std::vector<Body> b = randomPack(radii, species, rho, L, 0, H, 5);
  const WallSet walls = openBox(L);
  double dtR = 1e300;
  for (size_t k = 0; k < radii.size(); ++k) {
    SpeciesSpec sp; sp.radius = radii[k]; sp.density = rho;
    sp.youngs_modulus = mats[size_t(species[k])].E; sp.poisson_ratio = mats[size_t(species[k])].nu;
    dtR = std::min(dtR, rayleighStep(sp));
  }
  SimulationParams prm;
  prm.dt = 0.2 * dtR;
  prm.skin = 0.2 * *std::min_element(radii.begin(), radii.end());
  prm.gravity = {0, -9.81, 0};
  const Domain dom = cube(-L, 2 * H);
  const BodyMaterial wall{mats[0].E, mats[0].nu, mats[0].mu, 0};
  Simulation<Exec, TM> sim(state(b), dom, walls, table(mats, wall), int(mats.size()), prm);
  const long steps = long(0.3 / prm.dt);
  double ke_peak = 0, ke_end = 0;
  for (long st = 0; st < steps; ++st) {
    sim.step();
    if (st % 50 == 0) {
      const Snap s = snap(sim);
      ASSERT_TRUE(finite(s));
      ASSERT_EQ(outside(s, walls, dom, 0.3), "") << "step " << st;
      ke_peak = std::max(ke_peak, kinetic(s));
      ke_end = kinetic(s);
    }
  }
  EXPECT_LT(ke_end, 0.01 * ke_peak);  // settled (see DeepBed)
  EXPECT_LT(maxPairOverlap(snap(sim), dom), 0.3);
}
TEST(Stability, SizeRatioFourSmallTrappedBetweenLargeSettles) {
  const double RL = 2e-3, Rs = 0.5e-3;  // ratio 4
  std::vector<double> radii;
  std::vector<int> sp;
  for (int k = 0; k < 6; ++k) { radii.push_back(RL); sp.push_back(0); }
  for (int k = 0; k < 24; ++k) { radii.push_back(Rs); sp.push_back(1); }
  settleMix({kSoft, kSoft}, radii, sp, 4.5 * RL, 12 * RL);
}
TEST(Stability, StiffnessRatioHundredInContactSettles) {
  const double R = 1e-3;
  const BodyMaterial stiff{1e9, 0.3, 0.4, 2e7}, soft = kSoft;  // E ratio 100 (yield scaled alike)
  std::vector<double> radii(30, R);
  std::vector<int> sp;
  for (int k = 0; k < 30; ++k) sp.push_back(k % 2);
  settleMix({stiff, soft}, radii, sp, 6 * R, 20 * R);
}

// ================================================================ 6. bad initial states
// Two spheres overlapping by 20 % of the radius, at rest, no walls: the release converts at most
// the Hertz elastic energy U = (8/15) E* sqrt(R*) alpha^{5/2} into relative KE, so
// |v_rel| <= sqrt(2U/m*). Hertz is elastic: equality to the integration error (dt = t_c/500:
// < 1e-3). Thornton's virgin loading to the initial overlap stores less than Hertz (the plastic
// line lies below the Hertz curve), so its release is strictly below the bound.
template <class M>
double releaseSpeedOverBound(double yield) {
  const double R = 1e-3, rho = 2500, a0 = 0.2 * R;
  const BodyMaterial mat{1e8, 0.3, 0.3, yield};
  const double m = sphereMass(R, rho), mstar = m / 2, Rstar = R / 2;
  const double Es = estar(mat, mat);
  const double U = 8.0 / 15.0 * Es * std::sqrt(Rstar) * std::pow(a0, 2.5);
  const double vmax = std::sqrt(2 * U / mstar);
  SimulationParams prm;
  prm.dt = hertzCollisionTime(mstar, Rstar, Es, vmax) / 500;
  prm.skin = 0.2 * R;
  const Domain dom = cube(-20 * R, 20 * R);
  Simulation<Exec, M> sim(state({{0, 0, 0, 0, 0, 0, R, rho, 0}, {2 * R - a0, 0, 0, 0, 0, 0, R, rho, 0}}), dom,
                          WallSet{}, table({mat}, mat), 1, prm);
  for (long st = 0; st < 100000; ++st) {
    sim.step();
    const Snap s = snap(sim);
    EXPECT_TRUE(finite(s));
    if (maxPairOverlap(s, dom) < -0.01) break;
  }
  const Snap s = snap(sim);
  const auto P = momentum(s);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(P[d], 0.0, 1e-12 * m * vmax);
  return (s.V(1, 0) - s.V(0, 0)) / vmax;
}
TEST(Stability, InitialOverlapSeparatesBelowTheElasticEnergyBound) {
  const double h = releaseSpeedOverBound<HN>(0);
  EXPECT_LE(h, 1.0 + 1e-3);
  EXPECT_GE(h, 1.0 - 1e-3);
  const double t = releaseSpeedOverBound<TM>(2e6);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
}

TEST(Stability, CoincidentCentresDoNotProduceNaN) {
  // Both spheres at the same point: the pair normal is arbitrary (the engine picks +x). The run
  // must either stay finite or be stopped by the overlap guard (a clean GuardError naming the
  // pair) — never by a non-finite state.
  const double R = 1e-3, rho = 2500;
  const BodyMaterial mat{1e8, 0.3, 0.3, 0};
  SimulationParams prm;
  prm.dt = 1e-7;
  prm.skin = 0.2 * R;
  const Domain dom = cube(-20 * R, 20 * R);
  Simulation<Exec, HM> sim(state({{0, 0, 0, 0, 0, 0, R, rho, 0}, {0, 0, 0, 0, 0, 0, R, rho, 0}}), dom, WallSet{},
                           table({mat}, mat), 1, prm);
  const Snap s0 = snap(sim);
  ASSERT_TRUE(finite(s0)) << "forces at coincident centres are not finite";
  std::string msg;
  try {
    sim.run(20);
  } catch (const GuardError& e) {
    msg = e.what();
  }
  std::printf("[ coincident ] %s\n", msg.empty() ? "ran 20 steps, finite" : msg.c_str());
  if (msg.empty()) {
    EXPECT_TRUE(finite(snap(sim)));
  } else {
    EXPECT_EQ(msg.find("not finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle id"), std::string::npos) << msg;
  }
  // Momentum stays zero either way (equal and opposite forces along the chosen normal).
  const Snap s = snap(sim);
  for (double p : momentum(s)) EXPECT_NEAR(p, 0.0, 1e-15);
}

TEST(Stability, SphereTouchingTheWallExactly) {
  // Centre exactly one radius above the floor (zero gap), at rest under gravity: it sinks to the
  // static Hertz overlap and, with no damping, oscillates between 0 and the energy-balance depth
  // m g y = (2/5) k y^{5/2}, i.e. y_max = 2.5^{2/3} delta_static (Hertz is stiffening: < 2 delta).
  const double R = 1e-3, rho = 2500, g = 9.81;
  const BodyMaterial mat{1e8, 0.3, 0.3, 0};
  const PairMaterial pm = combine(mat, mat);
  const double m = sphereMass(R, rho);
  const double delta = std::pow(m * g / (4.0 / 3.0 * double(pm.E_star) * std::sqrt(R)), 2.0 / 3.0);
  SimulationParams prm;
  prm.dt = 2e-6;
  prm.skin = 0.2 * R;
  prm.gravity = {0, -real(g), 0};
  WallSet walls;
  walls.n_planes = 1;
  walls.planes[0] = plane(0, 0, 0, 0, 1, 0);
  const Domain dom = cube(-10 * R, 10 * R);
  Simulation<Exec, HM> sim(state({{0, R, 0, 0, 0, 0, R, rho, 0}}), dom, walls, table({mat}, mat), 1, prm);
  double ymin = R, ymax = R;
  for (int st = 0; st < 3000; ++st) {
    sim.step();
    const Snap s = snap(sim);
    ASSERT_TRUE(finite(s));
    ymin = std::min(ymin, s.X(0, 1));
    ymax = std::max(ymax, s.X(0, 1));
  }
  EXPECT_LE(ymax, R * (1 + 1e-9));               // never lifted off (energy conserved)
  // 0.5 %: the minimum is sampled once per step (the period is ~ 400 steps).
  EXPECT_NEAR((R - ymin) / (std::pow(2.5, 2.0 / 3.0) * delta), 1.0, 0.005);
}

TEST(Stability, ParticlesStartingExactlyOnThePeriodicBoundary) {
  // Periodic in x and z. A at x = lo, B at x = hi - ulp, 1.98 R above A: they overlap by 0.02 R
  // across the boundary and must repel (the pair was found across the seam); C crosses the seam.
  // Hertz + frictionless: momentum and total energy (KE + Hertz) are conserved.
  const double R = 1e-3, rho = 2500, lo = 0, hi = 10 * R;
  const BodyMaterial mat{1e8, 0.3, 0, 0};
  Domain dom = cube(lo, hi);
  dom.periodic[0] = dom.periodic[2] = true;
  dom.lo[1] = -10 * R; dom.hi[1] = 10 * R;
  const double xh = std::nextafter(hi, lo);
  const double Es = estar(mat, mat);
  const double vC = 0.5;
  SimulationParams prm;
  prm.dt = hertzCollisionTime(sphereMass(R, rho) / 2, R / 2, Es, 0.05) / 400;
  prm.skin = 0.2 * R;
  Simulation<Exec, HN> sim(state({{lo, 0, 5 * R, 0, 0, 0, R, rho, 0},
                                  {xh, 1.98 * R, 5 * R, 0, 0, 0, R, rho, 0},
                                  {xh, -5 * R, lo, vC, 0, 0, R, rho, 0}}),
                           dom, WallSet{}, table({mat}, mat), 1, prm);
  const Snap s0 = snap(sim);
  ASSERT_TRUE(finite(s0));
  const double E0 = kinetic(s0) + hertzEnergy(s0, dom, WallSet{}, Es, Es);
  ASSERT_GT(E0, 0.0);
  const auto P0 = momentum(s0);
  for (int st = 0; st < 4000; ++st) sim.step();
  const Snap s = snap(sim);
  ASSERT_TRUE(finite(s));
  EXPECT_GT(s.V(1, 1), 0.0);  // B pushed up, A down: the seam pair interacted
  EXPECT_LT(s.V(0, 1), 0.0);
  const double E1 = kinetic(s) + hertzEnergy(s, dom, WallSet{}, Es, Es);
  EXPECT_NEAR(E1 / E0, 1.0, 1e-4);  // Verlet at >= 400 steps per contact time
  const auto P = momentum(s);
  const double pscale = sphereMass(R, rho) * vC;
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(P[d], P0[d], 1e-12 * pscale);
  // C kept its velocity (no contact) and is within one skin of the box after the wrap.
  EXPECT_DOUBLE_EQ(s.V(2, 0), vC);
  for (index_t i = 0; i < s.n; ++i) {
    EXPECT_GE(s.x[3 * i], lo - prm.skin);
    EXPECT_LT(s.x[3 * i], hi + prm.skin);
  }
}

// ================================================================ 7. liquid bridges, lubrication, JKR
struct WetSetup { Scene sc; WET model; std::vector<PairMaterial> mats; double R, rho; };
WetSetup wet() {
  WetSetup w;
  w.sc = loadScene(scenePath("tumbler_wet.toml"));
  w.model = buildModel<WET>(w.sc);
  w.mats = materialTable(w.sc);
  w.R = w.sc.species[0].radius;
  w.rho = w.sc.species[0].density;
  return w;
}
template <class Sim>
double gapOf(const Sim& sim, const Domain& dom) { return -maxPairOverlap(snap(sim), dom); }  // in min radii

TEST(Stability, LiquidBridgeAtNearZeroGapStaysBoundedAndConservesMomentum) {
  const WetSetup w = wet();
  const double R = w.R, rho = w.rho, m = sphereMass(R, rho);
  const double Rs = R / 2;
  const double Sc = double(w.model.cohesion.head.range(0, 0, real(R), real(R)));
  ASSERT_GT(Sc, 0.0);
  const double F0 = double(w.model.cohesion.head.bridgeForce(0, real(Rs), real(0)));
  ASSERT_GT(F0, 0.0);
  SimulationParams prm;
  SpeciesSpec sp = w.sc.species[0];
  prm.dt = 0.05 * rayleighStep(sp);
  prm.skin = 0.1 * R;
  const Domain dom = cube(-20 * R, 20 * R);
  // Touching with a 1e-9 R overlap (the bridge forms), at rest: the bridge pulls them together.
  Simulation<Exec, WET> sim(state({{0, 0, 0, 0, 0, 0, R, rho, 0}, {2 * R - 1e-9 * R, 0, 0, 0, 0, 0, R, rho, 0}}), dom,
                            WallSet{}, w.mats, int(w.sc.species.size()), prm, w.model);
  // Work bound: the bridge force is at most F(0) over at most S_c + the contact's overlap, so the
  // KE can never exceed F0 (S_c + max overlap) (Thornton and lubrication only dissipate).
  double ke_max = 0, ov_max = 0;
  for (int st = 0; st < 20000; ++st) {
    sim.step();
    const Snap s = snap(sim);
    ASSERT_TRUE(finite(s));
    ke_max = std::max(ke_max, kinetic(s));
    const double ov = maxPairOverlap(s, dom) * R;
    ov_max = std::max(ov_max, ov);
    ASSERT_GT(ov, -Sc) << "the bridge ruptured although nothing pulls the pair apart";
    for (double p : momentum(s)) ASSERT_NEAR(p, 0.0, 1e-12 * m * std::sqrt(F0 * Sc / m));
  }
  EXPECT_LE(ke_max, F0 * (Sc + ov_max));
}

TEST(Stability, LiquidBridgeExactlyAtRupture) {
  const WetSetup w = wet();
  const CapillaryBridge& cb = w.model.cohesion.head;
  const double R = w.R, Rs = R / 2;
  const double Sc = double(cb.range(0, 0, real(R), real(R)));
  // Law at the rupture gap and one ulp inside: finite, attractive or zero, zero at and beyond.
  for (const double S : {std::nextafter(Sc, 0.0), Sc, std::nextafter(Sc, 1.0), 0.0, 1e-300}) {
    ContactState c;
    c.overlap = real(-S);
    c.R_star = real(Rs);
    c.m_star = 1;
    c.dt = 1e-6;
    CapillaryBridge::History h{1, 0};
    const ContactForce f = cb.force(0, 0, real(R), real(R), c, h);
    EXPECT_TRUE(std::isfinite(double(f.Fn))) << "S = " << S;
    EXPECT_LE(double(f.Fn), 0.0) << "S = " << S;
    if (S >= Sc) { EXPECT_EQ(double(f.Fn), 0.0); EXPECT_EQ(double(h.formed), 0.0); }
  }
  // Engine: a bridged pair separating at constant speed crosses S_c; afterwards no force acts
  // (the relative velocity is constant), the state is finite and momentum is conserved.
  const double rho = w.rho, m = sphereMass(R, rho), v = 0.05;
  SimulationParams prm;
  prm.dt = 0.05 * rayleighStep(w.sc.species[0]);
  prm.skin = 0.1 * R;
  const Domain dom = cube(-40 * R, 40 * R);
  Simulation<Exec, WET> sim(state({{0, 0, 0, -v, 0, 0, R, rho, 0}, {2 * R - 1e-9 * R, 0, 0, v, 0, 0, R, rho, 0}}),
                            dom, WallSet{}, w.mats, int(w.sc.species.size()), prm, w.model);
  double vrel_after = -1;
  bool ruptured = false;
  for (int st = 0; st < 200000; ++st) {
    sim.step();
    const Snap s = snap(sim);
    ASSERT_TRUE(finite(s));
    for (double p : momentum(s)) ASSERT_NEAR(p, 0.0, 1e-12 * m * v);
    const double gap = -maxPairOverlap(s, dom) * R;
    const double vrel = s.V(1, 0) - s.V(0, 0);
    if (gap > Sc * 1.01) {
      if (!ruptured) { ruptured = true; vrel_after = vrel; }
      EXPECT_DOUBLE_EQ(vrel, vrel_after);  // nothing acts beyond the rupture gap
      if (gap > 1.2 * Sc) break;
    }
    if (vrel <= 0) break;  // captured by the bridge
  }
  EXPECT_TRUE(ruptured) << "the pair never crossed the rupture gap";
  EXPECT_TRUE(finite(snap(sim)));
}

TEST(Stability, LubricationAtTheMinimumGapNeverReversesTheApproach) {
  // A wet pair approaching fast (2 m/s relative) from a gap of 0.05 R* (inside the lubrication
  // range): the implicit damping may slow but must not reverse the approach before contact.
  WetSetup w = wet();
  const double R = w.R, rho = w.rho, Rs = R / 2;
  const double v = 1.0;
  SimulationParams prm;
  prm.dt = 0.05 * rayleighStep(w.sc.species[0]);
  prm.skin = 0.1 * R;
  const Domain dom = cube(-40 * R, 40 * R);
  for (const double visc_scale : {1.0, 1e4}) {  // water, and a viscous enough liquid to stop the pair
    SCOPED_TRACE(visc_scale);
    WET model = w.model;
    model.cohesion.rest.head.mu *= real(visc_scale);
    Simulation<Exec, WET> sim(
        state({{0, 0, 0, v, 0, 0, R, rho, 0}, {2 * R + 0.05 * Rs, 0, 0, -v, 0, 0, R, rho, 0}}), dom, WallSet{},
        w.mats, int(w.sc.species.size()), prm, model);
    for (int st = 0; st < 20000; ++st) {
      sim.step();
      const Snap s = snap(sim);
      ASSERT_TRUE(finite(s));
      const double gap = -maxPairOverlap(s, dom) * R;
      const double vapp = s.V(0, 0) - s.V(1, 0);
      if (gap <= 0) break;
      ASSERT_GE(vapp, 0.0) << "the lubrication force reversed the approach at gap " << gap / Rs << " R*";
      EXPECT_LE(vapp, 2 * v * (1 + 1e-12));  // and never accelerated it (bridge not formed)
    }
  }
}

// JKR at the peeling limit: an adhesive particle resting on the wall (capture scene material)
// pulled away by a body force of 1.2 F_c detaches (force control: F_c is the pull-off force) and
// then accelerates freely; at 0.3 F_c it stays attached. F_c = 1.5 pi Gamma R (eq. 8.4).
TEST(Stability, JkrContactAtThePeelingLimit) {
  const Scene sc = loadScene(scenePath("impact_adhesive_capture.toml"));
  SceneSetup su = setupScene(sc);
  const TNY model = buildModel<TNY>(sc);
  const double R = sc.species[0].radius, m = sphereMass(R, sc.species[0].density);
  const double Fc = 1.5 * M_PI * sc.species[0].surface_energy * R;
  const double range = double(model.normal.range(0, 1, real(R), real(0)));
  for (const double pull : {1.2, 0.3}) {
    SCOPED_TRACE(pull);
    SceneSetup s2 = su;
    s2.init.x = {0, R * (1 - 1e-9), 0};  // just touching: the JKR contact snaps in
    s2.init.v = {0, 0, 0};
    s2.params.gravity = {0, real(pull * Fc / m), 0};  // pulls away from the floor
    Simulation<Exec, TNY> sim(s2.init, s2.domain, s2.walls, s2.materials, 1, s2.params, model);
    double max_gap = -1;
    const long n = long(1e-6 / s2.params.dt);
    for (long st = 0; st < n; ++st) {
      sim.step();
      const Snap s = snap(sim);
      ASSERT_TRUE(finite(s));
      max_gap = std::max(max_gap, s.X(0, 1) - R);
      if (max_gap > 2 * range) break;
    }
    if (pull > 1) {
      EXPECT_GT(max_gap, range) << "did not detach at 1.2 F_c";
      // Detached: only the body force acts.
      const Snap a = snap(sim);
      sim.step();
      const Snap b = snap(sim);
      // (float velocities: the one-step difference cancels ~|v|/|dv| digits of float rounding)
      const double tol = sizeof(real) == 8 ? 1e-9 : 1e-4;
      EXPECT_NEAR((b.V(0, 1) - a.V(0, 1)) / sim.dt(), pull * Fc / m, tol * pull * Fc / m);
    } else {
      EXPECT_LT(max_gap, range) << "detached at 0.3 F_c";
    }
  }
}

// ================================================================ 8. time steps at and beyond the limit
TEST(Stability, RayleighStepAtFractionOneIsBoundedOrRefused) {
  const Scene sc = loadScene(scenePath("tumbler.toml"), {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.3",
                                                         "run.dt_fraction=1.0"});
  try {
    const SceneSetup su = setupScene(sc);
    Simulation<Exec, TM> sim(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params,
                             buildModel<TM>(sc));
    const Snap s0 = snap(sim);
    // Energy bound: KE <= KE0 + the largest potential drop m g D (bed falls at most the drum's diameter)
    // + the work of the drum (omega R x friction: bounded by the same order over 300 steps; x2 margin).
    double mtot = 0;
    for (double mi : s0.m) mtot += mi;
    std::printf("[ dt ] dt_fraction = 1.0 accepted: dt = %.3g s\n", su.params.dt);
    const double bound = kinetic(s0) + 2 * mtot * 9.81 * sc.tumbler.diameter;
    for (int st = 0; st < 300; ++st) {
      sim.step();
      if (st % 20 == 0) {
        const Snap s = snap(sim);
        ASSERT_TRUE(finite(s));
        ASSERT_EQ(outside(s, su.walls, su.domain), "");
        ASSERT_LT(kinetic(s), bound);
      }
    }
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    std::printf("[ dt ] dt_fraction = 1.0 refused: %s\n", msg.c_str());
    EXPECT_NE(msg.find("run.dt_fraction"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Safe: run.dt_fraction <="), std::string::npos) << msg;
  }
}

TEST(Stability, UnsafeStepIsRefusedBeforeTheRunWithASafeValue) {
  // 20 m/s steel with an expected impact speed of 2000 m/s at dt_fraction 0.9: the Hertz
  // collision is resolved by < 10 steps. The refusal must name the key and a value that passes.
  const std::vector<std::string> ov = {"run.dt_fraction=0.9", "run.max_impact_speed=2000"};
  const Scene sc = loadScene(scenePath("impact_plastic_steel.toml"), ov);
  std::string msg;
  try {
    chooseTimeStep(sc);
  } catch (const SceneError& e) {
    msg = e.what();
  }
  ASSERT_FALSE(msg.empty()) << "an unsafe step was accepted";
  EXPECT_NE(msg.find("run.dt_fraction"), std::string::npos) << msg;
  const auto at = msg.find("Safe: run.dt_fraction <= ");
  ASSERT_NE(at, std::string::npos) << msg;
  const double safe = std::stod(msg.substr(at + std::string("Safe: run.dt_fraction <= ").size()));
  ASSERT_GT(safe, 0.0);
  ASSERT_LT(safe, 0.9);
  Scene ok = sc;
  ok.run.dt_fraction = safe * (1 - 1e-5);  // the printed value is rounded to 6 digits
  const TimeStepReport r = chooseTimeStep(ok);
  EXPECT_GE(r.steps_per_collision, kMinStepsPerCollision);
  // Beyond the Rayleigh step itself (set programmatically: the parser already refuses > 1).
  Scene big = loadScene(scenePath("impact_plastic_steel.toml"));
  big.run.dt_fraction = 1.5;
  EXPECT_THROW(chooseTimeStep(big), SceneError);
}

TEST(Stability, ParticleGuardFindsEveryNonFiniteComponentAndEveryEscape) {
  // The per-step guard (kernels/guards.hpp) tests the fifteen components of x, v, w, f, t of
  // every particle without branches (0 * q is NaN only for a non-finite q): each component of
  // each array, set to +inf, -inf or NaN on one particle, must be found, as must a centre
  // outside a non-periodic box side or beyond a wall.
  InitialState init;
  for (int i = 0; i < 40; ++i) {
    for (int k = 0; k < 3; ++k) {
      init.x.push_back(0.1 + 0.02 * i + 0.001 * k);
      init.v.push_back(0.1 * k - 0.05);
      init.w.push_back(3.0 * k);
    }
    init.radius.push_back(1e-3);
    init.density.push_back(2500);
    init.species.push_back(0);
  }
  Domain dom;
  for (int k = 0; k < 3; ++k) { dom.lo[k] = 0; dom.hi[k] = 1; }
  dom.periodic[2] = true;
  Particles<Kokkos::HostSpace> p;
  fillParticles(p, init);
  const WallSet none{};
  ASSERT_EQ(firstBadParticle<Exec>(p, dom, none, real(0.5)), -1);
  const double bad[3] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()};
  int found = 0;
  for (int field = 0; field < 5; ++field)
    for (int k = 0; k < 3; ++k)
      for (const double b : bad) {
        const index_t i = index_t((7 * field + 3 * k) % 40);
        auto poke = [&](auto& view) {
          const auto keep = view(i, k);
          view(i, k) = decltype(keep)(b);
          found += firstBadParticle<Exec>(p, dom, none, real(0.5)) == i;
          view(i, k) = keep;
        };
        if (field == 0) poke(p.x);
        if (field == 1) poke(p.v);
        if (field == 2) poke(p.w);
        if (field == 3) poke(p.f);
        if (field == 4) poke(p.t);
      }
  EXPECT_EQ(found, 5 * 3 * 3);
  // Outside a non-periodic side; the periodic axis z is not a bound.
  p.x(11, 1) = -0.01;
  EXPECT_EQ(firstBadParticle<Exec>(p, dom, none, real(0.5)), 11);
  p.x(11, 1) = 0.5;
  p.x(12, 2) = 7.0;
  EXPECT_EQ(firstBadParticle<Exec>(p, dom, none, real(0.5)), -1);
  // Beyond a wall: the floor y = 0.3 with its normal up; particle 5 sits at y = 0.201.
  WallSet floor;
  floor.n_planes = 1;
  floor.planes[0] = plane(0, 0.3, 0, 0, 1, 0);
  const index_t first_below = firstBadParticle<Exec>(p, dom, floor, real(0.5));
  EXPECT_EQ(first_below, 0);
}

TEST(Stability, BlowUpFromAHugeStepIsStoppedByTheGuardNamingTheParticle) {
  // Two overlapping Hertz spheres with dt = 100 x the collision time: the first kick throws
  // them far apart (or through each other). The guard must stop the run with a message naming
  // the particle (or pair) id and the quantity, within a few steps.
  const double R = 1e-3, rho = 2500;
  const BodyMaterial mat{1e8, 0.3, 0.3, 0};
  const double Es = estar(mat, mat), m = sphereMass(R, rho);
  SimulationParams prm;
  prm.dt = 100 * hertzCollisionTime(m / 2, R / 2, Es, 1.0);
  prm.skin = 0.2 * R;
  WallSet walls;
  walls.n_planes = 1;
  walls.planes[0] = plane(0, -2 * R, 0, 0, 1, 0);
  const Domain dom = cube(-20 * R, 20 * R);
  Simulation<Exec, HM> sim(state({{0, 0, 0, 0, -1, 0, R, rho, 0}, {0.15 * R, 1.8 * R, 0, 0, -1, 0, R, rho, 0}}),
                           dom, walls, table({mat}, mat), 1, prm);
  std::string msg;
  try {
    sim.run(50);
  } catch (const GuardError& e) {
    msg = e.what();
  }
  ASSERT_FALSE(msg.empty()) << "the blow-up was not caught";
  EXPECT_NE(msg.find("particle id"), std::string::npos) << msg;
  const bool names_quantity = msg.find("not finite") != std::string::npos ||
                              msg.find("left its walls") != std::string::npos ||
                              msg.find("overlaps by") != std::string::npos;
  EXPECT_TRUE(names_quantity) << msg;
  EXPECT_NE(msg.find("step "), std::string::npos) << msg;
}

// ================================================================ 9. long elastic run: energy drift
// Hertz + frictionless, 8 spheres in a periodic cube of 8 R (solid fraction ~0.065), no gravity, random
// velocities. Velocity Verlet is symplectic for smooth forces; the Hertz force has a
// discontinuous second derivative at contact onset, which leaves an O(dt^2) error per collision
// that averages out. At dt = t_c/50 the measured relative drift is recorded in docs/stability.md.
double energyDrift(long steps) {
  const double R = 1e-3, rho = 2500, L = 8 * R, v = 0.5;
  const BodyMaterial mat{1e8, 0.3, 0, 0};
  const double Es = estar(mat, mat);
  std::mt19937 rng(42);
  std::normal_distribution<double> nv(0, v);
  std::vector<Body> b;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        b.push_back({(i + 0.5) * L / 2, (j + 0.5) * L / 2, (k + 0.5) * L / 2, nv(rng), nv(rng), nv(rng), R, rho, 0});
  // Zero total momentum (so the box frame is the centre-of-mass frame).
  double P[3] = {0, 0, 0};
  for (const auto& q : b) { P[0] += q.vx; P[1] += q.vy; P[2] += q.vz; }
  for (auto& q : b) { q.vx -= P[0] / 8; q.vy -= P[1] / 8; q.vz -= P[2] / 8; }
  SimulationParams prm;
  prm.dt = hertzCollisionTime(sphereMass(R, rho) / 2, R / 2, Es, 3 * v) / 50;
  prm.skin = 0.2 * R;
  const Domain dom = cube(0, L, true);
  Simulation<Exec, HN> sim(state(b), dom, WallSet{}, table({mat}, mat), 1, prm);
  const Snap s0 = snap(sim);
  const double E0 = kinetic(s0) + hertzEnergy(s0, dom, WallSet{}, Es, Es);
  double worst = 0;
  for (long st = 0; st < steps; st += 1000) {
    sim.run(1000);
    const Snap s = snap(sim);
    if (!finite(s)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(kinetic(s) + hertzEnergy(s, dom, WallSet{}, Es, Es) - E0) / E0);
  }
  std::printf("[ energy ] %ld steps (dt = %.3g s, %.3g s simulated): max |E - E0|/E0 = %.3e\n", steps, prm.dt,
              sim.time(), worst);
  return worst;
}
// Bound 1e-3: ~a few hundred collisions in 1e5 steps, each with a local energy error of order
// (dt/t_c)^2 = 4e-4 that mostly cancels between loading and unloading (measured: see docs).
TEST(Stability, ElasticFrictionlessEnergyDriftOver1e5Steps) { EXPECT_LT(energyDrift(100000), 1e-3); }
TEST(Stability, DISABLED_ElasticFrictionlessEnergyDriftOver1e6Steps) { EXPECT_LT(energyDrift(1000000), 1e-3); }

}  // namespace

}  // namespace t_stability

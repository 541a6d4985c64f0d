// The vectorised pair pass (kernels/forces.hpp, PairPath::Auto) evaluates the branch-free forms
// of the laws (`forceFast`). These tests hold them to the reference laws (`force`, the ones the
// physics tests of test_laws.cpp check against closed forms): on random contact states one step
// at a time, along long loading / unloading / slip-reversal paths where each form evolves its own
// history, and as a whole pair pass on a loaded bed. The forms do the same IEEE operations in the
// same order and the build forbids the compiler to fuse multiply-adds (-ffp-contract=off, see
// CMakeLists.txt), so the results must agree bit for bit, whether vectorised or not. Inputs the
// fast forms decline (extreme magnitudes, far periodic images) must be counted as failures and
// then give exactly the reference result through the per-slot fallback.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/thornton.hpp"
#include "simulation.hpp"

namespace t_fast_path {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;

constexpr bool kDouble = sizeof(real) == 8;
// Bit for bit (see above): the tolerances are zero.
constexpr double kStepTol = 0;
constexpr double kPathTol = 0;

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const Vec3 v{real(g(rng)), real(g(rng)), real(g(rng))};
    const real n = norm(v);
    if (n > real(1e-3)) return v / n;
  }
}

struct RandomContact {
  PairMaterial m;
  ContactState c;
  real Fn = 0;
};

/// A contact as the pair pass sees it: glass-to-steel-like materials, mm radii, overlaps from
/// slightly open to deep, slip velocities over eight decades (and exactly zero).
RandomContact randomContact(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomContact r;
  const double E = std::pow(10.0, 6 + 5 * u(rng));
  r.m.E_star = real(E);
  r.m.G_star = real(E * (0.3 + 0.2 * u(rng)));
  r.m.mu = real(u(rng) < 0.05 ? 0.0 : u(rng));
  r.m.yield_stress = real(u(rng) < 0.3 ? 0.0 : 0.05 * E * u(rng));
  r.c.R_star = real(1e-4 + 2e-3 * u(rng));
  r.c.overlap = real(r.c.R_star * (u(rng) < 0.1 ? -1e-3 * u(rng) : 0.05 * std::pow(u(rng), 2)));
  r.c.n = randomUnit(rng);
  const double speed = u(rng) < 0.05 ? 0.0 : std::pow(10.0, -8 + 8 * u(rng));
  r.c.vt = tangential(randomUnit(rng), r.c.n) * real(speed);
  r.c.dt = real(1e-6 * (0.5 + u(rng)));
  r.c.overlap_rate = real(0.1 * (u(rng) - 0.5));
  r.c.m_star = real(1e-5);
  HertzNormal::History none;
  r.Fn = HertzNormal{}.force(r.m, r.c, none);
  return r;
}

/// A stored Mindlin history near the given contact: a force up to 1.2 mu Fn (beyond the cap too),
/// slightly out of the current plane, any turning point, direction and previous normal force.
MindlinTangential::History randomMindlinHistory(std::mt19937_64& rng, const RandomContact& r) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double muN = std::max(1e-12, double(r.m.mu * r.Fn));
  MindlinTangential::History h{};
  if (u(rng) < 0.1) return h;  // virgin
  const Vec3 t = randomUnit(rng);
  h.Ft = (tangential(t, r.c.n) + real(0.05 * (u(rng) - 0.5)) * r.c.n) * real(1.2 * muN * u(rng));
  h.F_star = real((2.4 * u(rng) - 1.2) * muN);
  h.Fn_prev = real(u(rng) < 0.1 ? 0.0 : r.Fn * (0.5 + u(rng)));
  const double d = u(rng);
  h.dir = real(d < 0.45 ? -1 : (d < 0.9 ? 1 : 0));
  return h;
}

void expectVecNear(Vec3 a, Vec3 b, double tol, const char* what, int k) {
  EXPECT_NEAR(a.x, b.x, tol) << what << " case " << k;
  EXPECT_NEAR(a.y, b.y, tol) << what << " case " << k;
  EXPECT_NEAR(a.z, b.z, tol) << what << " case " << k;
}

TEST(FastLaws, MindlinMatchesReferenceOnRandomStates) {
  std::mt19937_64 rng(11);
  const MindlinTangential law;
  int fails = 0;
  for (int k = 0; k < 50000; ++k) {
    const RandomContact r = randomContact(rng);
    const MindlinTangential::History h0 = randomMindlinHistory(rng, r);
    MindlinTangential::History hr = h0, hf = h0;
    const Vec3 Fr = law.force(r.m, r.c, r.Fn, hr);
    FastStatus st;
    const Vec3 Ff = law.forceFast(r.m, r.c, r.Fn, hf, st);
    fails += !st.ok();
    if (!st.ok()) continue;
    const double scale = std::max(double(r.m.mu * r.Fn), double(norm(h0.Ft))) + 1e-300;
    const double tol = kStepTol * scale;
    expectVecNear(Ff, Fr, tol, "force", k);
    expectVecNear(hf.Ft, hr.Ft, tol, "history force", k);
    EXPECT_NEAR(hf.F_star, hr.F_star, tol) << k;
    EXPECT_EQ(hf.Fn_prev, hr.Fn_prev) << k;
    EXPECT_EQ(hf.dir, hr.dir) << k;
  }
  EXPECT_EQ(fails, 0) << "the fast form must accept every state of a sane run";
}

TEST(FastLaws, LinearSpringAndThorntonAndHertzMatchReferenceOnRandomStates) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int fails = 0;
  for (int k = 0; k < 50000; ++k) {
    const RandomContact r = randomContact(rng);
    FastStatus st;
    // Linear spring with Coulomb cap.
    LinearCoulombTangential::History lr{randomMindlinHistory(rng, r).Ft}, lf = lr;
    const double scale = std::max(double(r.m.mu * r.Fn), double(norm(lr.Ft))) + 1e-300;
    const Vec3 Fr = LinearCoulombTangential{}.force(r.m, r.c, r.Fn, lr);
    const Vec3 Ff = LinearCoulombTangential{}.forceFast(r.m, r.c, r.Fn, lf, st);
    expectVecNear(Ff, Fr, kStepTol * scale, "linear spring", k);
    expectVecNear(lf.Ft, lr.Ft, kStepTol * scale, "linear spring history", k);
    // Hertz.
    HertzNormal::History none;
    EXPECT_EQ(HertzNormal{}.forceFast(r.m, r.c, none, st), HertzNormal{}.force(r.m, r.c, none)) << k;
    // Thornton, from a plastic history: loaded to alpha_max = overlap (1 + x), x in (-0.5, 0.5).
    ThorntonNormal::History th{};
    if (u(rng) < 0.8 && r.c.overlap > real(0)) {
      ContactState c2 = r.c;
      c2.overlap = real(r.c.overlap * (0.5 + u(rng)));
      ThorntonNormal{}.force(r.m, c2, th);
    }
    ThorntonNormal::History tr = th, tf = th;
    const real Nr = ThorntonNormal{}.force(r.m, r.c, tr);
    const real Nf = ThorntonNormal{}.forceFast(r.m, r.c, tf, st);
    const double ntol = kStepTol * (std::abs(double(Nr)) + double(th.F_max) + 1e-300);
    EXPECT_NEAR(Nf, Nr, ntol) << k;
    EXPECT_NEAR(tf.F_max, tr.F_max, ntol) << k;
    EXPECT_NEAR(tf.alpha_max, tr.alpha_max, kStepTol * double(r.c.R_star)) << k;
    EXPECT_NEAR(tf.alpha_p, tr.alpha_p, kStepTol * double(r.c.R_star)) << k;
    EXPECT_NEAR(tf.R_p, tr.R_p, kStepTol * double(tr.R_p + r.c.R_star)) << k;
    fails += !st.ok();
  }
  EXPECT_EQ(fails, 0);
}

TEST(FastLaws, MindlinMatchesReferenceAlongSlipReversalPaths) {
  // A contact under an oscillating normal load and a tangential displacement that goes back and
  // forth (amplitude beyond gross slip on some cycles, turning within microslip on others) and
  // turns its direction in the plane: both forms integrate it with their own histories.
  const PairMaterial m{real(3e9), real(1.2e9), real(0.4), real(0)};
  const MindlinTangential law;
  MindlinTangential::History hr{}, hf{};
  const real R = real(1e-3), dt = real(1e-6);
  double worst = 0, scale = 0;
  int reversals = 0;
  real prev_dir = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * double(dt);
    ContactState c;
    c.R_star = R;
    c.overlap = real(2e-6 * (1.0 + 0.3 * std::sin(2 * M_PI * 150 * t)));
    c.n = {0, 0, 1};
    const double amp = 0.02 * (1.0 + std::sin(2 * M_PI * 20 * t));  // m/s
    const double ang = 2 * M_PI * 7 * t;
    c.vt = Vec3{real(std::cos(ang)), real(std::sin(ang)), 0} * real(amp * std::cos(2 * M_PI * 4000 * t));
    c.dt = dt;
    HertzNormal::History none;
    const real Fn = HertzNormal{}.force(m, c, none);
    const Vec3 Fr = law.force(m, c, Fn, hr);
    FastStatus st;
    const Vec3 Ff = law.forceFast(m, c, Fn, hf, st);
    ASSERT_TRUE(st.ok()) << k;
    worst = std::max(worst, double(norm(Ff - Fr)));
    ASSERT_EQ(0, std::memcmp(&hf, &hr, sizeof(hr))) << "histories part at step " << k;
    scale = std::max(scale, double(m.mu * Fn));
    reversals += hr.dir != prev_dir;
    prev_dir = hr.dir;
  }
  EXPECT_GT(reversals, 100);  // the path exercises slip reversals
  EXPECT_LE(worst, kPathTol * scale);
}

TEST(FastLaws, ExtremeInputsAreDeclinedNotWrong) {
  // A slip of 1e244 m in a step across a loaded contact overflows |F|^2: the reference takes its
  // rescaled path (sliding along -ds); the fast forms must decline (and the pair pass then uses
  // the reference). (On a virgin contact the Mindlin form needs no rescaling: it slides along
  // -ds/|ds| computed from the scaled ds, exactly as the reference does.)
  const PairMaterial m{real(1e9), real(4e8), real(0.5), real(0)};
  ContactState c;
  c.R_star = real(1e-3);
  c.overlap = real(1e-6);
  c.n = {0, 0, 1};
  c.vt = {kDouble ? real(1e250) : real(1e30), 0, 0};
  c.dt = real(1e-6);
  HertzNormal::History none;
  const real Fn = HertzNormal{}.force(m, c, none);
  const Vec3 across{0, real(0.1) * m.mu * Fn, 0};  // a stored force perpendicular to the slip
  {
    MindlinTangential::History h{across, real(0), Fn, real(1)};
    FastStatus st;
    MindlinTangential{}.forceFast(m, c, Fn, h, st);
    EXPECT_FALSE(st.ok());
    MindlinTangential::History v{};  // virgin: handled, and equal to the reference
    MindlinTangential::History vr{};
    FastStatus sv;
    const Vec3 Ff = MindlinTangential{}.forceFast(m, c, Fn, v, sv);
    const Vec3 Fr = MindlinTangential{}.force(m, c, Fn, vr);
    EXPECT_TRUE(sv.ok());
    EXPECT_EQ(Ff.x, Fr.x);
    EXPECT_NEAR(double(Ff.x), -double(m.mu * Fn), 1e-12 * double(m.mu * Fn));
  }
  {
    LinearCoulombTangential::History h{across};
    FastStatus st;
    LinearCoulombTangential{}.forceFast(m, c, Fn, h, st);
    EXPECT_FALSE(st.ok());
  }
  // Out of contact nothing is computed, so nothing is declined.
  c.overlap = real(-1e-6);
  MindlinTangential::History h{};
  FastStatus st;
  const Vec3 F = MindlinTangential{}.forceFast(m, c, Fn, h, st);
  EXPECT_TRUE(st.ok());
  EXPECT_EQ(F.x, real(0));
}

// --- the whole pair pass ---------------------------------------------------------------------

using Exec = Kokkos::DefaultHostExecutionSpace;
using Mem = Exec::memory_space;

/// A dense periodic bed, shaken: 12^3 spheres on a jittered lattice, overlapping their
/// neighbours, with random velocities and spins, so that after some steps every contact is
/// loaded, sliding or unloading.
struct ShakenBed {
  InitialState init;
  Domain dom;
  std::vector<PairMaterial> table;
  double dt = 0;
  ShakenBed() {
    const int m = 12;
    const double r0 = 1e-3, a = 2 * r0 / 1.03, L = m * a;
    for (int k = 0; k < 3; ++k) { dom.lo[k] = 0; dom.hi[k] = L; dom.periodic[k] = true; }
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int iz = 0; iz < m; ++iz)
      for (int iy = 0; iy < m; ++iy)
        for (int ix = 0; ix < m; ++ix) {
          const int c[3] = {ix, iy, iz};
          for (int k = 0; k < 3; ++k) {
            init.x.push_back(dom.wrap(k, (c[k] + 0.5 + 0.02 * g(rng)) * a));
            init.v.push_back(0.05 * g(rng));
            init.w.push_back(50.0 * g(rng));
          }
          init.radius.push_back(r0 * (1 + 0.02 * g(rng)));
          init.density.push_back(2500);
          init.species.push_back(0);
        }
    BodyMaterial b{5e7, 0.3, 0.5, 0};
    const double E_star = combine(b, b).E_star;
    b.yield_stress = 0.2 * E_star;  // plastic contacts too (Thornton)
    table.assign(4, combine(b, b));
    dt = 2e-6;
  }
};

template <class M>
void comparePairPaths() {
  const ShakenBed bed;
  Simulation<Exec, M> sim(bed.init, bed.dom, WallSet{}, bed.table, 1, SimulationParams{bed.dt, 2e-4, 20, Vec3{0, 0, 0}});
  sim.run(60);
  const auto& cl = sim.contacts();
  MaterialTable<Mem> mat;
  mat.n_species = 1;
  mat.pair = Kokkos::View<PairMaterial**, Mem>("m", 2, 2);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) mat.pair(a, b) = bed.table[size_t(2 * a + b)];
  using H = typename M::History;
  HistoryStore<H, Mem> hr("hr", cl.n_slots), hf("hf", cl.n_slots);
  Kokkos::deep_copy(hr.w, sim.history().w);
  Kokkos::deep_copy(hf.w, sim.history().w);
  SlotForces<Mem> sr, sf;
  sr.resize(cl.n_slots);
  sf.resize(cl.n_slots);
  pairForces<Exec, M, PairPath::Reference>(sim.particles(), cl, bed.dom, mat, M{}, real(bed.dt), hr, sr);
  pairForces<Exec, M, PairPath::Auto>(sim.particles(), cl, bed.dom, mat, M{}, real(bed.dt), hf, sf);
  double fmax = 0, tmax = 0;
  for (index_t s = 0; s < cl.n_slots; ++s)
    for (int k = 0; k < 3; ++k) {
      fmax = std::max(fmax, std::abs(double(sr.f(s, k))));
      tmax = std::max(tmax, std::abs(double(sr.ti(s, k))));
    }
  ASSERT_GT(fmax, 0);
  int sliding = 0;
  for (index_t s = 0; s < cl.n_slots; ++s) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(sf.f(s, k), sr.f(s, k), kStepTol * fmax) << M::name() << " slot " << s;
      ASSERT_NEAR(sf.ti(s, k), sr.ti(s, k), kStepTol * tmax) << M::name() << " slot " << s;
      ASSERT_NEAR(sf.tj(s, k), sr.tj(s, k), kStepTol * tmax) << M::name() << " slot " << s;
    }
    H a = hr.load(s), b = hf.load(s);
    const real* wa = reinterpret_cast<const real*>(&a);
    const real* wb = reinterpret_cast<const real*>(&b);
    for (int k = 0; k < hr.words; ++k)
      ASSERT_NEAR(wb[k], wa[k], kStepTol * (std::abs(double(wa[k])) + fmax)) << M::name() << " slot " << s << " word " << k;
    if constexpr (std::is_same_v<typename M::tangential_law, MindlinTangential>) {
      const auto& t = a.first().second();
      sliding += t.dir != real(0) && double(norm(t.Ft)) > 0;
    }
  }
  if constexpr (std::is_same_v<typename M::tangential_law, MindlinTangential>) {
    EXPECT_GT(sliding, cl.n_slots / 10);  // most contacts carry a loaded tangential history
  }
}

TEST(FastPairPass, MatchesReferenceOnAShakenBed) {
  static_assert(Model<HertzNormal, MindlinTangential>::has_fast_path);
  static_assert(Model<ThorntonNormal, MindlinTangential>::has_fast_path);
  static_assert(Model<HertzNormal, LinearCoulombTangential>::has_fast_path);
  comparePairPaths<Model<HertzNormal, MindlinTangential>>();
  comparePairPaths<Model<ThorntonNormal, MindlinTangential>>();
  comparePairPaths<Model<HertzNormal, LinearCoulombTangential>>();
  comparePairPaths<Model<HertzNormal, NoTangential>>();
}

TEST(FastPairPass, FarPeriodicImageAndOverflowFallBackToTheReference) {
  // Two slots by hand: pair (0, 1) two periods apart plus a contact distance (beyond the one
  // image shift of the fast path), pair (2, 3) an ordinary contact with an absurd spin.
  using M = Model<HertzNormal, MindlinTangential>;
  Domain dom;
  for (int k = 0; k < 3; ++k) { dom.lo[k] = 0; dom.hi[k] = 0.1; dom.periodic[k] = true; }
  InitialState init;
  const double r = 1e-3;
  const double xs[4][3] = {{0.01, 0.05, 0.05}, {0.01 + 0.2 + 1.9e-3, 0.05, 0.05}, {0.03, 0.03, 0.03}, {0.03, 0.03, 0.03 + 1.9e-3}};
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) init.x.push_back(xs[i][k]);
    for (int k = 0; k < 3; ++k) init.v.push_back(0.01 * (k + 1));
    for (int k = 0; k < 3; ++k) init.w.push_back(i == 3 && k == 0 ? (kDouble ? 1e254 : 1e33) : 0.0);
    init.radius.push_back(r);
    init.density.push_back(2500);
    init.species.push_back(0);
  }
  Particles<Mem> p;
  fillParticles(p, init);
  ContactList<Mem> cl;
  cl.n_particles = 4;
  cl.n_slots = 2;
  cl.first = Kokkos::View<index_t*, Mem>("first", 2);
  cl.second = Kokkos::View<index_t*, Mem>("second", 2);
  cl.first(0) = 0; cl.second(0) = 1;
  cl.first(1) = 2; cl.second(1) = 3;
  MaterialTable<Mem> mat;
  mat.n_species = 1;
  mat.pair = Kokkos::View<PairMaterial**, Mem>("m", 2, 2);
  const PairMaterial pm = combine(BodyMaterial{5e7, 0.3, 0.5, 0}, BodyMaterial{5e7, 0.3, 0.5, 0});
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) mat.pair(a, b) = pm;
  HistoryStore<M::History, Mem> hr("hr", 2), hf("hf", 2);
  SlotForces<Mem> sr, sf;
  sr.resize(2);
  sf.resize(2);
  pairForces<Exec, M, PairPath::Reference>(p, cl, dom, mat, M{}, real(1e-6), hr, sr);
  pairForces<Exec, M, PairPath::Auto>(p, cl, dom, mat, M{}, real(1e-6), hf, sf);
  EXPECT_GT(std::abs(double(sr.f(0, 0))), 0.0);  // the far pair is in contact
  for (index_t s = 0; s < 2; ++s) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(sf.f(s, k), sr.f(s, k)) << "slot " << s;
      EXPECT_EQ(sf.ti(s, k), sr.ti(s, k)) << "slot " << s;
      EXPECT_TRUE(std::isfinite(double(sf.f(s, k))));
    }
    for (int k = 0; k < hr.words; ++k) EXPECT_EQ(hf.w(s, k), hr.w(s, k)) << "slot " << s << " word " << k;
  }
}

}  // namespace

}  // namespace t_fast_path

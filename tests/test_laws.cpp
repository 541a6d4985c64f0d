// Dry contact laws (include/dem/laws/): Hertz, Thornton, Mindlin/Walton-Braun, linear Coulomb,
// checked against closed forms that are derived independently of the law code (energy
// integrals, Mindlin-Deresiewicz curves, the Rayleigh-wave equation). Impacts are integrated by a
// small host-side velocity-Verlet loop on the overlap alone, dt = t_c/2000.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/restitution.hpp"
#include "dem/laws/thornton.hpp"

namespace t_laws {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;

static_assert(std::is_trivially_copyable_v<ThorntonNormal::History>, "history must be POD");
static_assert(std::is_trivially_copyable_v<MindlinTangential::History>, "history must be POD");
static_assert(std::is_trivially_copyable_v<LinearCoulombTangential::History>, "history must be POD");
static_assert(std::is_trivially_copyable_v<HertzNormal> && std::is_trivially_copyable_v<ThorntonNormal> &&
                  std::is_trivially_copyable_v<MindlinTangential> &&
                  std::is_trivially_copyable_v<LinearCoulombTangential>,
              "laws are copied into kernels");

// Tolerances that are pure rounding, so they depend on the build's precision (DEM_PRECISION):
// results exact up to rounding (a few hundred operations), rounding accumulated over ~1e3
// incremental steps, and one-sided finite differences (relative step, tolerance: the step must
// resolve the curvature term ~step and stay well above rounding ~eps/step).
constexpr bool kDouble = sizeof(real) == 8;
constexpr double kExact = kDouble ? 1e-9 : 2e-3;
constexpr double kAcc = kDouble ? 1e-6 : 1e-3;
constexpr double kFdStep = kDouble ? 1e-6 : 1e-2;
constexpr double kFdTol = kDouble ? 1e-5 : 2e-2;

// Two equal glass-like spheres, R = 1 mm.
constexpr double kE = 1e9, kNu = 0.3, kRho = 2500, kR = 1e-3;
constexpr double kEstar = kE / (2 * (1 - kNu * kNu));                 // eq. 4.6
constexpr double kG = kE / (2 * (1 + kNu));
constexpr double kGstar = kG / (2 * (2 - kNu));                       // 1/G* = 2(2-nu)/G
constexpr double kRstar = kR / 2;                                      // eq. 4.7
constexpr double kMstar = 0.5 * 4.0 / 3.0 * M_PI * kR * kR * kR * kRho;

PairMaterial material(double mu = 0.5, double p_y = 0) {
  PairMaterial m;
  m.E_star = real(kEstar);
  m.G_star = real(kGstar);
  m.mu = real(mu);
  m.yield_stress = real(p_y);
  return m;
}

struct ImpactResult {
  double alpha_max = 0, F_max = 0, duration = 0, v_out = 0;
  bool ended = false;
};

/// Head-on impact at speed v integrated on the overlap alone: m* alpha'' = -Fn(alpha).
template <class Law>
ImpactResult impact(const Law& law, const PairMaterial& mat, double v, double dt) {
  typename Law::History h{};
  ContactState c;
  c.R_star = real(kRstar);
  c.m_star = real(kMstar);
  c.dt = real(dt);
  ImpactResult r;
  double alpha = 0, w = v, F = 0;
  for (long step = 1; step < 100000000; ++step) {
    const double w_half = w - 0.5 * dt * F / kMstar;
    const double alpha_old = alpha;
    alpha += dt * w_half;
    c.overlap = real(alpha);
    c.overlap_rate = real(w_half);
    F = double(law.force(mat, c, h));
    w = w_half - 0.5 * dt * F / kMstar;
    r.alpha_max = std::max(r.alpha_max, alpha);
    r.F_max = std::max(r.F_max, F);
    if (alpha <= 0) {  // contact ended inside this step: interpolate the crossing
      r.duration = dt * (step - 1) + dt * alpha_old / (alpha_old - alpha);
      r.v_out = -w;
      r.ended = true;
      return r;
    }
  }
  return r;
}

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

// ---------------------------------------------------------------------------------------------
// Hertz

TEST(Laws, HertzImpactMatchesClosedForms) {
  const PairMaterial mat = material();
  for (double v : {0.1, 1.0, 10.0}) {
    const double tc = hertzCollisionTime(real(kMstar), real(kRstar), real(kEstar), real(v));
    const ImpactResult r = impact(HertzNormal{}, mat, v, tc / 2000);
    ASSERT_TRUE(r.ended);
    // Peak sampling and duration interpolation errors are O(dt/t_c)^2 and O(dt/t_c) ~ 5e-4:
    // 0.5 % leaves margin but catches a wrong constant (e.g. 2.94 vs 2.868 is 2.6 %).
    EXPECT_LT(relErr(r.alpha_max, hertzMaxOverlap(real(kMstar), real(kRstar), real(kEstar), real(v))), 5e-3);
    EXPECT_LT(relErr(r.F_max, hertzMaxForce(real(kMstar), real(kRstar), real(kEstar), real(v))), 5e-3);
    EXPECT_LT(relErr(r.duration, tc), 5e-3);
    EXPECT_LT(relErr(r.v_out, v), 1e-4);  // elastic: velocity Verlet conserves energy to O(dt^2)
    // The printed constant of the brief/literature, 2.868 (m*^2/(R* E*^2 v))^{1/5}.
    EXPECT_LT(relErr(tc, 2.868 * std::pow(kMstar * kMstar / (kRstar * kEstar * kEstar * v), 0.2)), 1e-4);
  }
  // Out of contact: no force.
  ContactState c;
  c.R_star = real(kRstar);
  c.overlap = real(-1e-6);
  NoHistory h;
  EXPECT_EQ(HertzNormal{}.force(mat, c, h), real(0));
}

// ---------------------------------------------------------------------------------------------
// Thornton

TEST(Laws, ThorntonYieldVelocityMatchesThorntonsSphereOnWallFormula) {
  // Sphere on a rigid wall: m* = m, R* = R. Thornton (1997): V_y = 1.56 sqrt(p_y^5/(E*^4 rho)).
  const double p_y = 5e7, m = 4.0 / 3.0 * M_PI * kR * kR * kR * kRho;
  const double Vy = thorntonYieldVelocity(real(m), real(kR), real(kEstar), real(p_y));
  EXPECT_LT(relErr(Vy, 1.56 * std::sqrt(std::pow(p_y, 5) / (std::pow(kEstar, 4) * kRho))), 1e-3);
}

TEST(Laws, ThorntonRestitutionMatchesClosedForm) {
  const double p_y = 2e7;
  const PairMaterial mat = material(0.5, p_y);
  const double Vy = thorntonYieldVelocity(real(kMstar), real(kRstar), real(kEstar), real(p_y));
  const double Fy = thorntonYieldForce(real(kEstar), real(kRstar), real(p_y));
  // Below yield the law is Hertz and elastic.
  for (double x : {0.3, 0.9}) {
    const double v = x * Vy;
    const double tc = hertzCollisionTime(real(kMstar), real(kRstar), real(kEstar), real(v));
    const ImpactResult r = impact(ThorntonNormal{}, mat, v, tc / 2000);
    ASSERT_TRUE(r.ended);
    EXPECT_NEAR(r.v_out / v, 1.0, 1e-4);
    EXPECT_LT(relErr(r.duration, tc), 5e-3);
    EXPECT_DOUBLE_EQ(thorntonRestitution(real(x)), 1.0);
  }
  // Plastic impacts. dt = t_c(Hertz)/2000 is conservative: the plastic contact lasts longer.
  // The only error left is the time discretisation at the yield and unloading kinks, O(dt/t_c):
  // 1 % tolerance on e and 0.5 % on the peak force.
  for (double x : {2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0}) {
    const double v = x * Vy;
    const double tc = hertzCollisionTime(real(kMstar), real(kRstar), real(kEstar), real(v));
    const ImpactResult r = impact(ThorntonNormal{}, mat, v, tc / 2000);
    ASSERT_TRUE(r.ended) << "x = " << x;
    const double e = r.v_out / v;
    EXPECT_LT(relErr(e, thorntonRestitution(real(x))), 1e-2) << "x = " << x << " e = " << e;
    EXPECT_LT(relErr(r.F_max, Fy * thorntonMaxForceRatio(real(x))), 5e-3) << "x = " << x;
  }
  // Thornton's printed form of e, evaluated independently of thorntonRestitution's algebra.
  for (double x : {1.5, 3.0, 30.0, 300.0}) {
    const double y = 1 / x;
    const double e = std::sqrt(6 * std::sqrt(3.0) / 5) * std::sqrt(1 - y * y / 6) *
                     std::pow(y / (y + 2 * std::sqrt(6.0 / 5 - y * y / 5)), 0.25);
    EXPECT_LT(relErr(thorntonRestitution(real(x)), e), kExact);
  }
  // e decreases with impact speed; e ~ V^{-1/4} asymptotically.
  EXPECT_GT(thorntonRestitution(real(2)), thorntonRestitution(real(20)));
}

TEST(Laws, ThorntonWithoutYieldIsHertz) {
  const PairMaterial mat = material(0.5, 0.0);
  ThorntonNormal::History h{};
  NoHistory nh;
  ContactState c;
  c.R_star = real(kRstar);
  for (double a : {1e-7, 1e-6, 5e-6, 2e-6, 1e-5}) {
    c.overlap = real(a);
    EXPECT_EQ(ThorntonNormal{}.force(mat, c, h), HertzNormal{}.force(mat, c, nh));
  }
}

TEST(Laws, ThorntonContinuityAtYieldAndUnloading) {
  const double p_y = 2e7;
  const PairMaterial mat = material(0.5, p_y);
  const ThorntonNormal law;
  const double ay = thorntonYieldOverlap(real(kEstar), real(kRstar), real(p_y));
  const double Fy = thorntonYieldForce(real(kEstar), real(kRstar), real(p_y));
  const double ky = M_PI * p_y * kRstar;
  EXPECT_LT(relErr(ky, 1.5 * Fy / ay), kExact);  // eq. 4.8: k_y = (3/2) F_y/alpha_y = pi p_y R*
  ContactState c;
  c.R_star = real(kRstar);
  auto fresh = [&](double a) {
    ThorntonNormal::History h{};
    c.overlap = real(a);
    return double(law.force(mat, c, h));
  };
  // Force and slope continuous at yield (one-sided finite differences, step 1e-6 alpha_y: the
  // curvature term is ~1e-6 relative).
  const double h = kFdStep * ay;
  EXPECT_LT(relErr(fresh(ay * (1 + 1e-12)), Fy), kExact);
  EXPECT_LT(relErr(fresh(ay * (1 - 1e-12)), Fy), kExact);
  EXPECT_LT(relErr((fresh(ay + h) - fresh(ay)) / h, ky), kFdTol);
  EXPECT_LT(relErr((fresh(ay) - fresh(ay - h)) / h, ky), kFdTol);

  // Load monotonically to 4 alpha_y (plastic line), then unload.
  ThorntonNormal::History hist{};
  const double am = 4 * ay;
  for (int k = 1; k <= 400; ++k) {
    c.overlap = real(am * k / 400);
    law.force(mat, c, hist);
  }
  const double Fmax = Fy + ky * (am - ay);
  EXPECT_LT(relErr(hist.F_max, Fmax), kExact);
  const double f = Fmax / Fy;
  // eq. 4.10, evaluated here directly.
  EXPECT_LT(relErr(hist.R_p, kRstar * (Fy / Fmax) * std::pow((2 * Fmax + Fy) / (3 * Fy), 1.5)), kExact);
  // Unloading starts at F_max with the elastic stiffness (3/2) F_max/(alpha_max - alpha_p) of the
  // R_p curve: not the zero stiffness of the transcript's eq. 4.9.
  ThorntonNormal::History hu = hist;
  c.overlap = real(am * (1 - 1e-12));
  EXPECT_LT(relErr(law.force(mat, c, hu), Fmax), kExact);
  const double delta = am - hist.alpha_p;
  EXPECT_LT(relErr(delta, ay * f * std::sqrt(3 / (2 * f + 1))), kExact);
  hu = hist;
  c.overlap = real(am - h);
  const double slope = (Fmax - law.force(mat, c, hu)) / h;
  EXPECT_LT(relErr(slope, 1.5 * Fmax / delta), kFdTol);
  EXPECT_GT(slope, ky);  // unloading is stiffer than plastic loading
  // Elastic reload below alpha_max follows the same curve; beyond alpha_max plastic again.
  c.overlap = real(0.5 * (am + hist.alpha_p));
  const double F_mid = law.force(mat, c, hu);
  c.overlap = real(am - h);
  law.force(mat, c, hu);
  c.overlap = real(0.5 * (am + hist.alpha_p));
  EXPECT_EQ(law.force(mat, c, hu), F_mid);
  c.overlap = real(5 * ay);
  EXPECT_LT(relErr(law.force(mat, c, hu), Fy + ky * (5 * ay - ay)), kExact);
  // Open but remembered below alpha_p; contact end clears the plastic state.
  const double ap = hu.alpha_p;
  c.overlap = real(0.5 * ap);
  EXPECT_EQ(law.force(mat, c, hu), real(0));
  EXPECT_EQ(hu.alpha_p, real(ap));
  c.overlap = real(-1e-9);
  EXPECT_EQ(law.force(mat, c, hu), real(0));
  EXPECT_EQ(hu.alpha_max, real(0));
  EXPECT_EQ(hu.alpha_p, real(0));
}

// ---------------------------------------------------------------------------------------------
// Mindlin / Walton-Braun

struct TangentRig {  // a contact with fixed alpha and Fn; slip driven along unit tangent t
  PairMaterial mat = material(0.4);
  ContactState c;
  Vec3 t;
  double N = 0.05, a = 0, k0 = 0, muN = 0, delta_s = 0;
  TangentRig() {
    const double nn = std::sqrt(14.0);
    c.n = {real(1 / nn), real(2 / nn), real(3 / nn)};
    const double tn = std::sqrt(5.0);
    t = {real(2 / tn), real(-1 / tn), real(0)};  // dot(t, n) = 0
    c.R_star = real(kRstar);
    c.overlap = real(2e-6);
    c.dt = real(1e-6);
    a = std::sqrt(kRstar * 2e-6);
    k0 = 8 * kGstar * a;
    muN = 0.4 * N;
    delta_s = 3 * muN / (16 * kGstar * a);  // Mindlin: 3 mu N/(16 G* a)
  }
  /// One step with slip increment s along t; returns the resisting force T = -dot(Ft, t).
  template <class Law>
  double slip(const Law& law, typename Law::History& h, double s) {
    c.vt = (real(s) / c.dt) * t;
    const Vec3 F = law.force(mat, c, real(N), h);
    return -double(dot(F, t));
  }
};

TEST(Laws, MindlinFirstLoadingFollowsMindlinCurve) {
  // The law integrates eq. 4.12 exactly along the force direction, so the result is independent
  // of the step: both a fine and a coarse stepping must hit Mindlin's closed form to rounding.
  for (int steps : {1000, 7}) {
    TangentRig rig;
    MindlinTangential::History h{};
    const MindlinTangential law;
    double delta = 0, worst = 0;
    for (int k = 0; k < steps; ++k) {
      const double s = rig.delta_s / steps;
      delta += s;
      const double T = rig.slip(law, h, s);
      const double T_m = rig.muN * (1 - std::pow(std::max(1 - delta / rig.delta_s, 0.0), 1.5));
      worst = std::max(worst, std::abs(T - T_m) / rig.muN);
      // force stays in the tangent plane and opposes the slip
      EXPECT_LT(std::abs(double(dot(h.Ft, rig.c.n))), kExact * rig.muN);
    }
    EXPECT_LT(worst, kAcc) << steps << " steps";
    // Beyond delta_s: gross sliding at exactly mu N (Coulomb cap).
    for (int k = 0; k < 5; ++k) EXPECT_LT(std::abs(rig.slip(law, h, rig.delta_s) - rig.muN), kExact * rig.muN);
  }
}

TEST(Laws, MindlinInitialStiffnessGivesEq414Ratio) {
  // Compliance ratio (ds/dFt)/(dalpha/dFn) = (1 - nu/2)/(1 - nu) for equal spheres (eq. 4.14).
  TangentRig rig;
  MindlinTangential::History h{};
  const double s = kFdStep * rig.delta_s;
  const double kt = rig.slip(MindlinTangential{}, h, s) / s;
  NoHistory nh;
  ContactState c = rig.c;
  const double da = kFdStep * double(c.overlap);
  const double F0 = HertzNormal{}.force(rig.mat, c, nh);
  c.overlap += real(da);
  const double kn = (HertzNormal{}.force(rig.mat, c, nh) - F0) / da;
  EXPECT_LT(relErr(kn / kt, (1 - kNu / 2) / (1 - kNu)), kFdTol);
}

TEST(Laws, MindlinHysteresisLoopClosesWithClosedFormEnergy) {
  // Force-controlled symmetric loop +-T_a. From eq. 4.13 integrated exactly: on a branch that
  // starts at the turning point F* with D = mu N + |F*|, sigma_D = 3 D/(2 k0), the force is
  // T(sigma) = F* - D [1 - (1 - sigma/sigma_D)^{3/2}] (sigma = slip since the reversal), so the
  // branch from +T_a to -T_a takes Delta = sigma_D (1 - u_e^{2/3}), u_e = (muN - T_a)/(muN + T_a),
  // and the reload branch is its mirror. Dissipation per cycle:
  //   W = -2 int_0^Delta T(sigma) dsigma = 2 mu N Delta - (4/5) D sigma_D (1 - u_e^{5/3}).
  TangentRig rig;
  const MindlinTangential law;
  MindlinTangential::History h{};
  const double Ta = 0.6 * rig.muN;
  const double delta_a = rig.delta_s * (1 - std::pow(1 - Ta / rig.muN, 2.0 / 3.0));
  const int n = 2000;
  double T = 0;
  for (int k = 0; k < n; ++k) T = rig.slip(law, h, delta_a / n);
  EXPECT_LT(std::abs(T - Ta), kAcc * rig.muN);
  const double D = rig.muN + Ta, sD = 1.5 * D / rig.k0;
  const double ue = (rig.muN - Ta) / (rig.muN + Ta);
  const double Delta = sD * (1 - std::pow(ue, 2.0 / 3.0));
  double W = 0, worst = 0, delta = delta_a;
  for (int dir : {-1, +1}) {
    double sigma = 0, T_prev = T;
    for (int k = 0; k < n; ++k) {
      const double s = Delta / n;
      sigma += s;
      delta += dir * s;
      T = rig.slip(law, h, dir * s);
      const double T_branch = -dir * (Ta - D * (1 - std::pow(std::max(1 - sigma / sD, 0.0), 1.5)));
      worst = std::max(worst, std::abs(T - T_branch) / rig.muN);
      W += 0.5 * (T + T_prev) * dir * s;  // work done by the driver, trapezoid rule
      T_prev = T;
    }
    EXPECT_LT(std::abs(T - dir * Ta), kAcc * rig.muN);  // reached the opposite turning point
  }
  EXPECT_LT(worst, kAcc);
  EXPECT_NEAR(delta, delta_a, 1e-12 * delta_a);  // back at the start: the loop closes
  const double W_exact = 2 * rig.muN * Delta - 0.8 * D * sD * (1 - std::pow(ue, 5.0 / 3.0));
  EXPECT_GT(W_exact, 0);
  // Trapezoid error O((Delta/n)^2) on a smooth branch (u_e > 0): ~1e-7 relative.
  EXPECT_LT(relErr(W, W_exact), std::max(1e-4, 10 * kAcc));
}

TEST(Laws, MindlinUnloadingFromGrossSlipIsMindlinDeresiewicz) {
  // From full slip (F* = mu N) eq. 4.13 coincides with Mindlin & Deresiewicz (1953):
  // T = mu N - 2 mu N [1 - (1 - (delta* - delta)/(2 delta_s))^{3/2}].
  TangentRig rig;
  const MindlinTangential law;
  MindlinTangential::History h{};
  rig.slip(law, h, 2 * rig.delta_s);
  double back = 0, worst = 0;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    back += 2 * rig.delta_s / n;
    const double T = rig.slip(law, h, -2 * rig.delta_s / n);
    const double T_md = rig.muN - 2 * rig.muN * (1 - std::pow(std::max(1 - back / (2 * rig.delta_s), 0.0), 1.5));
    worst = std::max(worst, std::abs(T - T_md) / rig.muN);
  }
  EXPECT_LT(worst, kAcc);
}

TEST(Laws, MindlinCoulombCapAndNormalForceChanges) {
  TangentRig rig;
  const MindlinTangential law;
  MindlinTangential::History h{};
  for (int k = 0; k < 10; ++k) rig.slip(law, h, 0.2 * rig.delta_s);
  EXPECT_LT(std::abs(double(norm(h.Ft)) - rig.muN), kExact * rig.muN);
  // Falling normal force: |Ft| follows mu Fn at every step.
  for (int k = 0; k < 20; ++k) {
    rig.N *= 0.8;
    rig.slip(law, h, 0.01 * rig.delta_s);
    EXPECT_LE(double(norm(h.Ft)), 0.4 * rig.N * (1 + kExact));
    EXPECT_LE(std::abs(double(h.F_star)), 0.4 * rig.N * (1 + kExact));
  }
  // mu = 0 and Fn <= 0 give no force and a cleared history.
  rig.mat.mu = 0;
  EXPECT_EQ(rig.slip(law, h, 0.1 * rig.delta_s), 0.0);
  EXPECT_EQ(norm2(h.Ft) + h.F_star + h.Fn_prev + h.dir, real(0));
}

TEST(Laws, LawsNeverProduceNaN) {
  const MindlinTangential mindlin;
  const LinearCoulombTangential linear;
  const ThorntonNormal thornton;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1, 1);
  // Extreme but finite in the working precision.
  const double extreme[] = {0, kDouble ? 1e-300 : 1e-30, 1e-20, 1e-12, 1, 1e3, 1e20, kDouble ? 1e200 : 1e30};
  for (int trial = 0; trial < 2000; ++trial) {
    MindlinTangential::History hm{};
    LinearCoulombTangential::History hl{};
    ThorntonNormal::History hn{};
    ContactState c;
    c.R_star = real(kRstar);
    c.dt = real(1e-6);
    PairMaterial mat = material(0.5);
    Vec3 n = {real(U(rng)), real(U(rng)), real(U(rng))};
    for (int step = 0; step < 20; ++step) {
      n = n + real(0.3) * Vec3{real(U(rng)), real(U(rng)), real(U(rng))};  // the plane turns
      c.n = n / norm(n);
      const int pick = int(rng() % 8);
      const double scale = step % 3 == 0 ? extreme[rng() % 8] : 1e-6;
      c.vt = real(scale / 1e-6) * Vec3{real(U(rng)), real(U(rng)), real(U(rng))};
      c.overlap = real(step % 5 == 0 ? extreme[pick] * 1e-6 : 1e-6 * (1 + U(rng)));
      const double Fn = step % 4 == 0 ? extreme[rng() % 8] : (rng() % 7 == 0 ? -1.0 : 0.1 * (1 + U(rng)));
      mat.mu = real(rng() % 9 == 0 ? 0.0 : 0.5);
      const Vec3 Fm = mindlin.force(mat, c, real(Fn), hm);
      const Vec3 Fl = linear.force(mat, c, real(Fn), hl);
      const double cap = std::max(0.0, 0.5 * Fn) * (1 + kExact);
      for (const Vec3& F : {Fm, Fl}) {
        ASSERT_TRUE(std::isfinite(double(F.x)) && std::isfinite(double(F.y)) && std::isfinite(double(F.z)));
        const double mag = std::hypot(double(F.x), std::hypot(double(F.y), double(F.z)));  // no overflow
        ASSERT_LE(mag, cap * double(mat.mu > 0)) << "trial " << trial << " step " << step;
        ASSERT_LE(std::abs(double(dot(F, c.n))), kAcc * cap + 1e-300);
      }
      ASSERT_TRUE(std::isfinite(double(hm.F_star)) && std::isfinite(double(hm.Fn_prev)));
      mat.yield_stress = real(2e7);
      const double Fth = thornton.force(mat, c, hn);
      ASSERT_TRUE(!std::isnan(Fth) && Fth >= 0) << c.overlap;  // may overflow to +inf in float
    }
  }
}

/// i <-> j: the mirrored contact (n -> -n, vt -> -vt) with a flipped history gives -Ft, and
/// continuing both views keeps them mirrored.
template <class Law>
void checkFlipSymmetry() {
  TangentRig rig;
  const Law law;
  typename Law::History hi{}, hj{};
  const double steps[] = {0.3, 0.3, -0.2, 0.5, -0.9, 0.1, 0.4};
  for (int k = 0; k < 7; ++k) {
    if (k == 3) {
      hj = hi;
      hj.flip();
    }
    ContactState ci = rig.c;
    ci.n = rig.c.n + real(0.05 * k) * rig.t;  // the contact plane turns
    ci.n = ci.n / norm(ci.n);
    ci.vt = tangential(real(steps[k] * rig.delta_s) / ci.dt * rig.t, ci.n);
    ContactState cj = ci;
    cj.n = -ci.n;
    cj.vt = -ci.vt;
    const Vec3 Fi = law.force(rig.mat, ci, real(rig.N), hi);
    if (k >= 3) {
      const Vec3 Fj = law.force(rig.mat, cj, real(rig.N), hj);
      EXPECT_LT(double(norm(Fi + Fj)), kExact * rig.muN) << Law::name << " step " << k;
    }
  }
}

TEST(Laws, FlipSymmetry) {
  checkFlipSymmetry<MindlinTangential>();
  checkFlipSymmetry<LinearCoulombTangential>();
  ThorntonNormal::History h{1, 2, 3, 4};
  h.flip();
  EXPECT_EQ(h.alpha_max + h.F_max + h.R_p + h.alpha_p, real(10));
}

TEST(Laws, LinearCoulombSpringAndSlider) {
  TangentRig rig;
  const LinearCoulombTangential law;
  LinearCoulombTangential::History h{};
  const double s_slide = rig.muN / rig.k0;
  // Linear up to the slider: T = k0 delta with k0 = 8 G* sqrt(R* alpha).
  double delta = 0;
  for (int k = 0; k < 10; ++k) {
    delta += 0.08 * s_slide;
    EXPECT_LT(relErr(rig.slip(law, h, 0.08 * s_slide), rig.k0 * delta), kExact);
  }
  // Then capped at mu N, and elastic unloading from the cap with the same stiffness.
  for (int k = 0; k < 5; ++k) EXPECT_LT(relErr(rig.slip(law, h, 0.2 * s_slide), rig.muN), kExact);
  EXPECT_LT(relErr(rig.slip(law, h, -0.5 * s_slide), 0.5 * rig.muN), kExact);
  EXPECT_LT(relErr(rig.slip(law, h, -1.0 * s_slide), -0.5 * rig.muN), kExact);
  // Rotating the contact plane keeps the magnitude and the force in the plane.
  const double T0 = norm(h.Ft);
  rig.c.n = rig.c.n + real(0.2) * rig.t;
  rig.c.n = rig.c.n / norm(rig.c.n);
  rig.c.vt = zero3();
  law.force(rig.mat, rig.c, real(rig.N), h);
  EXPECT_LT(relErr(norm(h.Ft), T0), kExact);
  EXPECT_LT(std::abs(double(dot(h.Ft, rig.c.n))), kExact * rig.muN);
  // Out of contact: cleared.
  rig.c.overlap = 0;
  law.force(rig.mat, rig.c, real(rig.N), h);
  EXPECT_EQ(norm2(h.Ft), real(0));
}

// ---------------------------------------------------------------------------------------------
// Time step and device callability

TEST(Laws, RayleighStepMatchesRayleighWaveSpeed) {
  // Rayleigh wave speed c_R = eta c_s solves eta^6 - 8 eta^4 + (24 - 16 k^2) eta^2 - 16 (1 - k^2) = 0,
  // k^2 = c_s^2/c_p^2 = (1 - 2 nu)/(2 (1 - nu)); the time step is the time a Rayleigh wave needs
  // for half a circumference, pi R / c_R. The linear fit in nu is good to ~0.3 % for nu in [0.1, 0.45].
  for (double nu : {0.1, 0.2, 0.25, 0.3, 0.4, 0.45}) {
    const double k2 = (1 - 2 * nu) / (2 * (1 - nu));
    double lo = 0.5, hi = 0.999;
    auto g = [&](double e) { const double e2 = e * e; return e2 * e2 * e2 - 8 * e2 * e2 + (24 - 16 * k2) * e2 - 16 * (1 - k2); };
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g(lo) * g(mid) <= 0 ? hi : lo) = mid;
    }
    const double G = kE / (2 * (1 + nu));
    const double dt_exact = M_PI * kR / (0.5 * (lo + hi) * std::sqrt(G / kRho));
    EXPECT_LT(relErr(rayleighTimeStep(real(kR), real(kRho), real(G), real(nu)), dt_exact), 5e-3) << nu;
  }
}

TEST(Laws, LawsRunInsideKernels) {
  // The same contacts evaluated in a parallel_for (default execution space) and on the host.
  const int n = 64;
  using Exec = Kokkos::DefaultExecutionSpace;
  Kokkos::View<real*, Exec::memory_space> out("dem::test::laws::out", n);
  const PairMaterial mat = material(0.5, 2e7);
  const double ay = thorntonYieldOverlap(real(kEstar), real(kRstar), real(2e7));
  const ThorntonNormal normal;
  const MindlinTangential tang;
  auto eval = [=] KOKKOS_FUNCTION(int i) {
    ThorntonNormal::History hn{};
    MindlinTangential::History ht{};
    ContactState c;
    c.R_star = real(kRstar);
    c.dt = real(1e-6);
    c.vt = {real(1e-3 * (i + 1)), real(0), real(0)};
    real acc = 0;
    for (int s = 1; s <= 10; ++s) {
      c.overlap = real(ay * 0.5 * (s <= 6 ? s : 12 - s) * (1 + i % 4));
      const real Fn = normal.force(mat, c, hn);
      acc += Fn + norm(tang.force(mat, c, Fn, ht));
    }
    return acc;
  };
  Kokkos::parallel_for("dem::test::laws::kernel", Kokkos::RangePolicy<Exec>(0, n),
                       KOKKOS_LAMBDA(int i) { out(i) = eval(i); });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  for (int i = 0; i < n; ++i) {
    EXPECT_GT(host(i), real(0));
    EXPECT_EQ(host(i), eval(i));
  }
}

}  // namespace

// math::cbrtPositive (arithmetic-only cube root used by the Mindlin law so that the pair loop can
// be vectorised) against libm's cbrt over the whole positive range, log-uniformly sampled, and at
// the edges: 0, below the smallest normal (returns 0 by contract), exact cubes.
TEST(Math, CbrtPositiveMatchesLibm) {
  std::mt19937_64 rng(7);
  const double lo_exp = sizeof(real) == 8 ? -300 : -36, hi_exp = sizeof(real) == 8 ? 300 : 36;
  std::uniform_real_distribution<double> e(lo_exp, hi_exp);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const real x = real(std::pow(10.0, e(rng)));
    const real a = math::cbrtPositive(x), b = std::cbrt(x);
    worst = std::max(worst, double(std::abs(a - b) / b));
  }
  // Three Halley steps from a < 4 % guess leave rounding only: a few ulp.
  EXPECT_LT(worst, 8 * std::numeric_limits<real>::epsilon());
  EXPECT_EQ(math::cbrtPositive(real(0)), real(0));
  EXPECT_EQ(math::cbrtPositive(real(-1)), real(0));
  EXPECT_EQ(math::cbrtPositive(std::numeric_limits<real>::denorm_min()), real(0));
  EXPECT_NEAR(math::cbrtPositive(real(8)), real(2), 4 * std::numeric_limits<real>::epsilon());
  EXPECT_NEAR(math::cbrtPositive(real(0.125)), real(0.5), 2 * std::numeric_limits<real>::epsilon());
  EXPECT_NEAR(math::cbrtPositive(real(1)), real(1), 2 * std::numeric_limits<real>::epsilon());
}

}  // namespace t_laws

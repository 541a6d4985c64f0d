// Adhesion laws (include/dem/laws/thornton_ning.hpp, van_der_waals.hpp, coulomb.hpp) against closed
// forms derived independently of the law code: the parametric JKR curve (F(a), alpha(a)), its
// characteristic points and separation work, Thornton & Ning's (1998) sticking velocity, a direct
// numerical integration of the plastic stiffness eq. 8.7, Thornton's (1997) restitution (Gamma -> 0),
// the Hamaker energy differentiated numerically, and Coulomb's law. Impacts (dissertation sec. 8.3,
// figs. 33-35 parameters) are integrated by a host velocity-Verlet loop on the overlap alone; their
// force-overlap curves are written as CSV under the test's temp dir only.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "cohesion/adhesion.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/restitution.hpp"

namespace t_adhesion {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;

static_assert(std::is_trivially_copyable_v<ThorntonNingNormal> && std::is_trivially_copyable_v<ThorntonYinTangential> &&
                  std::is_trivially_copyable_v<VanDerWaals> && std::is_trivially_copyable_v<Coulomb>,
              "laws are copied into kernels");
static_assert(std::is_trivially_copyable_v<ThorntonNingNormal::History> &&
                  std::is_trivially_copyable_v<ThorntonYinTangential::History>,
              "history must be POD");

constexpr bool kDouble = sizeof(real) == 8;
// Results exact up to rounding of a few hundred operations / Newton to machine precision.
constexpr double kExact = kDouble ? 1e-9 : 3e-3;
// Relative agreement of two evaluations of the same smooth closed form through different algebra
// (tau form vs parametric form, RK4 vs exact integral): a few ulps times the conditioning (~1e2).
constexpr double kTol = kDouble ? 1e-7 : 3e-5;
// Contact radius near the separation point (a double root of alpha(a)): sqrt(eps) accuracy.
constexpr double kRoot = kDouble ? 1e-6 : 2e-3;

// Section 8.3 adhesive test (Thornton & Ning 1998): R = 2.45 um, rho = 1350, E = 1.2 GPa, nu = 0.3,
// Gamma = 0.2 J/m^2, sigma_y = 35.3 MPa; wall E = 182 GPa, nu = 0.3. Sphere on wall: R* = R, m* = m.
constexpr double kR = 2.45e-6, kRho = 1350, kGamma = 0.2, kSy = 35.3e6;
const BodyMaterial kParticle{1.2e9, 0.3, 0.35, kSy};
const BodyMaterial kWall{182e9, 0.3, 0.35, 0};
const double kMass = 4.0 / 3.0 * M_PI * kR * kR * kR * kRho;

PairMaterial pairMat(bool plastic) {
  PairMaterial m = combine(kParticle, kWall);
  if (!plastic) m.yield_stress = 0;
  return m;
}
ThorntonNingNormal normalLaw(double gamma, double zeta = 0) {
  return makeThorntonNing({kParticle}, kWall, {gamma}, gamma, zeta);
}
ContactState state(double alpha, double rate = 0) {
  ContactState c;
  c.overlap = real(alpha);
  c.overlap_rate = real(rate);
  c.R_star = real(kR);
  c.m_star = real(kMass);
  c.dt = real(1e-10);
  return c;
}

// Closed-form parametric JKR curve (independent of the law's tau/Newton form).
double jkrF(double a, double R, double E, double G) {
  return 4 * E * a * a * a / (3 * R) - std::sqrt(8 * M_PI * G * E * a * a * a);
}
double jkrAlpha(double a, double R, double E, double G) { return a * a / R - std::sqrt(2 * M_PI * G * a / E); }

/// Bisection for the elastic contact radius on the stable branch (a >= a_f).
double bisectRadius(double alpha, double R, double E, double G) {
  double lo = std::cbrt(M_PI * G * R * R / (8 * E)), hi = lo + std::sqrt(R * std::abs(alpha)) + 10 * lo;
  while (jkrAlpha(hi, R, E, G) < alpha) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (jkrAlpha(mid, R, E, G) < alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------------------------------------
// JKR closed forms

TEST(Adhesion, JkrElasticCurveAndCharacteristicPoints) {
  const PairMaterial m = pairMat(false);
  const double E = m.E_star, Fc = 1.5 * M_PI * kGamma * kR;
  const ThorntonNingNormal law = normalLaw(kGamma);
  // (1) any point of the parametric curve (a from the separation radius to 20x it)
  const double af = std::cbrt(M_PI * kGamma * kR * kR / (8 * E));
  for (double s : {1.0001, 1.1, 1.5, 2.0, 3.0, 5.0, 20.0}) {
    ThorntonNingNormal::History h{};
    law.force(m, state(1e-12), h);  // establish the contact (snap-in)
    const double a = s * af;
    const real F = law.force(m, state(jkrAlpha(a, kR, E, kGamma)), h);
    EXPECT_NEAR(F, jkrF(a, kR, E, kGamma), kTol * Fc + kExact * std::abs(jkrF(a, kR, E, kGamma))) << s;
    EXPECT_NEAR(h.a, a, kRoot * a);  // double root at s -> 1: sqrt(rounding) accuracy in a
  }
  // (2) snap-in at alpha = 0+: F = -(8/9) F_c (the jump from 0 is the JKR instability)
  ThorntonNingNormal::History h{};
  EXPECT_EQ(law.force(m, state(-1e-12), h), real(0));  // approaching, gap: no contact yet
  EXPECT_NEAR(law.force(m, state(1e-16), h), -8.0 / 9.0 * Fc, 1e-5 * Fc);
  // (3) quasi-static unloading: minimum -F_c (pull-off, sampled finely: error O(step^2)),
  // separation at alpha_f = -(3/4)(pi^2 Gamma^2 R/E*^2)^{1/3} with F = -(5/9) F_c.
  const double alpha_f = -0.75 * std::cbrt(M_PI * M_PI * kGamma * kGamma * kR / (E * E));
  EXPECT_NEAR(alpha_f, -3 * af * af / kR, 1e-12 * std::abs(alpha_f));
  law.force(m, state(2 * std::abs(alpha_f)), h);
  double Fmin = 0, last = 0;
  const int n = 20000;
  for (int k = 0; k <= n; ++k) {
    const double alpha = 2 * std::abs(alpha_f) + (alpha_f * (1 - 1e-9) - 2 * std::abs(alpha_f)) * k / n;
    last = law.force(m, state(alpha), h);
    Fmin = std::min(Fmin, last);
  }
  EXPECT_NEAR(Fmin, -Fc, 1e-6 * Fc);
  EXPECT_NEAR(last, -5.0 / 9.0 * Fc, 1e-3 * Fc);  // F ~ -5/9 Fc + O(sqrt(alpha - alpha_f))
  EXPECT_EQ(h.state, real(1));
  EXPECT_EQ(law.force(m, state(alpha_f * (1 + 1e-6)), h), real(0));  // just past alpha_f: separated
  EXPECT_EQ(h.state, real(0));
  // range() covers the separation gap
  EXPECT_GE(law.range(0, 1, real(kR), real(0)), real(-alpha_f));
}

/// Work to separate from alpha = 0 to alpha_f on the JKR curve, in units pi Gamma R (pi^2 Gamma^2 R/K^2)^{1/3},
/// K = 4E*/3: with t = sqrt(a/(pi Gamma R^2/K)^{1/3}), int P dd = [2/5 t^10 - 2/3 sqrt6 t^7 + t^4] between
/// t^3 = 1/sqrt6 (separation) and t^3 = 2 sqrt6/3 (alpha = 0), i.e.
/// W = (3/5)(2 sqrt6/3)^{4/3} + (2/5) 6^{-2/3} = 1.27494 (derived for this test).
double separationWork(double R, double E, double G) {
  const double K = 4 * E / 3;
  const double w = 0.6 * std::pow(2 * std::sqrt(6.0) / 3, 4.0 / 3) + 0.4 * std::pow(6.0, -2.0 / 3);
  return w * M_PI * G * R * std::cbrt(M_PI * M_PI * G * G * R / (K * K));
}

TEST(Adhesion, JkrSeparationWorkAndThorntonNingStickingVelocity) {
  const PairMaterial m = pairMat(false);
  const double E = m.E_star;
  const ThorntonNingNormal law = normalLaw(kGamma);
  // trapezoid of the law's force from alpha = 0 down to alpha_f (sqrt end singularity in dF/dalpha:
  // error ~ n^{-3/2}; n = 2e5 gives < 1e-6)
  ThorntonNingNormal::History h{};
  const double alpha_f = -0.75 * std::cbrt(M_PI * M_PI * kGamma * kGamma * kR / (E * E));
  law.force(m, state(1e-15), h);
  const int n = 200000;
  double W = 0, Fprev = law.force(m, state(0), h);
  for (int k = 1; k <= n; ++k) {
    const double a0 = alpha_f * (k - 1) / n, a1 = alpha_f * k / n;
    const double F = law.force(m, state(a1 * (1 - 1e-12)), h);
    W += 0.5 * (F + Fprev) * (a0 - a1);
    Fprev = F;
  }
  const double Wc = separationWork(kR, E, kGamma);
  EXPECT_NEAR(-W, Wc, (kDouble ? 1e-5 : 1e-2) * Wc);
  // Thornton & Ning's sticking velocity for a sphere on a wall, V_s = 1.84 (Gamma^5/(rho^3 E*^2 R^5))^{1/6},
  // is (1/2) m V_s^2 = W with m = (4/3) pi rho R^3 (1.84 is quoted to 3 digits).
  const double Vs = std::sqrt(2 * Wc / kMass);
  const double Vtn = 1.84 * std::pow(std::pow(kGamma, 5) / (std::pow(kRho, 3) * E * E * std::pow(kR, 5)), 1.0 / 6);
  EXPECT_NEAR(Vs, Vtn, 3e-3 * Vtn);
}

// ---------------------------------------------------------------------------------------------
// Impacts: m alpha'' = -F(alpha, alpha') on the overlap alone.

struct Impact {
  double v_out = 0, alpha_end = 0, v_end = 0, Fmin = 0, loop_work = 0;
  bool separated = false;
};

Impact impact(const ThorntonNingNormal& law, const PairMaterial& m, double v, double dt, long max_steps,
              const std::string& csv = "") {
  ThorntonNingNormal::History h{};
  Impact r;
  std::ofstream out;
  if (!csv.empty()) {
    out.open(::testing::TempDir() + csv);
    out << "overlap_m,force_N\n";
  }
  double alpha = -1e-12, w = v, F = 0;
  bool touched = false;
  for (long s = 0; s < max_steps; ++s) {
    const double wh = w - 0.5 * dt * F / kMass;
    const double alpha_old = alpha;
    alpha += dt * wh;
    const double F_old = F;
    F = law.force(m, state(alpha, wh), h);
    r.loop_work += 0.5 * (F + F_old) * (alpha - alpha_old);  // work done on the spring
    w = wh - 0.5 * dt * F / kMass;
    r.Fmin = std::min(r.Fmin, F);
    if (h.state != real(0)) touched = true;
    if (out && s % 20 == 0 && h.state != real(0)) out << alpha << "," << F << "\n";
    if (touched && h.state == real(0)) {
      r.separated = true;
      r.v_out = -w;
      break;
    }
  }
  r.alpha_end = alpha;
  r.v_end = w;
  return r;
}

double hertzStep(const PairMaterial& m, double v) {
  return double(hertzCollisionTime(real(kMass), real(kR), m.E_star, real(v))) / 4000;
}

TEST(Adhesion, ElasticImpactsAboveAndBelowCapture) {
  const PairMaterial m = pairMat(false);
  const double Vc = std::sqrt(2 * separationWork(kR, m.E_star, kGamma) / kMass);
  // Above capture: all the lost energy is the separation work W, e = sqrt(1 - (Vc/v)^2).
  for (double x : {1.5, 3.0}) {
    const double v = x * Vc, dt = hertzStep(m, v);
    const Impact r = impact(normalLaw(kGamma), m, v, dt, 10000000, "adhesion_elastic_" + std::to_string(int(x * 10)) + ".csv");
    ASSERT_TRUE(r.separated);
    // dt-limited: the force jumps at snap-in and at separation are resolved to O(dt) ~ 1e-4 in e.
    EXPECT_NEAR(r.v_out / v, std::sqrt(1 - 1 / (x * x)), 2e-3) << x;
  }
  // Below capture without damping: it stays caught, oscillating with undiminished amplitude.
  const double v = 0.7 * Vc, dt = hertzStep(m, v);
  const Impact r0 = impact(normalLaw(kGamma), m, v, dt, 400000);
  EXPECT_FALSE(r0.separated);
  // With damping: stuck, and the motion decays to the zero-load JKR equilibrium
  // a_0^3 = 9 pi Gamma R^2/(2 E*), alpha_0 = a_0^2/(3R).
  const Impact r1 = impact(normalLaw(kGamma, 0.2), m, v, dt, 400000, "adhesion_capture_damped.csv");
  EXPECT_FALSE(r1.separated);
  const double a0 = std::cbrt(9 * M_PI * kGamma * kR * kR / (2 * m.E_star)), alpha0 = a0 * a0 / (3 * kR);
  EXPECT_NEAR(r1.alpha_end, alpha0, 1e-3 * alpha0);
  EXPECT_LT(std::abs(r1.v_end), 1e-3 * v);
}

TEST(Adhesion, ZeroAdhesionIsThornton1997) {
  const PairMaterial m = pairMat(true);
  const double Vy = thorntonYieldVelocity(real(kMass), real(kR), m.E_star, m.yield_stress);
  for (double x : {2.0, 10.0}) {
    const double v = x * Vy;
    const Impact r = impact(normalLaw(0), m, v, hertzStep(m, v), 10000000);
    ASSERT_TRUE(r.separated);
    EXPECT_NEAR(r.v_out / v, thorntonRestitution(real(x)), 2e-3) << x;
  }
}

/// Eq. 8.7 integrated directly (RK4 in alpha) with a from bisection and a_y from bisection on eq. 8.6.
TEST(Adhesion, PlasticLoadingIsTheIntegralOfEq87) {
  const PairMaterial m = pairMat(true);
  const double E = m.E_star, R = kR, G = kGamma, sy = kSy, Fc = 1.5 * M_PI * G * R;
  double lo = 1e-12, hi = 1e-3;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (2 * E * mid / (M_PI * R) - std::sqrt(2 * G * E / (M_PI * mid)) < sy ? lo : hi) = mid;
  }
  const double ay = lo, alpha_y = jkrAlpha(ay, R, E, G);
  auto kp = [&](double alpha) {
    const double a = bisectRadius(alpha, R, E, G);
    const double s1 = std::sqrt(4 * E * a * a * a / (3 * R)), sc = std::sqrt(Fc);
    return (3 * M_PI * R * sy * s1 - 2 * E * ay * sc) / (3 * s1 - sc);
  };
  const ThorntonNingNormal law = normalLaw(G);
  ThorntonNingNormal::History h{};
  // elastic below yield
  law.force(m, state(1e-15), h);
  EXPECT_NEAR(law.force(m, state(0.5 * alpha_y), h), jkrF(bisectRadius(0.5 * alpha_y, R, E, G), R, E, G), kTol * Fc);
  double F = jkrF(ay, R, E, G), alpha = alpha_y;
  const double dal = alpha_y / 200;
  for (int k = 1; k <= 4000; ++k) {
    const double k1 = kp(alpha), k2 = kp(alpha + dal / 2), k4 = kp(alpha + dal);
    F += dal * (k1 + 4 * k2 + k4) / 6;
    alpha += dal;
    if (k % 500 == 0) {
      const double Fl = law.force(m, state(alpha), h);
      EXPECT_NEAR(Fl, F, kTol * std::abs(F) + 1e-9 * Fc) << k;
    }
  }
  EXPECT_GT(h.R_p, real(1.2 * R));  // the contact has yielded and flattened (R_p = 1.33 R here)
}

TEST(Adhesion, PlasticUnloadingFollowsJkrOnRp) {
  const PairMaterial m = pairMat(true);
  const double E = m.E_star, G = kGamma;
  const ThorntonNingNormal law = normalLaw(G);
  ThorntonNingNormal::History h{};
  law.force(m, state(1e-15), h);
  const double alpha_max = 100e-9;
  const double Fmax = law.force(m, state(alpha_max), h);
  const double amax = bisectRadius(alpha_max, kR, E, G);
  // eq. 8.10 with T = 0: the JKR curve on R_p through (a_max, F_max)
  const double Rp = 4 * E * amax * amax * amax / (3 * (Fmax + std::sqrt(8 * M_PI * G * E * amax * amax * amax)));
  const double alpha_p = alpha_max - jkrAlpha(amax, Rp, E, G);
  EXPECT_NEAR(h.R_p, Rp, 1e-9 * Rp + (kDouble ? 0 : 1e-3 * Rp));
  const double af = std::cbrt(M_PI * G * Rp * Rp / (8 * E));
  for (double s : {0.99, 0.8, 0.5, 0.2, 0.05}) {  // a between a_f(R_p) and a_max
    const double a = af + s * (amax - af);
    const double Fl = law.force(m, state(alpha_p + jkrAlpha(a, Rp, E, G)), h);
    EXPECT_NEAR(Fl, jkrF(a, Rp, E, G), kTol * Fmax) << s;
  }
  // reloading returns along the same curve and joins the virgin curve at alpha_max
  EXPECT_NEAR(law.force(m, state(alpha_max), h), Fmax, 1e-9 * Fmax + (kDouble ? 0 : 1e-3 * Fmax));
  // minimum -F_cu = -1.5 pi Gamma R_p, separation at alpha_p - (3/4)(pi^2 G^2 Rp/E^2)^{1/3} (F = -5/9 F_cu)
  const double Fcu = 1.5 * M_PI * G * Rp, alpha_sep = alpha_p - 0.75 * std::cbrt(M_PI * M_PI * G * G * Rp / (E * E));
  double Fmin = 0, last = 0;
  const int n = 20000;
  for (int k = 0; k <= n; ++k) {
    last = law.force(m, state(alpha_max + (alpha_sep + 1e-9 * std::abs(alpha_sep) - alpha_max) * k / n), h);
    Fmin = std::min(Fmin, last);
  }
  EXPECT_NEAR(Fmin, -Fcu, 1e-5 * Fcu);
  EXPECT_NEAR(last, -5.0 / 9.0 * Fcu, 2e-3 * Fcu);
  EXPECT_EQ(law.force(m, state(alpha_sep - 1e-6 * std::abs(alpha_sep)), h), real(0));
  EXPECT_GT(Fcu, 1.5 * M_PI * G * kR);  // plastic flattening raises the pull-off force (eq. 8.14)
}

TEST(Adhesion, Figure34PlasticAdhesiveImpacts) {
  // Fig. 34: R = 2.45 um at 2, 5, 10 m/s. Loading curves coincide, unloading gets stiffer and its
  // tensile peak deeper with speed; energy bookkeeping: (1/2) m (v^2 - v_out^2) = loop work.
  const PairMaterial m = pairMat(true);
  double prev_Fmin = 0, prev_e = 1;
  for (double v : {2.0, 5.0, 10.0}) {
    const Impact r = impact(normalLaw(kGamma), m, v, hertzStep(m, v), 20000000,
                            "adhesion_fig34_" + std::to_string(int(v)) + "ms.csv");
    ASSERT_TRUE(r.separated) << v;
    const double e = r.v_out / v;
    // e(v) rises from 0 at the sticking velocity, peaks, then falls as plasticity dominates
    // (Thornton & Ning 1998, fig. 6): compare only the two plastic-dominated speeds.
    if (v > 5) {
      EXPECT_LT(e, prev_e);
    }
    EXPECT_LT(r.Fmin, prev_Fmin);
    EXPECT_LT(r.Fmin, -1.5 * M_PI * kGamma * kR);  // below the elastic pull-off: R_p > R*
    const double lost = 0.5 * kMass * (v * v - r.v_out * r.v_out);
    EXPECT_NEAR(lost, r.loop_work, 1e-3 * lost) << v;  // trapezoid vs Verlet: O(dt^2)
    prev_Fmin = r.Fmin;
    prev_e = e;
  }
  // Below capture (plastic, damped): stays stuck, comes to rest.
  const Impact r = impact(normalLaw(kGamma, 0.2), m, 0.2, hertzStep(m, 0.2), 400000);
  EXPECT_FALSE(r.separated);
  EXPECT_LT(std::abs(r.v_end), 1e-3 * 0.2);
}

TEST(Adhesion, DampingOnlyDissipates) {
  const PairMaterial m = pairMat(true);
  const ThorntonNingNormal damped = normalLaw(kGamma, 0.3), plain = normalLaw(kGamma, 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const double alpha = 50e-9 * (u(rng) + 1), rate = 3 * u(rng);
    ThorntonNingNormal::History h1{}, h2{};
    damped.force(m, state(1e-15), h1);
    plain.force(m, state(1e-15), h2);
    const double Fd = damped.force(m, state(alpha, rate), h1) - plain.force(m, state(alpha, rate), h2);
    EXPECT_GE(Fd * rate, 0.0);  // power extracted from the normal motion: -Fd alpha' <= 0
    // the magnitude is 2 zeta sqrt(2 E* a m*) |rate|
    EXPECT_NEAR(Fd, 2 * 0.3 * std::sqrt(2 * m.E_star * h1.a * kMass) * rate, kTol * std::abs(Fd) + 1e-30);
  }
}

// ---------------------------------------------------------------------------------------------
// Thornton-Yin tangential

TEST(Adhesion, ThorntonYinLimitsStiffnessAndNoNaN) {
  PairMaterial m = pairMat(false);
  m.mu = real(0.35);
  const double E = m.E_star, Gs = m.G_star, Fc = 1.5 * M_PI * kGamma * kR;
  const ThorntonYinTangential law = makeThorntonYin({kGamma}, kGamma);
  // sliding limit values, eq. 8.18 and 8.19
  EXPECT_NEAR(ThorntonYinTangential::slidingLimit(real(0), real(Fc), m.mu, m.E_star, m.G_star), 0.35 * 2 * Fc, kExact * Fc);
  {
    const double F = -0.6 * Fc, F1 = F + 2 * Fc + 2 * std::sqrt(Fc * (F + Fc));
    EXPECT_NEAR(ThorntonYinTangential::slidingLimit(real(F), real(Fc), m.mu, m.E_star, m.G_star),
                0.35 * F1 * std::pow(1 - (F1 - F) / (3 * F1), 1.5), kExact * Fc);
  }
  // the two branches meet at -0.3 F_c to within 1 % (documented jump of the source's criterion)
  const double Tl = ThorntonYinTangential::slidingLimit(real(-0.3 * Fc * (1 + 1e-9)), real(Fc), m.mu, m.E_star, m.G_star);
  const double Tr = ThorntonYinTangential::slidingLimit(real(-0.3 * Fc), real(Fc), m.mu, m.E_star, m.G_star);
  EXPECT_NEAR(Tl / Tr, 1.0, 0.01);
  // first increment: k_t = 8 G* a with the JKR radius (eq. 8.5 at T = 0), ds small
  const double alpha = 20e-9, a = bisectRadius(alpha, kR, E, kGamma), Fn = jkrF(a, kR, E, kGamma);
  ContactState c = state(alpha);
  c.vt = {real(1e-3), 0, 0};
  ThorntonYinTangential::History h{};
  Vec3 Ft = law.force(m, c, real(Fn), h);
  EXPECT_NEAR(Ft.x, -8 * Gs * a * 1e-3 * 1e-10, 1e-6 * 8 * Gs * a * 1e-13);
  // drive far beyond the peeling and sliding limits: finite, capped at the sliding limit, and in
  // peeled state the radius is eq. 8.17's (continuous at T_c)
  const double Tlim = ThorntonYinTangential::slidingLimit(real(Fn), real(Fc), m.mu, m.E_star, m.G_star);
  c.vt = {real(1e3), real(-2e2), 0};
  for (int k = 0; k < 50; ++k) {
    Ft = law.force(m, c, real(Fn), h);
    ASSERT_TRUE(std::isfinite(Ft.x) && std::isfinite(Ft.y) && std::isfinite(Ft.z));
    EXPECT_LE(norm(Ft), Tlim * (1 + 1e-9));
  }
  EXPECT_NEAR(norm(Ft), Tlim, 1e-9 * Tlim + (kDouble ? 0 : 1e-4 * Tlim));
  // Gamma = 0 is the linear spring-Coulomb law
  const ThorntonYinTangential dry = makeThorntonYin({0.0}, 0.0);
  LinearCoulombTangential lc;
  ThorntonYinTangential::History h1{};
  LinearCoulombTangential::History h2{};
  const double FnH = 4.0 / 3.0 * E * std::sqrt(kR) * std::pow(alpha, 1.5);  // Hertz, as the overlap
  c.vt = {real(1e-2), real(3e-3), 0};
  for (int k = 0; k < 30; ++k) {
    const Vec3 A = dry.force(m, c, real(FnH), h1), B = lc.force(m, c, real(FnH), h2);
    EXPECT_NEAR(A.x, B.x, kTol * std::abs(B.x) + 1e-30);
    EXPECT_NEAR(A.y, B.y, kTol * std::abs(B.y) + 1e-30);
  }
  // extreme inputs
  for (double F : {-1e3, -Fc, 0.0, 1e3}) {
    ThorntonYinTangential::History hx{};
    ContactState cx = state(1e-6);
    cx.vt = {real(1e30), real(-1e30), real(1e-30)};
    const Vec3 X = law.force(m, cx, real(F), hx);
    EXPECT_TRUE(std::isfinite(X.x) && std::isfinite(X.y) && std::isfinite(X.z)) << F;
  }
}

// ---------------------------------------------------------------------------------------------
// van der Waals

/// Hamaker sphere-sphere energy (independent closed form, differentiated numerically below).
double hamakerEnergy(double A, double S, double R1, double R2) {
  const double d = R1 + R2 + S, p = d * d - (R1 + R2) * (R1 + R2), q = d * d - (R1 - R2) * (R1 - R2);
  return -A / 6 * (2 * R1 * R2 / p + 2 * R1 * R2 / q + std::log(p / q));
}

TEST(Adhesion, VanDerWaalsMatchesHamaker) {
  const double A = 6.5e-20, R1 = 1e-5, R2 = 2.5e-5, Rs = R1 * R2 / (R1 + R2);
  const VanDerWaals law = makeVanDerWaals({A, 2 * A}, A, 4e-10, 1e-6, 0.5);
  for (double S : {1e-9, 1e-8, 1e-7, 4.9e-7}) {
    const double h = 1e-5 * S;
    const double Fref = (hamakerEnergy(A, S + h, R1, R2) - hamakerEnergy(A, S - h, R1, R2)) / (2 * h);
    NoHistory nh;
    const real F = -law.force(0, 0, real(R1), real(R2), state(-S), nh).Fn;
    EXPECT_NEAR(F, Fref, (kDouble ? 1e-6 : 1e-3) * Fref) << S;  // central difference O(h^2) + rounding/h
  }
  // Derjaguin limit A R*/(6 S^2), and the sphere-plane limit (Rj -> inf vs Rj = 0)
  EXPECT_NEAR(VanDerWaals::hamakerForce(real(A), real(1e-9), real(R1), real(R2)), A * Rs / (6e-18), 2e-4 * A * Rs / 6e-18);
  const double Fp = VanDerWaals::hamakerForce(real(A), real(1e-8), real(R1), real(0));
  EXPECT_NEAR(Fp, 2.0 / 3.0 * A * R1 * R1 * R1 / (1e-16 * std::pow(1e-8 + 2 * R1, 2)), kExact * Fp);
  EXPECT_NEAR(VanDerWaals::hamakerForce(real(A), real(1e-8), real(R1), real(1e3)), Fp, 1e-6 * Fp);
  // in contact: constant F(S_min); pair table (0,1) = sqrt(A * 2A)
  NoHistory nh;
  EXPECT_EQ(law.force(0, 0, real(R1), real(R2), state(1e-8), nh).Fn,
            -VanDerWaals::hamakerForce(real(A), real(4e-10), real(R1), real(R2)));
  EXPECT_NEAR(-law.force(0, 1, real(R1), real(R2), state(1e-8), nh).Fn,
              std::sqrt(2.0) * VanDerWaals::hamakerForce(real(A), real(4e-10), real(R1), real(R2)), kExact * 1e-3);
  // taper: continuous at S_max (F -> 0) and at S_on; zero beyond
  const double Smax = 1e-6;
  EXPECT_EQ(law.force(0, 0, real(R1), real(R2), state(-Smax * 1.0001), nh).Fn, real(0));
  EXPECT_LT(-law.force(0, 0, real(R1), real(R2), state(-Smax * 0.9999), nh).Fn,
            1e-6 * VanDerWaals::hamakerForce(real(A), real(Smax), real(R1), real(R2)));
  const double Son = 0.5 * Smax;
  EXPECT_NEAR(law.force(0, 0, real(R1), real(R2), state(-Son * 1.000001), nh).Fn,
              law.force(0, 0, real(R1), real(R2), state(-Son * 0.999999), nh).Fn, 1e-4 * VanDerWaals::hamakerForce(real(A), real(Son), real(R1), real(R2)));
  // energy error of the taper relative to the untruncated work from S_min: below S_min/S_on
  double Wt = 0, Wf = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {  // log-spaced midpoint rule from S_min to 1e4 S_min (beyond: Derjaguin tail)
    const double s0 = 4e-10 * std::pow(1e5, double(k) / n), s1 = 4e-10 * std::pow(1e5, double(k + 1) / n), s = std::sqrt(s0 * s1);
    Wt += -law.force(0, 0, real(R1), real(R2), state(-s), nh).Fn * (s1 - s0);
    Wf += VanDerWaals::hamakerForce(real(A), real(s), real(R1), real(R2)) * (s1 - s0);
  }
  Wf += A * Rs / (6 * 4e-10 * 1e5);
  const double rel = (Wf - Wt) / Wf;
  EXPECT_GT(rel, 0.0);
  EXPECT_LT(rel, 4e-10 / Son);
}

// ---------------------------------------------------------------------------------------------
// Coulomb

TEST(Adhesion, CoulombClosedFormAndCutoff) {
  const double q = 1e-15, R = 1e-4, rc = 10 * 2 * R;
  const Coulomb law = makeCoulomb({q, -2 * q}, 2.0, rc);
  const double k = 1 / (4 * M_PI * 8.8541878128e-12 * 2.0);
  NoHistory nh;
  for (double gap : {0.0, 1e-5, 1e-4, 1e-3}) {
    const double d = 2 * R + gap;
    const double F = law.force(0, 0, real(R), real(R), state(-gap), nh).Fn;
    EXPECT_NEAR(F, k * q * q / (d * d) * (1 - d * d / (rc * rc)), kExact * k * q * q / (d * d));
    EXPECT_GT(F, 0.0);                                                            // like charges repel
    EXPECT_LT(law.force(0, 1, real(R), real(R), state(-gap), nh).Fn, real(0));  // unlike attract
  }
  // shift error at contact is (d/rc)^2 = 1 %; continuity at the cut-off, zero beyond, no wall force
  const double Fc = law.force(0, 0, real(R), real(R), state(-(rc * 0.999999 - 2 * R)), nh).Fn;
  EXPECT_LT(std::abs(Fc), 1e-5 * k * q * q / (rc * rc));
  EXPECT_EQ(law.force(0, 0, real(R), real(R), state(-(rc * 1.000001 - 2 * R)), nh).Fn, real(0));
  EXPECT_EQ(law.force(0, 2, real(R), real(0), state(0), nh).Fn, real(0));
  EXPECT_NEAR(law.range(0, 1, real(R), real(R)), rc - 2 * R, kExact * rc);
  EXPECT_EQ(law.range(0, 2, real(R), real(0)), real(0));
}

// ---------------------------------------------------------------------------------------------
// Properties: third law / swap symmetry, frame independence, no NaN, kernels

Vec3 rotate(Vec3 v, double ax, double ay, double az) {
  auto rx = [&](Vec3 a) { return Vec3{a.x, real(std::cos(ax) * a.y - std::sin(ax) * a.z), real(std::sin(ax) * a.y + std::cos(ax) * a.z)}; };
  auto ry = [&](Vec3 a) { return Vec3{real(std::cos(ay) * a.x + std::sin(ay) * a.z), a.y, real(-std::sin(ay) * a.x + std::cos(ay) * a.z)}; };
  auto rz = [&](Vec3 a) { return Vec3{real(std::cos(az) * a.x - std::sin(az) * a.y), real(std::sin(az) * a.x + std::cos(az) * a.y), a.z}; };
  return rz(ry(rx(v)));
}

TEST(Adhesion, ThirdLawSwapSymmetryAndFrameIndependence) {
  PairMaterial m = pairMat(true);
  m.mu = real(0.35);
  const VanDerWaals vdw = makeVanDerWaals({6e-20, 1e-19}, 3e-20, 4e-10, 1e-6, 0.5);
  const Coulomb cou = makeCoulomb({1e-15, -3e-15}, 1.0, 1e-3);
  const ThorntonYinTangential ty = makeThorntonYin({0.2, 0.05}, 0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  NoHistory nh;
  for (int t = 0; t < 50; ++t) {
    const double Ri = 1e-5 * (1 + u(rng)), Rj = 1e-5 * (1 + 3 * u(rng)), gap = 1e-7 * (u(rng) - 0.3);
    ContactState c = state(-gap);
    c.R_star = real(Ri * Rj / (Ri + Rj));
    c.n = detail::safeUnit(Vec3{real(u(rng) - 0.5), real(u(rng) - 0.5), real(u(rng) - 0.5)});
    c.vt = tangential(Vec3{real(u(rng) - 0.5), real(u(rng) - 0.5), real(u(rng) - 0.5)}, c.n);
    ContactState cs = c;  // seen from j
    cs.n = -c.n;
    cs.vt = -c.vt;
    // scalar laws: Fn(i) on i along -n equals Fn(j) on j along +n -> F_j = -F_i
    EXPECT_EQ(vdw.force(0, 1, real(Ri), real(Rj), c, nh).Fn, vdw.force(1, 0, real(Rj), real(Ri), cs, nh).Fn);
    EXPECT_EQ(cou.force(0, 1, real(Ri), real(Rj), c, nh).Fn, cou.force(1, 0, real(Rj), real(Ri), cs, nh).Fn);
    // tangential: a few steps from i's and j's view (j's history = flip of i's)
    ThorntonYinTangential::History hi{}, hj{};
    const real Fn = real(1e-6 * u(rng));
    ContactState cp = c;
    cp.overlap = real(std::abs(gap));
    ContactState csp = cs;
    csp.overlap = cp.overlap;
    ContactState cr = cp;  // rotated frame
    const double ax = 6 * u(rng), ay = 6 * u(rng), az = 6 * u(rng);
    cr.n = rotate(cp.n, ax, ay, az);
    cr.vt = rotate(cp.vt, ax, ay, az);
    ThorntonYinTangential::History hr{};
    for (int s = 0; s < 5; ++s) {
      const Vec3 Fi = ty.force(0, 1, m, cp, Fn, hi);
      const Vec3 Fj = ty.force(1, 0, m, csp, Fn, hj);
      const Vec3 Fr = ty.force(0, 1, m, cr, Fn, hr);
      const Vec3 Fir = rotate(Fi, ax, ay, az);
      const double sc = 1e-9 * (norm(Fi) + 1e-30);
      EXPECT_NEAR(Fi.x, -Fj.x, sc);
      EXPECT_NEAR(Fi.y, -Fj.y, sc);
      EXPECT_NEAR(Fi.z, -Fj.z, sc);
      EXPECT_NEAR(Fr.x, Fir.x, 1e-6 * norm(Fi));
      EXPECT_NEAR(Fr.y, Fir.y, 1e-6 * norm(Fi));
      EXPECT_NEAR(Fr.z, Fir.z, 1e-6 * norm(Fi));
    }
    ThorntonYinTangential::History hf = hi;
    hf.flip();
    EXPECT_EQ(hf.Ft.x, hj.Ft.x);
  }
  // the normal law depends only on scalars (overlap, rate): swap and rotation cannot change it; its
  // pair table is symmetric.
  const ThorntonNingNormal tn = makeThorntonNing({kParticle, kWall}, kWall, {0.2, 0.05}, 0.1, 0.1);
  EXPECT_EQ(tn.gamma[0][1], tn.gamma[1][0]);
  EXPECT_EQ(tn.gamma[0][2], tn.gamma[2][0]);
  EXPECT_EQ(tn.range(0, 1, real(1e-5), real(2e-5)), tn.range(1, 0, real(2e-5), real(1e-5)));
}

TEST(Adhesion, NoNaNAtExtremeInputs) {
  const ThorntonNingNormal law = normalLaw(kGamma, 0.5);
  for (bool plastic : {false, true}) {
    const PairMaterial m = pairMat(plastic);
    ThorntonNingNormal::History h{};
    for (double alpha : {1e-30, 1e-20, 1e-9, 1e-6, 1e-3, 1.0, 1e-9, -1e-30, -1e-8, 1e-3, -1.0, 0.0, 1e-12}) {
      const real F = law.force(m, state(alpha, 1e3), h);
      ASSERT_TRUE(std::isfinite(F)) << alpha;
      ASSERT_TRUE(std::isfinite(h.R_p) && std::isfinite(h.alpha_p) && std::isfinite(h.a));
    }
  }
  EXPECT_EQ(jkr::solveTau(real(-1e300)), real(1));
  EXPECT_TRUE(std::isfinite(jkr::solveTau(real(1e300))));
  const VanDerWaals vdw = makeVanDerWaals({1e-19}, 1e-19);
  const Coulomb cou = makeCoulomb({1e-12}, 1.0, 1e-3);
  NoHistory nh;
  for (double ov : {1.0, 1e-3, 0.0, -1e-12, -1.0}) {
    EXPECT_TRUE(std::isfinite(vdw.force(0, 0, real(1e-6), real(1e-6), state(ov), nh).Fn));
    EXPECT_TRUE(std::isfinite(vdw.force(0, 1, real(1e-6), real(0), state(ov), nh).Fn));
    EXPECT_TRUE(std::isfinite(cou.force(0, 0, real(1e-6), real(1e-6), state(ov), nh).Fn));
  }
  EXPECT_THROW(makeVanDerWaals({1e-19}, 0, 1e-9, 1e-10), std::invalid_argument);
  EXPECT_THROW(makeCoulomb({1, 2, 3, 4, 5}, 1, 1), std::invalid_argument);
  EXPECT_THROW(makeThorntonNing({kParticle}, kWall, {-1.0}, 0, 0), std::invalid_argument);
}

TEST(Adhesion, LawsRunInsideKernels) {
  const int n = 32;
  using Exec = Kokkos::DefaultExecutionSpace;
  Kokkos::View<real*, Exec::memory_space> out("dem::test::adhesion::out", n);
  const PairMaterial m = pairMat(true);
  const ThorntonNingNormal tn = normalLaw(kGamma, 0.1);
  const ThorntonYinTangential ty = makeThorntonYin({kGamma}, kGamma);
  const VanDerWaals vdw = makeVanDerWaals({1e-19}, 1e-19);
  const Coulomb cou = makeCoulomb({1e-15}, 1.0, 1e-4);
  const real R = real(kR), M = real(kMass);
  auto eval = [=] KOKKOS_FUNCTION(int i) {
    ThorntonNingNormal::History hn{};
    ThorntonYinTangential::History ht{};
    NoHistory nh;
    ContactState c;
    c.R_star = R;
    c.m_star = M;
    c.dt = real(1e-10);
    c.vt = {real(1e-2 * (i + 1)), real(0), real(0)};
    real acc = 0;
    for (int s = 0; s < 12; ++s) {
      c.overlap = real(1e-8) * real(s <= 6 ? s : 12 - s - 2) * real(1 + i % 3);
      const real Fn = tn.force(0, 1, m, c, hn);
      acc += Fn + norm(ty.force(0, 1, m, c, Fn, ht)) + vdw.force(0, 1, R, real(0), c, nh).Fn +
             cou.force(0, 0, R, R, c, nh).Fn;
    }
    return acc;
  };
  Kokkos::parallel_for("dem::test::adhesion::kernel", Kokkos::RangePolicy<Exec>(0, n),
                       KOKKOS_LAMBDA(int i) { out(i) = eval(i); });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(std::isfinite(host(i)));
    EXPECT_EQ(host(i), eval(i));
  }
}

}  // namespace

}  // namespace t_adhesion

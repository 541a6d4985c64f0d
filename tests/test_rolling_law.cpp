// Rolling resistance laws (include/dem/laws/rolling.hpp) called directly, against closed forms for a
// single solid sphere rolling without slip on a plane or a slope (Ai, Chen, Rotter & Ooi, Powder
// Technol. 206 (2011) 269, models A and C). The sphere's translational and rotational ODEs are
// integrated here on the host, in double (the integrator is not under test; the law runs in `real`).
//
// The sphere on a slope of angle alpha (alpha = 0: horizontal plane). x runs down the slope, z along the
// outward normal of the plane, the sphere's centre at height R; the contact normal (particle -> wall)
// is n = -z and the wall does not rotate, so omega_rel = w. Rolling down the slope is w = w_y y with
// the no-slip condition v = R w_y (contact point velocity v x + w_y y x (-R z) = (v - R w_y) x = 0).
// With friction F (along x, on the sphere, at r_c = -R z) and the rolling torque M_y:
//     m dv/dt = m g sin(alpha) + F,     I dw/dt = -R F + M_y,    I = (2/5) m R^2 (solid sphere).
// The no-slip constraint dv/dt = R dw/dt fixes F = m (R M_y - I g sin(alpha)) / J, J = I + m R^2, so
//     dv/dt = (m R^2 g sin(alpha) + R M_y) / J.
// The contact point's moment balance gives the same: J dw/dt = m g R sin(alpha) + M_y; J = (7/5) m R^2 is
// exactly the law's I_r for a sphere on a wall (I_i + m_i R_i^2), and the rolling radius is R (R_j -> inf).
// Rolling resistance |M_y| = mu_r R Fn, Fn = m g cos(alpha):
//   * on the plane (alpha = 0) the torque decelerates the sphere at
//         a = R mu_r R m g / ((7/5) m R^2) = (5/7) mu_r g,
//     so it stops after t = v0/a at the distance v0^2/(2a);
//   * on a slope it can hold the sphere only while m g R sin(alpha) <= mu_r R m g cos(alpha), i.e.
//     tan(alpha) <= mu_r (the static limit of the EPSD torque cap M_m = mu_r R Fn); at rest the spring
//     torque is M_k = -m g R sin(alpha) y; above the limit the sphere rolls and accelerates at
//         a = (5/7) g (sin(alpha) - mu_r cos(alpha)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "dem/laws/rolling.hpp"

namespace t_rolling_law {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;

static_assert(std::is_trivially_copyable_v<ConstantTorqueRolling> && std::is_trivially_copyable_v<EpsdRolling> &&
                  std::is_trivially_copyable_v<NoRolling>,
              "laws are copied into kernels");
static_assert(std::is_trivially_copyable_v<EpsdRolling::History> && std::is_trivially_copyable_v<RollingState>,
              "history and state must be POD");
static_assert(std::is_empty_v<ConstantTorqueRolling::History>, "model A keeps no history");

constexpr bool kDouble = sizeof(real) == 8;
// Relative rounding of one law evaluation (a few tens of operations), and of a steady state reached by
// accumulating many such evaluations (spring torque in the history).
constexpr double kEval = kDouble ? 1e-12 : 2e-6;
constexpr double kSteady = kDouble ? 1e-9 : 1e-4;

constexpr double kG = 9.81;
// Glass bead: R = 1 mm, rho = 2500 kg/m^3.
constexpr double kR = 1e-3;
const double kMass = 4.0 / 3.0 * M_PI * kR * kR * kR * 2500.0;
const double kI = 0.4 * kMass * kR * kR;   // solid sphere
const double kJ = kI + kMass * kR * kR;    // about the contact point: (7/5) m R^2
// Normal stiffness [N/m]: about the Hertz tangent stiffness 2 E* a of this bead resting under its own
// weight on glass (E* ~ 33 GPa, Fn ~ 1e-4 N: alpha ~ 1.7e-9 m, a ~ 1.3 um).
constexpr double kKn = 1e5;

Vec3 v3(double x, double y, double z) { return {real(x), real(y), real(z)}; }

/// The single sphere on a slope, rolling without slip; w is w_y.
struct Sphere {
  double x = 0, v = 0, w = 0;
};

/// One symplectic Euler step with rolling torque M_y from `law(state)`; returns M_y.
template <class Law>
double step(Sphere& s, double alpha, double dt, Law&& law, bool tell_inertia = true) {
  RollingState st;
  st.n = v3(0, 0, -1);
  st.w_rel = v3(0, s.w, 0);
  st.R_star = detail::rollingRadius(real(kR), real(0));
  st.Fn = real(kMass * kG * std::cos(alpha));
  st.kn = real(kKn);
  st.I_r = tell_inertia ? detail::rollingInertia(detail::contactPointInertia(real(kI), real(kMass), real(kR)), real(0))
                        : real(0);
  st.dt = real(dt);
  const Vec3 M = law(st);
  const double My = double(M.y);
  const double F = kMass * (kR * My - kI * kG * std::sin(alpha)) / kJ;  // no-slip constraint force
  s.v += dt * (kG * std::sin(alpha) + F / kMass);
  s.w += dt * (-kR * F + My) / kI;
  s.x += dt * s.v;
  return My;
}

// ---------------------------------------------------------------------------------------------
// Helpers and builders

TEST(RollingLaw, RadiusAndInertiaHelpers) {
  const real m = real(kMass), I = real(kI), R = real(kR);
  // Sphere on a wall: R_r = R, I_r = (7/5) m R^2.
  EXPECT_EQ(detail::rollingRadius(R, real(0)), R);
  EXPECT_NEAR(detail::rollingInertia(detail::contactPointInertia(I, m, R), real(0)), 1.4 * kMass * kR * kR,
              kEval * kJ);
  // Two equal spheres: R_r = R/2, I_r = (7/10) m R^2.
  EXPECT_NEAR(detail::rollingRadius(R, R), 0.5 * kR, kEval * kR);
  const real J = detail::contactPointInertia(I, m, R);
  EXPECT_NEAR(detail::rollingInertia(J, J), 0.7 * kMass * kR * kR, kEval * kJ);
  // Unequal: 1 mm and 3 mm give 0.75 mm; symmetric in i, j.
  EXPECT_NEAR(detail::rollingRadius(real(1e-3), real(3e-3)), 0.75e-3, kEval * 1e-3);
  EXPECT_EQ(detail::rollingRadius(real(1e-3), real(3e-3)), detail::rollingRadius(real(3e-3), real(1e-3)));
  EXPECT_NEAR(detail::rollingInertia(real(2), real(6)), 1.5, kEval);
}

TEST(RollingLaw, BuildersUseTheArithmeticMean) {
  const ConstantTorqueRolling a = makeConstantTorqueRolling({0.1, 0.3}, 0.05);
  EXPECT_NEAR(a.mu_r[0][0], 0.1, kEval);
  EXPECT_NEAR(a.mu_r[1][1], 0.3, kEval);
  EXPECT_NEAR(a.mu_r[0][1], 0.2, kEval);
  EXPECT_EQ(a.mu_r[0][1], a.mu_r[1][0]);
  EXPECT_NEAR(a.mu_r[0][2], 0.075, kEval);  // species 0 with the wall (index n_species = 2)
  EXPECT_NEAR(a.mu_r[2][1], 0.175, kEval);
  EXPECT_EQ(a.mu_r[2][2], real(0));         // wall-wall unused
  EXPECT_EQ(a.mu_r[3][0], real(0));         // beyond the species

  const EpsdRolling e = makeEpsdRolling({0.1, 0.2, 0.4}, 0.0, {0.3}, 0.1);
  EXPECT_NEAR(e.mu_r[1][2], 0.3, kEval);
  EXPECT_NEAR(e.mu_r[2][3], 0.2, kEval);    // a smooth wall halves a rough species' resistance
  EXPECT_NEAR(e.eta_r[0][2], 0.3, kEval);   // one damping ratio for all species
  EXPECT_NEAR(e.eta_r[1][3], 0.2, kEval);
  const EpsdRolling e2 = makeEpsdRolling({0.1, 0.2}, 0.1, {0.2, 0.4}, 0.0);
  EXPECT_NEAR(e2.eta_r[0][1], 0.3, kEval);

  EXPECT_THROW(makeConstantTorqueRolling({}, 0.1), std::invalid_argument);
  EXPECT_THROW(makeConstantTorqueRolling({0.1, 0.1, 0.1, 0.1, 0.1}, 0.1), std::invalid_argument);
  EXPECT_THROW(makeConstantTorqueRolling({-0.1}, 0.1), std::invalid_argument);
  EXPECT_THROW(makeConstantTorqueRolling({0.1}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(makeEpsdRolling({0.1, 0.2}, 0.1, {0.3, 0.3, 0.3}, 0.3), std::invalid_argument);
  EXPECT_THROW(makeEpsdRolling({0.1}, 0.1, {-0.3}, 0.3), std::invalid_argument);
  EXPECT_THROW(makeEpsdRolling({0.1}, 0.1, {0.3}, INFINITY), std::invalid_argument);
}

TEST(RollingLaw, PairTableIsLookedUpBySpecies) {
  const ConstantTorqueRolling a = makeConstantTorqueRolling({0.1, 0.3}, 0.0);
  RollingState s;
  s.n = v3(0, 0, 1);
  s.w_rel = v3(1e3, 0, 0);  // far above the regularisation scale
  s.R_star = real(1e-3);
  s.Fn = real(2);
  s.I_r = real(kJ);
  s.dt = real(1e-7);
  NoHistory h;
  EXPECT_NEAR(a.torque(0, 1, s, h).x, -0.2 * 1e-3 * 2, kEval * 4e-4);
  EXPECT_NEAR(a.torque(1, 2, s, h).x, -0.15 * 1e-3 * 2, kEval * 4e-4);
  const EpsdRolling e = makeEpsdRolling({0.1, 0.3}, 0.0, {0.0}, 0.0);
  EpsdRolling::History he{zero3()};
  s.kn = real(kKn);
  s.dt = real(1);  // one huge step: the spring saturates at M_m
  EXPECT_NEAR(e.torque(1, 0, s, he).x, -0.2 * 1e-3 * 2, kEval * 4e-4);
  NoRolling none;
  NoHistory hn;
  EXPECT_EQ(norm2(none.torque(0, 0, s, hn)), real(0));
}

// ---------------------------------------------------------------------------------------------
// Model A: constant torque

struct StopResult {
  double t, x, decel;
  bool stopped;
  double max_slip;
};

StopResult rollToStop(double mu_r, double v0, double dt) {
  Sphere s;
  s.v = v0;
  s.w = v0 / kR;
  StopResult r{0, 0, 0, false, 0};
  auto law = [&](const RollingState& st) {
    return ConstantTorqueRolling::torqueFor(real(mu_r), st);
  };
  const double t_a = v0 / (5.0 / 7.0 * mu_r * kG);
  double v_1 = -1, t_1 = 0;  // velocity at t_a/4, for the deceleration to 3 t_a/4
  const long n_max = long(4 * t_a / dt);
  for (long k = 1; k <= n_max; ++k) {
    step(s, 0.0, dt, law);
    const double t = double(k) * dt;
    r.max_slip = std::max(r.max_slip, std::abs(s.v - kR * s.w));
    if (v_1 < 0 && t >= 0.25 * t_a) {
      v_1 = s.v;
      t_1 = t;
    }
    if (r.decel == 0 && t >= 0.75 * t_a) r.decel = (v_1 - s.v) / (t - t_1);
    if (!(s.w > 1e-6 * v0 / kR)) {  // stopped: the law removed the last (partial) step's rotation
      r.t = t;
      r.x = s.x;
      r.stopped = true;
      break;
    }
  }
  return r;
}

TEST(RollingLaw, ConstantTorqueStopsAtTheAnalyticDistanceAndTime) {
  const double mu_r = 0.05, v0 = 0.1;
  const double a = 5.0 / 7.0 * mu_r * kG;
  const double t_a = v0 / a, x_a = v0 * v0 / (2 * a);
  const double dt = 1e-5;
  const StopResult r1 = rollToStop(mu_r, v0, dt);
  const StopResult r2 = rollToStop(mu_r, v0, dt / 2);
  ASSERT_TRUE(r1.stopped && r2.stopped);
  std::printf("constant torque: a = (5/7) mu_r g = %.9g m/s^2, measured %.9g\n", a, r1.decel);
  std::printf("  stop time     analytic %.9g s, dt = %g: %.9g (err %.3g), dt/2: %.9g (err %.3g)\n", t_a, dt, r1.t,
              r1.t - t_a, r2.t, r2.t - t_a);
  std::printf("  stop distance analytic %.9g m, dt = %g: %.9g (err %.3g), dt/2: %.9g (err %.3g)\n", x_a, dt, r1.x,
              r1.x - x_a, r2.x, r2.x - x_a);
  // Rolling without slip holds (the constraint force is exact to rounding).
  EXPECT_LT(r1.max_slip, 1e-12 * v0);
  // Deceleration while rolling: exactly (5/7) mu_r g up to the law's rounding.
  EXPECT_NEAR(r1.decel, a, 10 * kEval * a + 1e-9 * a);
  // Stop time: full-torque steps until w < M_m dt/I_r, then one step that removes the rest, so the
  // measured time lies in [t_a, t_a + dt] (a sawtooth in dt, not a smooth first-order error).
  for (const auto& [r, h] : {std::pair{r1, dt}, std::pair{r2, dt / 2}}) {
    EXPECT_GE(r.t - t_a, -kEval * 1e3 * t_a);
    EXPECT_LE(r.t - t_a, h + kEval * 1e3 * t_a);
  }
  // Distance: symplectic Euler lags by v0 dt/2 (sum of the post-kick velocities; derivation: with
  // T = w0/(alpha dt) full steps the sum is x_a - v0 dt/2 + O(alpha R dt^2)); first order, so halving
  // dt halves the error, and it is below 0.1 % here.
  EXPECT_NEAR(r1.x - x_a, -0.5 * v0 * dt, 1e-3 * 0.5 * v0 * dt + kEval * 1e3 * x_a);
  EXPECT_NEAR((r1.x - x_a) / (r2.x - x_a), 2.0, 1e-2);
  EXPECT_LT(std::abs(r1.x - x_a), 1e-3 * x_a);
  EXPECT_LT(std::abs(r1.t - t_a), 1e-3 * t_a);
}

TEST(RollingLaw, ConstantTorqueCreepsOnASlopeBelowItsRollingAngle) {
  // Model A has no memory: it cannot hold a static torque. Regularised (the I_r cap) it creeps at the
  // steady w = T dt / I_r, T = m g R sin(alpha): v = (5/7) g sin(alpha) dt, halving with dt.
  const double mu_r = 0.1, alpha = std::atan(0.5 * mu_r);
  auto law = [&](const RollingState& st) {
    return ConstantTorqueRolling::torqueFor(real(mu_r), st);
  };
  double v_creep[2];
  for (int i = 0; i < 2; ++i) {
    const double dt = i == 0 ? 1e-5 : 5e-6;
    Sphere s;
    for (int k = 0; k < 2000; ++k) step(s, alpha, dt, law);
    v_creep[i] = s.v;
    EXPECT_NEAR(s.v, 5.0 / 7.0 * kG * std::sin(alpha) * dt, 1e3 * kEval * s.v) << "dt " << dt;
  }
  std::printf("constant torque on a slope tan(alpha) = mu_r/2: creep %.4g m/s at dt = 1e-5, %.4g at 5e-6\n",
              v_creep[0], v_creep[1]);
  EXPECT_NEAR(v_creep[0] / v_creep[1], 2.0, 1e-6);

  // Without the inertia (I_r = 0: bare sign) it chatters about w = 0 instead.
  const double dt = 1e-5;
  Sphere s;
  int sign_changes = 0;
  double w_max = 0;
  for (int k = 0; k < 4000; ++k) {
    const double w_old = s.w;
    step(s, alpha, dt, law, /*tell_inertia=*/false);
    if (k >= 2000) {
      sign_changes += (w_old > 0) != (s.w > 0);
      w_max = std::max(w_max, std::abs(s.w));
    }
  }
  const double w_step = mu_r * kR * kMass * kG * std::cos(alpha) * dt / kJ;  // one step of full torque
  std::printf("  bare sign: %d sign changes of w in 2000 steps, |w| <= %.3g rad/s (M_m dt/J = %.3g)\n", sign_changes,
              w_max, w_step);
  EXPECT_GT(sign_changes, 500);
  EXPECT_LE(w_max, 2 * w_step);

  // Above the rolling angle (tan(alpha) = 2 mu_r) it accelerates at (5/7) g (sin - mu_r cos).
  const double alpha2 = std::atan(2 * mu_r);
  Sphere r;
  for (int k = 0; k < 1000; ++k) step(r, alpha2, dt, law);
  const double v1 = r.v;
  for (int k = 0; k < 1000; ++k) step(r, alpha2, dt, law);
  const double a = 5.0 / 7.0 * kG * (std::sin(alpha2) - mu_r * std::cos(alpha2));
  EXPECT_NEAR((r.v - v1) / (1000 * dt), a, 10 * kEval * a + 1e-9 * a);
}

// ---------------------------------------------------------------------------------------------
// Model C: elastic-plastic spring-dashpot

struct EpsdSlope {
  std::vector<double> w_max;  ///< max |w| per window
  double Mk = 0;              ///< final spring torque, y component
  double x_end = 0, x_mid = 0, v_mid = 0, v_end = 0;
  double max_spring_over = 0;  ///< max |M_k| / M_m seen
};

EpsdSlope epsdOnSlope(double mu_r, double eta_r, double alpha, double dt, int windows, int steps_per_window,
                      double v0 = 0) {
  EpsdSlope r;
  EpsdRolling::History h{zero3()};
  Sphere s;
  s.v = v0;
  s.w = v0 / kR;
  const double Mm = mu_r * kR * kMass * kG * std::cos(alpha);
  auto law = [&](const RollingState& st) { return EpsdRolling::torqueFor(real(mu_r), real(eta_r), st, h); };
  for (int win = 0; win < windows; ++win) {
    double wm = 0;
    for (int k = 0; k < steps_per_window; ++k) {
      step(s, alpha, dt, law);
      wm = std::max(wm, std::abs(s.w));
      r.max_spring_over = std::max(r.max_spring_over, double(norm(h.Mk)) / Mm);
    }
    r.w_max.push_back(wm);
    if (win == windows / 2 - 1) {
      r.x_mid = s.x;
      r.v_mid = s.v;
    }
  }
  r.Mk = double(h.Mk.y);
  r.x_end = s.x;
  r.v_end = s.v;
  return r;
}

TEST(RollingLaw, EpsdComesToRestOnASlopeBelowItsRollingAngle) {
  // Rolling frequency sqrt(k_r/J) = 1.27 mu_r sqrt(kn/m) ~ 1.2e4 rad/s (period ~0.5 ms); dt = 1 us.
  const double mu_r = 0.1, eta_r = 0.3, dt = 1e-6;
  const double kr = 2.25 * kKn * mu_r * mu_r * kR * kR;
  for (const double ratio : {0.5, 0.8}) {  // tan(alpha) / mu_r: elastic throughout / first swing mobilised
    const double alpha = std::atan(ratio * mu_r);
    const EpsdSlope r = epsdOnSlope(mu_r, eta_r, alpha, dt, 10, 2000);  // 20 ms
    const double M_static = kMass * kG * kR * std::sin(alpha);
    std::printf("epsd tan(alpha) = %.1f mu_r: max|w| per 2 ms window:", ratio);
    for (double w : r.w_max) std::printf(" %.2e", w);
    std::printf("\n  spring torque %.9g N m, static m g R sin(alpha) = %.9g; max |M_k|/M_m = %.4f; x = %.4g m\n",
                -r.Mk, M_static, r.max_spring_over, r.x_end);
    // Resolution of the incremental spring: below w_res the increment k_r w dt is lost in the rounding
    // of M_k (single precision: ~5e-7 rad/s here; double: ~1e-15), so a creep up to w_res is allowed.
    const double w_res = 2 * std::numeric_limits<real>::epsilon() * M_static / (kr * dt);
    const double T_run = 10 * 2000 * dt;
    // The angular velocity amplitude decays (damped oscillation, no chatter) ...
    for (size_t k = 1; k < r.w_max.size(); ++k)
      if (r.w_max[k - 1] > 10 * w_res) {
        EXPECT_LT(r.w_max[k], r.w_max[k - 1]) << "window " << k;
      }
    EXPECT_LT(r.w_max.back(), std::max(1e-8 * r.w_max.front(), w_res));
    // ... the spring holds the static torque ...
    EXPECT_NEAR(-r.Mk, M_static, kSteady * M_static);
    // ... and the sphere stays where it stopped.
    const double x_s = kR * M_static / kr;  // elastic rest rotation times R
    EXPECT_NEAR(r.x_end, r.x_mid, kSteady * x_s + w_res * kR * T_run / 2);
    EXPECT_LE(r.max_spring_over, 1 + kEval);
    if (ratio == 0.5) {
      // Never mobilised (peak 1.37 x static < M_m): the rest rotation is the elastic M_static / k_r.
      EXPECT_LT(r.max_spring_over, 1.0);
      EXPECT_NEAR(r.x_end, x_s, kSteady * x_s + w_res * kR * T_run);
    } else {
      // The first swing overshoots M_m (undamped peak 2 x static): plastic rolling, then rest anyway.
      EXPECT_NEAR(r.max_spring_over, 1.0, kEval);
      EXPECT_GT(r.x_end, x_s);
    }
  }
}

TEST(RollingLaw, EpsdRollsAndAcceleratesAboveItsRollingAngle) {
  const double mu_r = 0.1, eta_r = 0.3, dt = 1e-6;
  const double alpha = std::atan(1.5 * mu_r);
  const EpsdSlope r = epsdOnSlope(mu_r, eta_r, alpha, dt, 10, 2000);
  const double a = 5.0 / 7.0 * kG * (std::sin(alpha) - mu_r * std::cos(alpha));
  const double a_meas = (r.v_end - r.v_mid) / (5 * 2000 * dt);
  std::printf("epsd tan(alpha) = 1.5 mu_r: acceleration %.9g m/s^2, (5/7) g (sin - mu_r cos) = %.9g\n", a_meas, a);
  // Fully mobilised: constant torque M_m and no damping (with damping the acceleration would fall as w grows).
  EXPECT_NEAR(a_meas, a, 10 * kEval * a + 1e-9 * a);
  EXPECT_NEAR(-r.Mk, mu_r * kR * kMass * kG * std::cos(alpha), kEval * 1e3 * mu_r * kR * kMass * kG);
  for (size_t k = 1; k < r.w_max.size(); ++k) EXPECT_GT(r.w_max[k], r.w_max[k - 1]);
}

TEST(RollingLaw, EpsdStopsOnAPlaneWithoutCreeping) {
  // From v0 on the plane: mobilised, it decelerates at (5/7) mu_r g like model A, then the spring
  // unloads elastically and the damped oscillation dies; the rest position is fixed.
  const double mu_r = 0.05, eta_r = 0.3, v0 = 0.02, dt = 1e-6;
  const double a = 5.0 / 7.0 * mu_r * kG, x_a = v0 * v0 / (2 * a), t_a = v0 / a;
  const int windows = 30, per = int(0.1 * t_a / dt);  // 3 t_a; the middle (1.5 t_a) is after the stop
  const EpsdSlope r = epsdOnSlope(mu_r, eta_r, 0.0, dt, windows, per, v0);
  const double kr = 2.25 * kKn * mu_r * mu_r * kR * kR, Mm = mu_r * kR * kMass * kG;
  std::printf("epsd on a plane from v0 = %g: rest at x = %.9g m, v0^2/(2a) = %.9g; last max|w| %.2e\n", v0, r.x_end,
              x_a, r.w_max.back());
  // Off by the time step (v0 dt, as for model A) and the elastic spring-back R M_m / k_r at most.
  EXPECT_NEAR(r.x_end, x_a, v0 * dt + kR * Mm / kr);
  EXPECT_LT(r.w_max.back(), (kDouble ? 1e-9 : 1e-5) * v0 / kR);
  EXPECT_NEAR(r.x_end, r.x_mid, kSteady * kR * Mm / kr);
  EXPECT_LT(std::abs(r.Mk), kSteady * mu_r * kR * kMass * kG);  // nothing left to balance
}

// ---------------------------------------------------------------------------------------------
// Contract: flip, bounds, degenerate input

RollingState randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), p(0.2, 2);
  Vec3 n = v3(u(rng), u(rng), u(rng));
  n = n / norm(n);
  RollingState s;
  s.n = n;
  s.w_rel = v3(300 * u(rng), 300 * u(rng), 300 * u(rng));
  s.R_star = real(1e-3 * p(rng));
  s.Fn = real(0.1 * p(rng));
  s.kn = real(kKn * p(rng));
  s.I_r = real(kJ * p(rng));
  s.dt = real(1e-6 * p(rng));
  return s;
}

TEST(RollingLaw, FlipGivesTheSameContactSeenFromThePartner) {
  std::mt19937 rng(13);
  const EpsdRolling e = makeEpsdRolling({0.1, 0.4}, 0.2, {0.3, 0.1}, 0.2);
  const ConstantTorqueRolling c = makeConstantTorqueRolling({0.1, 0.4}, 0.2);
  EpsdRolling::History hi{zero3()}, hj{zero3()};
  for (int k = 0; k < 2000; ++k) {
    RollingState s = randomState(rng);
    if (k % 3 == 0) s.dt = real(1e-4);  // large steps: spring mobilised, no damping
    RollingState t = s;                 // the same contact as j sees it
    t.n = -s.n;
    t.w_rel = -s.w_rel;
    const Vec3 Mi = e.torque(0, 1, s, hi);
    const Vec3 Mj = e.torque(1, 0, t, hj);
    const double scale = double(e.mu_r[0][1] * s.R_star * s.Fn);
    EXPECT_NEAR(Mj.x, -Mi.x, 2 * kEval * scale);
    EXPECT_NEAR(Mj.y, -Mi.y, 2 * kEval * scale);
    EXPECT_NEAR(Mj.z, -Mi.z, 2 * kEval * scale);
    EpsdRolling::History f = hi;
    f.flip();
    EXPECT_NEAR(f.Mk.x, hj.Mk.x, 2 * kEval * scale);
    EXPECT_NEAR(f.Mk.y, hj.Mk.y, 2 * kEval * scale);
    EXPECT_NEAR(f.Mk.z, hj.Mk.z, 2 * kEval * scale);
    NoHistory h;
    const Vec3 Ci = c.torque(0, 1, s, h), Cj = c.torque(1, 0, t, h);
    EXPECT_NEAR(Cj.x, -Ci.x, 2 * kEval * scale);
    EXPECT_NEAR(Cj.y, -Ci.y, 2 * kEval * scale);
    EXPECT_NEAR(Cj.z, -Ci.z, 2 * kEval * scale);
    // Rolling torques lie in the contact plane.
    EXPECT_NEAR(double(dot(Mi, s.n)), 0.0, 10 * kEval * scale);
    EXPECT_NEAR(double(dot(Ci, s.n)), 0.0, 10 * kEval * scale);
  }
}

TEST(RollingLaw, TorqueIsBoundedByTheRollingLimit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  EpsdRolling::History h{zero3()};
  RollingState s = randomState(rng);
  int mobilised = 0, elastic = 0;
  for (int k = 0; k < 20000; ++k) {
    // A contact that rolls, turns and changes load: w, n and Fn drift randomly.
    s.w_rel = s.w_rel + v3(20 * u(rng), 20 * u(rng), 20 * u(rng));
    Vec3 n = s.n + v3(0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng));
    s.n = n / norm(n);
    s.Fn = real(std::max(0.0, double(s.Fn) * (1 + 0.05 * u(rng)) + 0.001 * u(rng)));
    s.dt = real(k % 2 ? 1e-6 : 1e-5);
    const real mu = real(0.2), Mm = mu * s.R_star * s.Fn;
    const Vec3 M = EpsdRolling::torqueFor(mu, real(0.5), s, h);
    EXPECT_LE(double(norm(h.Mk)), double(Mm) * (1 + kEval)) << k;
    const bool full = double(norm(h.Mk)) >= double(Mm) * (1 - kEval);
    if (full) {  // full mobilisation: the spring alone, no damping
      ++mobilised;
      EXPECT_NEAR(double(norm(M - h.Mk)), 0.0, kEval * double(Mm));
    } else {
      ++elastic;
    }
    const Vec3 C = ConstantTorqueRolling::torqueFor(mu, s);
    EXPECT_LE(double(norm(C)), double(Mm) * (1 + kEval)) << k;
    EXPECT_LE(double(dot(C, tangential(s.w_rel, s.n))), 0.0);  // opposes rolling
  }
  EXPECT_GT(mobilised, 100);  // both branches were exercised
  EXPECT_GT(elastic, 100);
}

TEST(RollingLaw, SpringTorqueTurnsWithTheContactPlane) {
  // No rolling (w = 0): the stored torque is only rotated onto the new plane, its magnitude kept.
  EpsdRolling::History h{v3(0, 2e-6, 0)};
  RollingState s;
  s.R_star = real(1e-3);
  s.Fn = real(1);
  s.kn = real(kKn);
  s.I_r = real(kJ);
  s.dt = real(1e-6);
  const double th = 0.1;
  s.n = v3(std::sin(th), -std::sin(th), std::cos(th));
  s.n = s.n / norm(s.n);
  const Vec3 M = EpsdRolling::torqueFor(real(0.1), real(0.3), s, h);
  EXPECT_NEAR(double(norm(h.Mk)), 2e-6, kEval * 2e-6);
  EXPECT_NEAR(double(dot(h.Mk, s.n)), 0.0, kEval * 2e-6);
  EXPECT_GT(double(h.Mk.y), 0.0);
  EXPECT_NEAR(double(norm(M - h.Mk)), 0.0, kEval * 2e-6);  // no damping without rolling
}

TEST(RollingLaw, DegenerateInputGivesFiniteOrZeroTorque) {
  RollingState s;
  s.n = v3(0, 0, 1);
  s.R_star = real(1e-3);
  s.Fn = real(1);
  s.kn = real(kKn);
  s.I_r = real(kJ);
  s.dt = real(1e-6);
  auto finite = [](Vec3 v) {
    return std::isfinite(double(v.x)) && std::isfinite(double(v.y)) && std::isfinite(double(v.z));
  };
  // Zero angular velocity: exactly no torque (model A), and only the stored spring (model C).
  for (const real I_r : {real(kJ), real(0)})
    for (const real dt : {real(1e-6), real(0)}) {
      s.I_r = I_r;
      s.dt = dt;
      s.w_rel = zero3();
      const Vec3 C = ConstantTorqueRolling::torqueFor(real(0.1), s);
      EXPECT_TRUE(finite(C));
      EXPECT_EQ(norm2(C), real(0));
      EpsdRolling::History h{zero3()};
      const Vec3 M = EpsdRolling::torqueFor(real(0.1), real(0.3), s, h);
      EXPECT_TRUE(finite(M) && finite(h.Mk));
      EXPECT_EQ(norm2(M), real(0));
      // Pure twist (w along n) is not rolling.
      s.w_rel = v3(0, 0, 50);
      EXPECT_EQ(norm2(ConstantTorqueRolling::torqueFor(real(0.1), s)), real(0));
      EXPECT_EQ(norm2(EpsdRolling::torqueFor(real(0.1), real(0.3), s, h)), real(0));
      // Tiny w, subnormal included: finite, below the limit, against w.
      for (const real tiny : {real(1e-30), std::numeric_limits<real>::denorm_min() * 8}) {
        s.w_rel = {tiny, 0, 0};
        const Vec3 T = ConstantTorqueRolling::torqueFor(real(0.1), s);
        EXPECT_TRUE(finite(T));
        EXPECT_LE(double(T.x), 0.0);
        EXPECT_LE(double(std::abs(T.x)), 0.1 * 1e-3 * (1 + kEval));
        if (I_r == real(0) || dt == real(0)) {  // bare sign: the full limit
          EXPECT_NEAR(double(T.x), -1e-4, kEval * 1e-4);
        }
        EpsdRolling::History ht{{0, 0, tiny}};  // a subnormal spring torque (along n: rotated away)
        const Vec3 Mt = EpsdRolling::torqueFor(real(0.1), real(0.3), s, ht);
        EXPECT_TRUE(finite(Mt) && finite(ht.Mk));
        EXPECT_LE(double(norm(ht.Mk)), 1e-4 * (1 + kEval));
        ht.Mk = {0, tiny, 0};
        EXPECT_TRUE(finite(EpsdRolling::torqueFor(real(0.1), real(0.3), s, ht)) && finite(ht.Mk));
      }
    }
  s.I_r = real(kJ);
  s.dt = real(1e-6);
  // No load or tension: no torque, history cleared.
  for (const real Fn : {real(0), real(-1), real(NAN)}) {
    s.Fn = Fn;
    s.w_rel = v3(10, 0, 0);
    EXPECT_EQ(norm2(ConstantTorqueRolling::torqueFor(real(0.1), s)), real(0));
    EpsdRolling::History h{v3(0, 1e-5, 0)};
    EXPECT_EQ(norm2(EpsdRolling::torqueFor(real(0.1), real(0.3), s, h)), real(0));
    EXPECT_EQ(norm2(h.Mk), real(0));
  }
  // mu_r = 0: no rolling resistance.
  s.Fn = real(1);
  EpsdRolling::History h{zero3()};
  EXPECT_EQ(norm2(EpsdRolling::torqueFor(real(0), real(0.3), s, h)), real(0));
  EXPECT_EQ(norm2(ConstantTorqueRolling::torqueFor(real(0), s)), real(0));
  // Huge rolling step: the spring saturates at M_m, finite.
  s.w_rel = v3(1e30, -1e30, 0);
  const Vec3 M = EpsdRolling::torqueFor(real(0.1), real(0.3), s, h);
  EXPECT_TRUE(finite(M));
  EXPECT_NEAR(double(norm(h.Mk)), 0.1 * 1e-3, kEval * 1e-4);
}

}  // namespace

// The shared helpers of the tangential laws (detail::safeUnit, detail::safeNorm in
// linear_coulomb.hpp) on subnormal vectors: they divided by the largest component through its
// reciprocal, which overflows (NaN). Found while writing the rolling laws; now scaled first.
TEST(RollingLaw, SharedTangentialHelpersHandleSubnormalVectors) {
  const real d = std::numeric_limits<real>::denorm_min();
  for (const Vec3 v : {Vec3{8 * d, 0, 0}, Vec3{3 * d, -4 * d, 0}, Vec3{d, d, d}}) {
    const Vec3 u = detail::safeUnit(v);
    EXPECT_NEAR(double(norm(u)), 1.0, 1e-6);
    EXPECT_GT(double(dot(u, v)), 0.0);
    const real n = detail::safeNorm(v);
    EXPECT_TRUE(std::isfinite(double(n)));
    EXPECT_GT(double(n), 0.0);
    EXPECT_LE(double(n), double(std::abs(v.x) + std::abs(v.y) + std::abs(v.z)));
  }
  EXPECT_LT(double(norm(detail::safeUnit(Vec3{real(3), real(4), real(0)}) - Vec3{real(0.6), real(0.8), real(0)})), 1e-6);
}

}  // namespace t_rolling_law

// Rolling resistance in the engine (issue 13 part 2): the laws of include/dem/laws/rolling.hpp
// (tested alone in test_rolling_law.cpp) as the runtime rolling pass of the force kernels, on a
// Hertz + Mindlin sphere on a plane under gravity, against closed forms of rigid rolling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/laws/hertz.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/rolling.hpp"
#include "dem/rolling_set.hpp"
#include "simulation.hpp"

namespace t_rolling_engine {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::DefaultHostExecutionSpace;
using HM = Model<HertzNormal, MindlinTangential>;

constexpr double kR = 1e-3, kRho = 2500, kE = 5e7, kNu = 0.3, kMu = 0.5, kG = 9.81;

double mass() { return 4.0 / 3.0 * M_PI * kR * kR * kR * kRho; }
/// Static Hertz overlap of the sphere under its weight m g cos(alpha) on the plane y = 0.
double restOverlap(double cos_a) {
  const BodyMaterial b{kE, kNu, kMu, 0};
  const double Es = combine(b, b).E_star;
  return std::pow(mass() * kG * cos_a / (4.0 / 3.0 * Es * std::sqrt(kR)), 2.0 / 3.0);
}

struct Slope {
  InitialState init;
  Domain dom;
  WallSet walls;
  std::vector<PairMaterial> table;
  SimulationParams prm;
};

/// One sphere resting on the floor y = 0 (at its static overlap), rolling along +x without slip
/// at v0; gravity tilted by alpha so that the floor is a slope descending along +x.
Slope onSlope(double alpha, double v0) {
  Slope r;
  const double d0 = restOverlap(std::cos(alpha));
  r.init.x = {0.0, kR - d0, 0.0};
  r.init.v = {v0, 0.0, 0.0};
  r.init.w = {0.0, 0.0, -v0 / kR};  // contact point at rest: v + w x (-R y) = 0
  r.init.radius = {kR};
  r.init.density = {kRho};
  r.init.species = {0};
  for (int k = 0; k < 3; ++k) { r.dom.lo[k] = -0.05; r.dom.hi[k] = 0.05; }
  r.walls.n_planes = 1;
  r.walls.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  const BodyMaterial b{kE, kNu, kMu, 0};
  r.table = {combine(b, b), combine(b, b), combine(b, b), combine(b, b)};
  r.prm.dt = 2e-6;  // ~t_c / 60 for this sphere on this plane
  r.prm.skin = 0.1 * kR;
  r.prm.gravity = {real(kG * std::sin(alpha)), real(-kG * std::cos(alpha)), real(0)};
  return r;
}

RollingSet constantTorque(double mu_r) {
  RollingSet s;
  s.kind = RollingSet::Constant;
  s.constant = makeConstantTorqueRolling({mu_r}, mu_r);
  return s;
}
RollingSet epsd(double mu_r, double eta = 0.3) {
  RollingSet s;
  s.kind = RollingSet::Epsd;
  s.epsd = makeEpsdRolling({mu_r}, mu_r, {eta}, eta);
  return s;
}

struct State { double x, vx, wz; };
template <class Sim>
State state(const Sim& sim) {
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().w);
  return {x(0, 0), double(v(0, 0)), double(w(0, 2))};
}

}  // namespace

// Constant torque on a level floor: rigid rolling decelerates at a = (5/7) mu_r g (I = 2/5 m R^2,
// rolling torque mu_r R m g; derivation in test_rolling_law.cpp), so the sphere stops after
// v0^2 / (2a) in v0 / a. The engine's sphere also has a Hertz contact and a Mindlin spring (the
// tangential compliance lets the contact point creep by ~0.1 um): both well inside 1 %.
TEST(RollingEngine, ConstantTorqueStopsARollingSphereAtTheAnalyticDistanceAndTime) {
  const double mu_r = 0.1, v0 = 0.03, a = 5.0 / 7.0 * mu_r * kG;
  Slope r = onSlope(0.0, v0);
  Simulation<Exec, HM> sim(r.init, r.dom, r.walls, r.table, 1, r.prm, HM{}, CohesionSet{}, constantTorque(mu_r));
  EXPECT_EQ(sim.modelName(), "hertz+mindlin+rolling=constant_torque");
  const double t_stop = v0 / a, d_stop = v0 * v0 / (2 * a);
  double t_at_rest = -1;
  while (sim.time() < 1.5 * t_stop) {
    sim.step();
    const State s = state(sim);
    if (t_at_rest < 0 && s.vx <= 1e-3 * v0) t_at_rest = sim.time();
  }
  const State end = state(sim);
  std::printf("constant torque: stopped after %.6g m (analytic %.6g) at t = %.6g s (analytic %.6g)\n", end.x, d_stop,
              t_at_rest, t_stop);
  EXPECT_NEAR(end.x, d_stop, 0.01 * d_stop);
  EXPECT_NEAR(t_at_rest, t_stop, 0.01 * t_stop);
  EXPECT_LT(std::abs(end.vx), 1e-3 * v0);  // and stays stopped
}

// EPSD on a slope below its rolling angle (tan alpha = mu_r / 2; the spring holds up to
// mu_r R Fn, the friction's torque about the centre is R m g sin alpha): a sphere released at
// rest settles and stays, without the oscillation a constant torque gives at rest; above the
// angle (tan alpha = 1.5 mu_r) the spring is mobilised and the sphere rolls at
// a = (5/7) g (sin alpha - mu_r cos alpha).
TEST(RollingEngine, EpsdHoldsASphereBelowItsRollingAngleAndLetsItRollAbove) {
  const double mu_r = 0.1;
  {
    const double alpha = std::atan(0.5 * mu_r);
    Slope r = onSlope(alpha, 0.0);
    Simulation<Exec, HM> sim(r.init, r.dom, r.walls, r.table, 1, r.prm, HM{}, CohesionSet{}, epsd(mu_r));
    const double T = 0.05;
    double w_late = 0, x_mid = 0;
    while (sim.time() < T) {
      sim.step();
      const State s = state(sim);
      if (sim.time() > 0.5 * T && x_mid == 0) x_mid = s.x;
      if (sim.time() > 0.5 * T) w_late = std::max(w_late, std::abs(s.wz));
    }
    const State end = state(sim);
    std::printf("epsd below the angle: moved %.3g m in the second half, |w| <= %.3g rad/s there, %.3g m in all\n",
                end.x - x_mid, w_late, end.x);
    // At rest: in the second half the sphere moves less than 1 nm and spins below 1e-4 rad/s
    // (free rolling down this slope would reach (5/7) g sin(alpha) T / R = 17 rad/s).
    EXPECT_LT(std::abs(end.x - x_mid), 1e-9);
    EXPECT_LT(w_late, 1e-4);
    EXPECT_LT(std::abs(end.x), 1e-3 * kR);  // held where it was released
  }
  {
    const double alpha = std::atan(1.5 * mu_r);
    Slope r = onSlope(alpha, 0.0);
    Simulation<Exec, HM> sim(r.init, r.dom, r.walls, r.table, 1, r.prm, HM{}, CohesionSet{}, epsd(mu_r));
    // The spring takes ~2 ms to mobilise (k_r = 2.25 kn mu_r^2 R^2, M_m / k_r ~ 6e-4 rad), during
    // which the sphere rolls more freely; the acceleration is measured after that, 10 to 20 ms.
    const double T = 0.02;
    while (sim.time() < 0.5 * T) sim.step();
    const double v1 = state(sim).vx, t1 = sim.time();
    while (sim.time() < T) sim.step();
    const double a_measured = (state(sim).vx - v1) / (sim.time() - t1);
    const double a = 5.0 / 7.0 * kG * (std::sin(alpha) - mu_r * std::cos(alpha));
    std::printf("epsd above the angle: a = %.6g m/s^2 from 10 to 20 ms (rigid rolling %.6g)\n", a_measured, a);
    EXPECT_NEAR(a_measured, a, 0.01 * a);
  }
}

// The EPSD spring lives in the rolling history; a checkpoint carries it, and the run resumes bit
// for bit (a lost spring torque would let the sphere start rolling down the slope).
TEST(RollingEngine, EpsdRollingHistoryRestartsBitwise) {
  const double mu_r = 0.1;
  Slope r = onSlope(std::atan(0.5 * mu_r), 0.01);
  Simulation<Exec, HM> a(r.init, r.dom, r.walls, r.table, 1, r.prm, HM{}, CohesionSet{}, epsd(mu_r));
  a.run(3000);
  Checkpoint c;
  a.save(c);
  ASSERT_EQ(c.bytes.count("history/rolling_pairs"), 1u);
  ASSERT_EQ(c.bytes.count("history/rolling_walls"), 1u);
  Simulation<Exec, HM> b(r.init, r.dom, r.walls, r.table, 1, r.prm, HM{}, CohesionSet{}, epsd(mu_r));
  b.restore(c);
  a.run(2000);
  b.run(2000);
  const State sa = state(a), sb = state(b);
  EXPECT_EQ(sa.x, sb.x);
  EXPECT_EQ(sa.vx, sb.vx);
  EXPECT_EQ(sa.wz, sb.wz);
  // a checkpoint of a run without rolling does not resume one with it
  Simulation<Exec, HM> none(r.init, r.dom, r.walls, r.table, 1, r.prm);
  Checkpoint c0;
  none.save(c0);
  EXPECT_THROW(b.restore(c0), std::runtime_error);
}

}  // namespace t_rolling_engine

// Whole-engine tests on a few particles: free fall, Hertz impact through the full step, oblique
// impact in gross sliding (rigid-body limit), slip-to-roll (5/7 rule), drum wall kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/laws/hertz.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/restitution.hpp"
#include "dem/laws/thornton.hpp"
#include "simulation.hpp"

namespace t_engine {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::DefaultHostExecutionSpace;

constexpr double kR = 1e-3, kRho = 2500, kE = 1e8, kNu = 0.3;

InitialState oneSphere(double x, double y, double vx, double vy, double wz) {
  InitialState s;
  s.x = {x, y, 0.0};
  s.v = {vx, vy, 0.0};
  s.w = {0.0, 0.0, wz};
  s.radius = {kR};
  s.density = {kRho};
  s.species = {0};
  return s;
}

std::vector<PairMaterial> table(double mu, double yield = 0) {
  const BodyMaterial b{kE, kNu, mu, yield};
  return {combine(b, b), combine(b, b), combine(b, b), combine(b, b)};
}

Domain box(double L) {
  Domain d;
  for (int k = 0; k < 3; ++k) { d.lo[k] = -L; d.hi[k] = L; }
  return d;
}

WallSet floorPlane() {
  WallSet w;
  w.n_planes = 1;
  w.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  return w;
}

struct Sample { double x, y, vx, vy, wz; };
template <class Sim>
Sample sample(const Sim& sim) {
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().w);
  return {x(0, 0), x(0, 1), double(v(0, 0)), double(v(0, 1)), double(w(0, 2))};
}

double sphereMass() { return 4.0 / 3.0 * M_PI * kR * kR * kR * kRho; }

TEST(Engine, FreeFallIsExactForVelocityVerlet) {
  // Constant force: velocity Verlet integrates y = y0 + v0 t - g t^2 / 2 exactly (up to rounding).
  SimulationParams prm;
  prm.dt = 1e-4;
  prm.skin = 0.1 * kR;
  prm.gravity = {0, -9.81, 0};
  Simulation<Exec, Model<HertzNormal, MindlinTangential>> sim(oneSphere(0, 0, 0.3, 1.0, 0), box(1.0), WallSet{},
                                                               table(0.3), 1, prm);
  sim.run(1000);
  const double t = sim.time();
  const Sample s = sample(sim);
  // Rounding only: double to 1e-12; float velocities (positions stay double) carry ~6e-8 relative
  // per step, ~6e-5 m/s over these 1000 steps.
  const double tol = sizeof(real) == 8 ? 1e-12 : 5e-5;
  EXPECT_NEAR(s.y, 1.0 * t - 0.5 * 9.81 * t * t, tol);
  EXPECT_NEAR(s.vy, 1.0 - 9.81 * t, tol);
  EXPECT_NEAR(s.x, 0.3 * t, tol);
  EXPECT_GT(sim.rebuilds(), 5);  // it moved many skins: the displacement criterion fired
}

/// Run a sphere-plane impact until the sphere leaves; return the state after.
template <class M>
Sample impact(double vn, double vt, double wz, double mu, double yield, double& duration, double& max_overlap) {
  SimulationParams prm;
  const double mstar = sphereMass();
  const PairMaterial pm = table(mu, yield)[0];
  const double tc = hertzCollisionTime(mstar, kR, pm.E_star, vn);
  prm.dt = tc / 2000;
  prm.skin = 0.2 * kR;
  Simulation<Exec, M> sim(oneSphere(0, kR * (1 + 1e-9), vt, -vn, wz), box(0.1), floorPlane(), table(mu, yield), 1, prm);
  double t_in = -1, t_out = -1;
  max_overlap = 0;
  for (int s = 0; s < 20000 && t_out < 0; ++s) {
    sim.step();
    const Sample a = sample(sim);
    const double ov = kR - a.y;
    if (ov > 0 && t_in < 0) t_in = sim.time();
    if (ov <= 0 && t_in >= 0) t_out = sim.time();
    max_overlap = std::max(max_overlap, ov);
  }
  duration = t_out - t_in;
  return sample(sim);
}

TEST(Engine, HertzImpactThroughTheFullStepMatchesClosedForm) {
  const double v = 0.5;
  double tc, amax;
  const Sample a = impact<Model<HertzNormal, MindlinTangential>>(v, 0, 0, 0.3, 0, tc, amax);
  const double mstar = sphereMass();
  const double Es = table(0.3)[0].E_star;
  // Elastic: e = 1 to within the integration error (dt = t_c/2000, second-order scheme).
  EXPECT_NEAR(a.vy / v, 1.0, 1e-4);
  EXPECT_NEAR(tc / hertzCollisionTime(mstar, kR, Es, v), 1.0, 2e-3);
  EXPECT_NEAR(amax / hertzMaxOverlap(mstar, kR, Es, v), 1.0, 1e-3);
}

TEST(Engine, ObliqueImpactInGrossSlidingMatchesRigidBodyLimit) {
  // Sliding throughout the contact (v_t/v_n = 1.73 > 7/2 mu (1+e) = 0.7): the tangential
  // impulse is mu times the normal one, so dv_t = -mu (1+e) v_n and dw R = 5/2 mu (1+e) v_n.
  const double vn = 0.5, vt = vn * std::tan(60 * M_PI / 180), mu = 0.1;
  double tc, amax;
  const Sample a = impact<Model<HertzNormal, MindlinTangential>>(vn, vt, 0, mu, 0, tc, amax);
  const double e = a.vy / vn;
  EXPECT_NEAR(e, 1.0, 1e-3);
  const double dvt_expected = -mu * (1 + e) * vn;
  // Microslip at the start and end of the contact makes the impulse slightly smaller than mu J_n.
  EXPECT_NEAR((a.vx - vt) / dvt_expected, 1.0, 0.02);
  // The sphere hits the floor below it: friction on the bottom (pointing -x) spins it
  // clockwise, w_z < 0, with |w| R = 5/2 |dv_t|.
  EXPECT_NEAR(-a.wz * kR / (2.5 * mu * (1 + e) * vn), 1.0, 0.02);
}

TEST(Engine, SlidingSphereRollsAtFiveSevenths) {
  // A sphere launched sliding without spin on a frictional floor under gravity ends up rolling
  // with v = 5/7 v0 and w R = -v (rolling to +x on a floor below it is clockwise).
  SimulationParams prm;
  const double mu = 0.3, v0 = 0.1, g = 9.81;
  const double m = sphereMass();
  const PairMaterial pm = table(mu)[0];
  // Start at the static Hertz overlap, so the sphere rests without bouncing.
  const double delta = std::pow(m * g / (4.0 / 3.0 * pm.E_star * std::sqrt(kR)), 2.0 / 3.0);
  prm.dt = 2e-6;
  prm.skin = 0.2 * kR;
  prm.gravity = {0, -real(g), 0};
  Simulation<Exec, Model<HertzNormal, MindlinTangential>> sim(oneSphere(0, kR - delta, v0, 0, 0), box(0.1),
                                                               floorPlane(), table(mu), 1, prm);
  const double t_roll = 2 * v0 / (7 * mu * g);
  sim.run(long(2 * t_roll / prm.dt));
  const Sample a = sample(sim);
  EXPECT_NEAR(a.vx / v0, 5.0 / 7.0, 0.005);
  EXPECT_NEAR(-a.wz * kR / a.vx, 1.0, 0.005);
  EXPECT_NEAR(a.y, kR - delta, 0.05 * delta);  // it stayed on the floor
}

TEST(Engine, SphereInsideTheDrumIsDraggedByTheRotatingWall) {
  // A sphere resting against the drum's bottom under gravity with friction: the wall (turning
  // counter-clockwise) drags it towards +x while it spins up counter-clockwise too.
  SimulationParams prm;
  prm.dt = 2e-6;
  prm.skin = 0.2 * kR;
  prm.gravity = {0, -9.81, 0};
  WallSet w;
  w.has_drum = true;
  const double Rd = 0.02, omega = 2.0;
  w.drum = DrumWall{0, 0, Rd, real(omega)};
  Domain d = box(Rd + 2 * kR);
  Simulation<Exec, Model<HertzNormal, MindlinTangential>> sim(oneSphere(0, -(Rd - kR), 0, 0, 0), d, w, table(0.5), 1, prm);
  sim.run(5000);
  const Sample a = sample(sim);
  EXPECT_GT(a.vx, 0.0);
  EXPECT_GT(a.wz, 0.0);
  EXPECT_LT(std::hypot(a.x, a.y), Rd);  // never through the wall
}

}  // namespace

}  // namespace t_engine

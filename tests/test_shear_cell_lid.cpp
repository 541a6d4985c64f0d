// The shear cell's lid as a rigid body (Simulation with BodyParams): a lid pressed on an elastic
// layer is a mass on a spring. A square monolayer of equal, frictionless Hertz spheres between the
// floor plane and the lid plane (no beads): each sphere is two Hertz sphere-plane contacts in
// series, so the stiffness at a load is known in closed form,
//   F = (4/3) E* sqrt(R) d^{3/2},  k_contact = dF/dd = (3/2) F / d,  k = N / (1/k_top + 1/k_bottom),
// and the lid (M >> the layer's mass) oscillates at omega_0 = sqrt(k / M); with the damper
// F = -gamma M V the amplitude decays as exp(-gamma t / 2) at omega = sqrt(omega_0^2 - gamma^2/4).
// Also: bitwise restart of the lid's state from a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "dem/laws/hertz.hpp"
#include "dem/laws/mindlin.hpp"
#include "kernels/bodies.hpp"
#include "simulation.hpp"

namespace t_shear_cell_lid {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::DefaultHostExecutionSpace;
using M = Model<HertzNormal, MindlinTangential>;

constexpr double kR = 1e-3, kRho = 2500, kE = 1e8, kNu = 0.3, kG = 9.81;
constexpr int kSide = 4;          // 4 x 4 spheres
constexpr double kSpacing = 4 * kR;
constexpr double kLidMass = 0.1;  // kg: ~600 x the layer's mass

struct Layer {
  InitialState init;
  Domain dom;
  WallSet walls;
  SimulationParams prm;
  std::vector<PairMaterial> table;
};

Layer layer() {
  Layer l;
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j) {
      l.init.x.insert(l.init.x.end(), {(i + 0.5) * kSpacing, kR, (j + 0.5) * kSpacing});
      l.init.v.insert(l.init.v.end(), {0.0, 0.0, 0.0});
      l.init.w.insert(l.init.w.end(), {0.0, 0.0, 0.0});
      l.init.radius.push_back(kR);
      l.init.density.push_back(kRho);
      l.init.species.push_back(0);
    }
  const double L = kSide * kSpacing;
  l.dom.lo[0] = 0; l.dom.hi[0] = L; l.dom.periodic[0] = true;
  l.dom.lo[1] = -kR; l.dom.hi[1] = 10 * kR;
  l.dom.lo[2] = 0; l.dom.hi[2] = L; l.dom.periodic[2] = true;
  l.walls.n_planes = 2;
  l.walls.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  l.walls.planes[1] = PlaneWall{{0, 2 * kR, 0}, {0, -1, 0}, {0, 0, 0}};  // touching, no force yet
  const BodyMaterial b{kE, kNu, 0.0, 0.0};  // frictionless: the layer only carries normal load
  l.table.assign(9, combine(b, b));           // species 0, 1 (the lid: no particles), wall
  l.prm.dt = 4e-6;  // 35 steps per period of the spheres' own vibration
  l.prm.skin = 0.1 * kR;
  l.prm.gravity = {0, real(-kG), 0};
  BodyParams& bp = l.prm.bodies;
  bp.motion.n_species = 2;
  bp.motion.role[0] = kFree;
  bp.motion.role[1] = kLidBody;
  bp.fixed_plane = 0;
  bp.lid_plane = 1;
  bp.lid_mass = kLidMass;
  bp.lid_load = kLidMass * kG;
  return l;
}

double sphereMass() { return 4.0 / 3.0 * M_PI * kR * kR * kR * kRho; }

/// Closed-form stiffness of the layer under lid load W [N/m].
double layerStiffness(double W) {
  const double Es = 1.0 / (2 * (1 - kNu * kNu) / kE);
  const int n = kSide * kSide;
  auto kc = [&](double F) {
    const double d = std::pow(3 * F / (4 * Es * std::sqrt(kR)), 2.0 / 3.0);
    return 1.5 * F / d;
  };
  const double top = W / n, bottom = top + sphereMass() * kG;
  return n / (1 / kc(top) + 1 / kc(bottom));
}

/// Run `steps` steps, returning the lid height after each.
template <class Sim>
std::vector<double> heights(Sim& sim, long steps) {
  std::vector<double> h;
  h.reserve(size_t(steps));
  for (long s = 0; s < steps; ++s) {
    sim.step();
    h.push_back(sim.bodyState().lid_height);
  }
  return h;
}

/// The spheres' own vibration between the planes (~0.14 ms) rides on the lid's height; a moving
/// average over 0.2 ms removes it and changes the lid's 7 ms swing by < 0.2 % (uniform in time, so
/// neither the decay rate nor the period moves).
std::vector<double> smooth(const std::vector<double>& h, int half) {
  std::vector<double> out;
  for (size_t k = size_t(half); k + size_t(half) < h.size(); ++k) {
    double s = 0;
    for (size_t q = k - size_t(half); q <= k + size_t(half); ++q) s += h[q];
    out.push_back(s / (2 * half + 1));
  }
  return out;
}

/// One peak per swing of h above `centre`: the largest sample between an upward and the next
/// downward crossing of centre (parabolic refinement through its neighbours), in steps and metres.
struct Peaks { std::vector<double> at, value; };
Peaks peaks(const std::vector<double>& h, double centre) {
  Peaks p;
  size_t k = 1;
  while (k < h.size()) {
    while (k < h.size() && !(h[k - 1] <= centre && h[k] > centre)) ++k;  // upward crossing
    size_t best = k;
    while (k < h.size() && h[k] > centre) {
      if (h[k] > h[best]) best = k;
      ++k;
    }
    if (k >= h.size() || best == 0 || best + 1 >= h.size()) break;
    const double a = h[best - 1], b = h[best], c = h[best + 1], den = a - 2 * b + c;
    const double off = den != 0 ? 0.5 * (a - c) / den : 0.0;
    p.at.push_back(double(best) + off);
    p.value.push_back(b - 0.25 * (a - c) * off - centre);
  }
  return p;
}

/// The lid's height at rest under W: 2 R minus the Hertz deflections of the two contacts.
double restHeight(double W) {
  const double Es = 1.0 / (2 * (1 - kNu * kNu) / kE);
  auto defl = [&](double F) { return std::pow(3 * F / (4 * Es * std::sqrt(kR)), 2.0 / 3.0); };
  const double top = W / (kSide * kSide);
  return 2 * kR - defl(top) - defl(top + sphereMass() * kG);
}

/// Mean body loads over `steps` steps (the spheres' vibration averages out).
template <class Sim>
BodyState meanState(Sim& sim, long steps) {
  BodyState m;
  for (long s = 0; s < steps; ++s) {
    sim.step();
    const BodyState& b = sim.bodyState();
    m.lid_height += b.lid_height / double(steps);
    m.lid_vy += b.lid_vy / double(steps);
    for (int d = 0; d < 3; ++d) {
      m.force_lid[d] += b.force_lid[d] / double(steps);
      m.force_fixed[d] += b.force_fixed[d] / double(steps);
    }
  }
  return m;
}

TEST(ShearCellLid, SettlesWhereTheLayerCarriesItsWeight) {
  Layer l = layer();
  l.prm.bodies.lid_damping = 2 * std::sqrt(layerStiffness(kLidMass * kG) / kLidMass);  // critical
  l.prm.bodies.load_ramp = 0.01;  // slow against the spheres' own vibration (0.14 ms): none is excited
  Simulation<Exec, M> sim(l.init, l.dom, l.walls, l.table, 2, l.prm);
  heights(sim, 7500);
  const BodyState b = meanState(sim, 2500);  // 10 ms: ~70 periods of the spheres' own vibration
  // At rest the particles carry the lid: force on the lid = its weight, on the floor = lid + layer.
  const double layer_weight = kSide * kSide * sphereMass() * kG;
  EXPECT_NEAR(b.force_lid[1], kLidMass * kG, 1e-3 * kLidMass * kG);
  EXPECT_NEAR(-b.force_fixed[1], kLidMass * kG + layer_weight, 1e-3 * kLidMass * kG);
  // and where Hertz puts it: 2 R minus the two deflections
  EXPECT_NEAR(b.lid_height, restHeight(kLidMass * kG), 1e-3 * (2 * kR - restHeight(kLidMass * kG)));
  EXPECT_NEAR(b.lid_vy, 0.0, 1e-6);
}

TEST(ShearCellLid, OscillatesAtTheMassSpringFrequencyAndDampsAsTheDamperSays) {
  Layer l = layer();
  const double W = kLidMass * kG;
  l.prm.bodies.lid_damping = 2 * std::sqrt(layerStiffness(W) / kLidMass);
  l.prm.bodies.load_ramp = 0.01;
  Simulation<Exec, M> sim(l.init, l.dom, l.walls, l.table, 2, l.prm);
  heights(sim, 7500);  // at rest under W (ramp 10 ms, then 20 ms at full load)

  // Undamped: a 4 % step in the load starts an oscillation about the new equilibrium.
  const double W2 = 1.04 * W;
  sim.setLidDamping(0.0);
  sim.setLidLoad(W2);
  const double w0 = std::sqrt(layerStiffness(W2) / kLidMass);
  const long per = long(2 * M_PI / w0 / l.prm.dt);
  const std::vector<double> h = smooth(heights(sim, 12 * per), 25);
  const Peaks p = peaks(h, restHeight(W2));
  ASSERT_GE(p.at.size(), 10u);
  const double period = (p.at.back() - p.at.front()) / double(p.at.size() - 1) * l.prm.dt;
  // The stiffness is that of the mean load of the swing (a 4 % load step: < 0.2 % from Hertz's
  // nonlinearity), the layer's own mass lowers omega by ~m/(6M) = 3e-4: 0.5 % is ample.
  EXPECT_NEAR(period, 2 * M_PI / w0, 5e-3 * 2 * M_PI / w0);
  // No damping anywhere (Hertz, no friction): the amplitude stays.
  EXPECT_NEAR(p.value.back(), p.value.front(), 0.02 * p.value.front());

  // Damped: gamma = 0.1 omega_0, the load back to W.
  const double w1 = std::sqrt(layerStiffness(W) / kLidMass), gamma = 0.1 * w1;
  sim.setLidDamping(gamma);
  sim.setLidLoad(W);
  const std::vector<double> hd = smooth(heights(sim, 10 * per), 25);
  const Peaks d = peaks(hd, restHeight(W));
  std::vector<double> neg(hd.size());
  for (size_t k = 0; k < hd.size(); ++k) neg[k] = -hd[k];
  const Peaks trough = peaks(neg, -restHeight(W));
  ASSERT_GE(d.at.size(), 7u);
  // least-squares slope of ln(peak-to-trough swing) against time: -gamma/2 (the swing does not
  // depend on where the centre of the oscillation is, which Hertz's asymmetry shifts a little)
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (size_t k = 0; k < d.at.size(); ++k) {
    size_t q = 0;
    while (q < trough.at.size() && trough.at[q] < d.at[k]) ++q;  // the trough after peak k
    if (q == trough.at.size()) break;
    const double t = 0.5 * (d.at[k] + trough.at[q]) * l.prm.dt;
    const double v = std::log(d.value[k] + trough.value[q]);
    st += t; sv += v; stt += t * t; stv += t * v;
    ++n;
  }
  ASSERT_GE(n, 7);
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  EXPECT_NEAR(-slope, gamma / 2, 0.03 * gamma / 2);
  const double dperiod = (d.at.back() - d.at.front()) / double(d.at.size() - 1) * l.prm.dt;
  EXPECT_NEAR(dperiod, 2 * M_PI / std::sqrt(w1 * w1 - gamma * gamma / 4), 5e-3 * 2 * M_PI / w1);
}

TEST(ShearCellLid, MovesStreamwiseAtItsSpeedAndRestartsBitwise) {
  Layer l = layer();
  l.prm.bodies.lid_damping = 500;
  l.prm.bodies.lid_speed = 0.05;
  l.prm.bodies.shear_start = 1e-3;
  l.prm.bodies.load_ramp = 2e-3;
  Simulation<Exec, M> a(l.init, l.dom, l.walls, l.table, 2, l.prm);
  a.run(500);
  Checkpoint c;
  a.save(c);
  a.run(1000);
  Simulation<Exec, M> b(l.init, l.dom, l.walls, l.table, 2, l.prm);
  b.restore(c);
  b.run(1000);
  EXPECT_EQ(a.bodyState().lid_height, b.bodyState().lid_height);
  EXPECT_EQ(a.bodyState().lid_vy, b.bodyState().lid_vy);
  EXPECT_EQ(a.bodyState().force_lid[1], b.bodyState().force_lid[1]);
  EXPECT_DOUBLE_EQ(a.bodyState().lid_vx, 0.05);  // shearing after shear_start
  // The ramp: after 4 ms the full load acts.
  EXPECT_DOUBLE_EQ(a.bodyState().lid_load, kLidMass * kG);
}

TEST(ShearCellLid, BodyLoadsAreEachColumnSummedInIdOrder) {
  // kernels/bodies.hpp bodyLoads against the plain sum it promises: for each column, the rows of
  // the particles taken in id order (storage order shuffled), from +0, one addition at a time.
  // Values of mixed signs and magnitudes, so that any other order rounds differently.
  using Exec = Kokkos::Serial;
  const index_t n = 257;
  Particles<Exec::memory_space> p(n);
  const int n_walls = 4, fixed_plane = 0, lid_plane = 1, extra[2] = {2, 3};
  Kokkos::View<real**, Exec::memory_space> wl("wl", n, wall_load_columns * n_walls);
  unsigned long long state = 12345;
  const auto next = [&] {  // a fixed pseudo-random sequence in (-1, 1) x 10^(-3..3)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double u = double(state >> 11) / 9007199254740992.0;
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (2 * u - 1) * std::pow(10.0, double(int(state >> 61)) - 3);
  };
  for (index_t i = 0; i < n; ++i) {
    p.gid(i) = dem::gid_t((i * 101) % n);  // 101 and 257 coprime: a permutation
    p.species(i) = int(i % 3);        // 0 free, 1 fixed body, 2 lid
    p.mass(i) = real(1e-3 * (1 + i % 5));
    for (int d = 0; d < 3; ++d) p.f(i, d) = real(next());
    for (int c = 0; c < wall_load_columns * n_walls; ++c) wl(i, c) = real(next());
  }
  BodyMotion b;
  b.n_species = 3;
  b.role[0] = kFree;
  b.role[1] = kFixedBody;
  b.role[2] = kLidBody;
  const Vec3 g{real(0), real(-9.81), real(0)};
  Kokkos::View<double**, Exec::memory_space> scratch;
  Kokkos::View<double*, Exec::memory_space> out;
  bodyLoads<Exec>(p, b, wl, fixed_plane, lid_plane, extra, 2, g, scratch, out);
  ASSERT_EQ(int(out.extent(0)), body_load_extra + 6);
  // The rows, by id.
  std::vector<std::vector<double>> rows(size_t(n), std::vector<double>(size_t(body_load_extra + 6), 0.0));
  for (index_t i = 0; i < n; ++i) {
    std::vector<double>& r = rows[size_t(p.gid(i))];
    const int role = b.roleOf(p.species(i));
    if (role != kFree) {
      const int c = role == kLidBody ? body_load_lid : body_load_fixed;
      r[size_t(c + 0)] += double(p.f(i, 0) - p.mass(i) * g.x);
      r[size_t(c + 1)] += double(p.f(i, 1) - p.mass(i) * g.y);
      r[size_t(c + 2)] += double(p.f(i, 2) - p.mass(i) * g.z);
    }
    const int walls[4] = {fixed_plane, lid_plane, extra[0], extra[1]};
    const int cols[4] = {body_load_fixed, body_load_lid, body_load_extra, body_load_extra + 3};
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d) r[size_t(cols[k] + d)] += double(wl(i, wall_load_columns * walls[k] + d));
  }
  for (int c = 0; c < body_load_extra + 6; ++c) {
    double s = 0;
    for (index_t gi = 0; gi < n; ++gi) s += rows[size_t(gi)][size_t(c)];
    EXPECT_EQ(0, std::memcmp(&s, &out(c), sizeof(double))) << "column " << c << ": " << s << " vs " << out(c);
  }
}

}  // namespace

}  // namespace t_shear_cell_lid

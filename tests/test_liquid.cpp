// Conserved liquid (capillary.liquid = "conserved", docs/liquid.md): the bridge law at a volume
// against direct Laplace-Young solutions; the exchange rules (half of V_0 from each partner, a
// film shared among its new bridges, nothing from an empty film, the volume back on rupture);
// the total conserved to rounding over a wet granular gas; bitwise the same on Serial and the
// default backend and across a checkpoint restart; the scene keys and the snapshot's /liquid.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "cohesion/bridge_table.hpp"
#include "cohesion/laplace_young.hpp"
#include "model_factory.hpp"
#include "output/snapshot_writer.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"
#include "test_util.hpp"

namespace t_liquid {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using namespace dem::cohesion;
using Dry = Model<ThorntonNormal, MindlinTangential>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 1e-3;
constexpr bool kDouble = sizeof(real) == 8;
// films and bridge volumes are `real`: rounding of a few operations, and of ~1000 exchanges' sums
constexpr double kTol = kDouble ? 1e-14 : 1e-6;
constexpr double kSumTol = kDouble ? 1e-13 : 1e-4;
const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";

CapillaryParams lawParams(int levels, bool wall_wet = true) {
  CapillaryParams p;
  p.radius = {kR, 0.5 * kR};
  p.theta = {20 * kPi / 180, 40 * kPi / 180};
  p.wet = {1, 1};
  p.gamma = 0.072;
  p.volume_fraction = 1e-3;
  p.wall_theta = 0;
  p.wall_wet = wall_wet;
  p.volume_levels = levels;
  p.min_bridge_fraction = 0.01;
  return p;
}

ContactState state(double overlap, double Ri, double Rj) {
  ContactState c;
  c.overlap = real(overlap);
  c.R_star = real(Rj > 0 ? Ri * Rj / (Ri + Rj) : Ri);
  c.m_star = real(1e-6);
  c.n = {0, 0, 1};
  c.dt = real(1e-6);
  return c;
}

double v0(double Ri, double Rj) { return 1e-3 * 4.0 / 3.0 * kPi * std::pow(std::max(Ri, Rj), 3); }

// At phi = 1 the conserved law reads the fixed-volume table through the same operations: every
// force and every rupture decision is the same, bit for bit.
TEST(LiquidLaw, FullVolumeBridgeIsTheFixedLawBitForBit) {
  const CapillaryBridge fixed = buildCapillaryBridge(lawParams(0));
  const CapillaryBridge cons = buildCapillaryBridge(lawParams(8));
  ASSERT_TRUE(cons.conserved());
  ASSERT_FALSE(fixed.conserved());
  struct P { int si, sj; double Ri, Rj; };
  for (const P& p : {P{0, 0, kR, kR}, P{0, 1, kR, 0.5 * kR}, P{1, 2, 0.5 * kR, 0.0}}) {
    const double sc = fixed.range(p.si, p.sj, real(p.Ri), real(p.Rj));
    ASSERT_GT(sc, 0);
    EXPECT_EQ(sc, cons.range(p.si, p.sj, real(p.Ri), real(p.Rj)));
    for (double g : {-1e-6, 0.0, 0.1, 0.5, 0.9, 0.999999, 1.0, 1.2}) {
      CapillaryBridge::History hf{1, 0}, hc{1, real(v0(p.Ri, p.Rj))};
      const ContactState c = state(-g * sc, p.Ri, p.Rj);
      const ContactForce a = fixed.force(p.si, p.sj, real(p.Ri), real(p.Rj), c, hf);
      const ContactForce b = cons.force(p.si, p.sj, real(p.Ri), real(p.Rj), c, hc);
      EXPECT_EQ(a.Fn, b.Fn) << g;
      EXPECT_EQ(hf.formed == 0, hc.formed == CapillaryBridge::kRuptured) << g;
      if (g < 1) {
        EXPECT_EQ(hc.formed, 1) << g;
      }
    }
  }
}

// Between the tabulated volumes the law blends two tables at the same sigma = S/S_c(phi), linearly
// in ln(phi): a second-order error in the level spacing. Against a direct Laplace-Young solve at
// five volumes between the levels, five gaps each (up to 0.95 S_c, where F changes fastest with
// V), measured over two decades of phi: 12 levels 7.0e-3 of the force, 2.1e-3 of S_c; 24 levels
// (the default) below 2e-3 and 6e-4. The bounds: 1.5x the measured error at 24 levels, and at
// least a 3x gain per doubling (second order gives 4x). capillary.volume_levels is the knob.
struct BlendError {
  double force = 0, sc = 0;
};
BlendError blendError(int levels) {
  const CapillaryBridge L = buildCapillaryBridge(lawParams(levels, /*wall_wet=*/false));
  BlendError e;
  for (double phi : {0.013, 0.05, 0.21, 0.6, 0.83}) {
    BridgeParams bp;
    bp.R1 = kR;
    bp.R2 = 0.5 * kR;
    bp.V = phi * v0(kR, 0.5 * kR);
    bp.theta = 40 * kPi / 180;  // the pair's larger angle (rule Max)
    bp.gamma = 0.072;
    LaplaceYoungSolver s(bp);
    const double sc = s.ruptureDistance();
    for (double g : {0.0, 0.2, 0.5, 0.8, 0.95}) {
      CapillaryBridge::History h{1, real(bp.V)};
      const ContactForce f = L.force(0, 1, real(kR), real(0.5 * kR), state(-g * sc, kR, 0.5 * kR), h);
      EXPECT_EQ(h.formed, 1) << phi << " " << g;
      e.force = std::max(e.force, std::fabs(-f.Fn / s.solve(g * sc).F - 1));
    }
    double lo = 0.5 * sc, hi = 1.5 * sc;  // the law's S_c(phi): the last gap it still bridges
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (lo + hi);
      CapillaryBridge::History h{1, real(bp.V)};
      L.force(0, 1, real(kR), real(0.5 * kR), state(-m, kR, 0.5 * kR), h);
      (h.formed == 1 ? lo : hi) = m;
    }
    e.sc = std::max(e.sc, std::fabs(lo / sc - 1));
  }
  return e;
}

TEST(LiquidLaw, BridgeBetweenVolumeLevelsMatchesLaplaceYoung) {
  const BlendError e12 = blendError(12), e24 = blendError(24);
  std::printf("[liquid] worst errors: 12 levels force %.2e S_c %.2e; 24 levels force %.2e S_c %.2e\n", e12.force,
              e12.sc, e24.force, e24.sc);
  EXPECT_LT(e24.force, 3e-3);
  EXPECT_LT(e24.sc, 1e-3);
  if (kDouble) {
    EXPECT_GT(e12.force / e24.force, 3.0);
    EXPECT_GT(e12.sc / e24.sc, 3.0);
  }
}

// The events the law reports: a touching pair without a bridge is pending (no force), a bridge
// past S_c(phi) ruptures and keeps its volume for the films, a dry pair never waits for liquid.
TEST(LiquidLaw, PendingAndRupturedStates) {
  const CapillaryParams pp = lawParams(6);
  CapillaryParams p = pp;
  p.wet = {1, 0};
  const CapillaryBridge L = buildCapillaryBridge(p);
  CapillaryBridge::History h{0, 0};
  EXPECT_EQ(L.force(0, 0, kR, kR, state(1e-7, kR, kR), h).Fn, 0);
  EXPECT_EQ(h.formed, CapillaryBridge::kPending);
  EXPECT_EQ(L.force(0, 0, kR, kR, state(-1e-7, kR, kR), h).Fn, 0);  // left contact before any liquid came
  EXPECT_EQ(h.formed, 0);
  CapillaryBridge::History d{0, 0};
  EXPECT_EQ(L.force(0, 1, kR, 0.5 * kR, state(1e-7, kR, 0.5 * kR), d).Fn, 0);
  EXPECT_EQ(d.formed, 0);  // species 1 is dry
  const real vol = real(0.1 * v0(kR, kR));
  CapillaryBridge::History b{1, vol};
  const double sc_full = L.range(0, 0, kR, kR);
  EXPECT_LT(L.force(0, 0, kR, kR, state(-0.3 * sc_full, kR, kR), b).Fn, 0);  // phi = 0.1: S_c ~ 0.46 S_c(1)
  EXPECT_EQ(L.force(0, 0, kR, kR, state(-0.8 * sc_full, kR, kR), b).Fn, 0);
  EXPECT_EQ(b.formed, CapillaryBridge::kRuptured);
  EXPECT_EQ(b.volume, vol);
}

// ---------------------------------------------------------------- the exchange in the engine

struct Bed {
  Scene scene;
  InitialState init;
  Domain dom;
  SimulationParams prm;
};

/// Spheres of species 0 (R = 1 mm, wet) at the given x, at rest, no gravity; films in units of V_0.
Bed pairs(const std::vector<double>& xs, const std::vector<double>& films_v0) {
  Bed b;
  // coarse tables: these tests are about the exchange, not the force (4 levels, 32 points)
  b.scene = loadScene(kScenes + "tumbler_wet.toml", {"capillary.liquid=\"conserved\"", "species.0.radius=1e-3",
                                                     "capillary.volume_levels=4", "capillary.table_points=32"});
  const double R = 1e-3;
  for (size_t k = 0; k < xs.size(); ++k) {
    b.init.x.insert(b.init.x.end(), {xs[k], 0.0, 0.0});
    b.init.radius.push_back(R);
    b.init.density.push_back(2500);
    b.init.species.push_back(0);
    b.init.liquid.push_back(films_v0[k] * v0(R, R));
  }
  b.init.v.assign(3 * xs.size(), 0.0);
  b.init.w.assign(3 * xs.size(), 0.0);
  for (int k = 0; k < 3; ++k) { b.dom.lo[k] = -0.02; b.dom.hi[k] = 0.02; }
  b.prm = setupScene(b.scene).params;
  b.prm.gravity = {0, 0, 0};
  return b;
}

template <class Exec = Kokkos::Serial>
Simulation<Exec, Dry> simOf(const Bed& b, const WallSet& walls = WallSet{}) {
  return Simulation<Exec, Dry>(b.init, b.dom, walls, materialTable(b.scene), int(b.scene.species.size()), b.prm,
                               buildModel<Dry>(b.scene), buildCohesion(b.scene), buildRolling(b.scene));
}

std::vector<double> films(const Simulation<Kokkos::Serial, Dry>& s) {
  Checkpoint c;
  s.save(c);
  const auto& f = c.f64["liquid/film"];
  const auto& id = c.i64["particles/id"];
  std::vector<double> out(f.size());
  for (size_t i = 0; i < f.size(); ++i) out[size_t(id[i])] = f[i];
  return out;
}

void setVelocity(Simulation<Kokkos::Serial, Dry>& s, int gid, double vx) {
  auto& p = s.particles();
  auto g = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  for (index_t i = 0; i < p.n; ++i)
    if (int(g(i)) == gid) v(i, 0) = real(vx);
  Kokkos::deep_copy(p.v, v);
}

// Two touching spheres with enough film: the bridge takes V_0/2 from each; pulled apart past
// S_c it ruptures and gives V_0/2 back to each. Nothing is lost or created at any step.
TEST(LiquidExchange, BridgeTakesHalfFromEachFilmAndGivesItBackOnRupture) {
  const double V0 = v0(kR, kR);
  Bed b = pairs({0.0, 2e-3 - 1e-8}, {2.0, 3.0});
  auto sim = simOf(b);
  LiquidTotals t = sim.liquidTotals();
  EXPECT_EQ(t.n_pair_bridges, 1);
  EXPECT_NEAR(t.pair_bridges / V0, 1.0, kTol);
  std::vector<double> f = films(sim);
  EXPECT_NEAR(f[0] / V0, 1.5, kTol);
  EXPECT_NEAR(f[1] / V0, 2.5, kTol);
  setVelocity(sim, 0, -0.2);  // fast enough to break free (slower, the bridge captures the pair)
  setVelocity(sim, 1, 0.2);
  long steps = 0;
  while (sim.liquidTotals().n_pair_bridges == 1 && steps < 200000) {
    sim.run(10);
    steps += 10;
    ASSERT_NEAR(sim.liquidTotals().total() / (5 * V0), 1.0, kTol);
  }
  t = sim.liquidTotals();
  EXPECT_EQ(t.n_pair_bridges, 0) << "the bridge never ruptured";
  f = films(sim);
  EXPECT_NEAR(f[0] / V0, 2.0, kTol);
  EXPECT_NEAR(f[1] / V0, 3.0, kTol);
}

// A film too small for all its new bridges is shared equally; a particle with no film forms no
// bridge; a bridge smaller than phi_min V_0 does not form.
TEST(LiquidExchange, ScarceFilmIsSharedAndAnEmptyFilmFormsNoBridge) {
  const double V0 = v0(kR, kR);
  const double d = 2e-3 - 1e-8;
  {  // the middle sphere has 0.4 V_0 for two bridges: each gets 0.2 V_0 + V_0/2 from its rich partner
    auto sim = simOf(pairs({-d, 0.0, d}, {5.0, 0.4, 5.0}));
    const LiquidTotals t = sim.liquidTotals();
    EXPECT_EQ(t.n_pair_bridges, 2);
    EXPECT_NEAR(t.pair_bridges / V0, 2 * 0.7, kTol);
    const auto f = films(sim);
    EXPECT_NEAR(f[1] / V0, 0.0, kTol);
    EXPECT_NEAR(f[0] / V0, 4.5, kTol);
    EXPECT_NEAR(t.total() / V0, 10.4, kTol);
  }
  {  // one dry film: no bridge, films untouched, and no attraction: the pair comes apart freely
    auto sim = simOf(pairs({0.0, d}, {5.0, 0.0}));
    EXPECT_EQ(sim.liquidTotals().n_pair_bridges, 0);
    sim.run(20);
    EXPECT_EQ(sim.liquidTotals().n_pair_bridges, 0);
    EXPECT_EQ(films(sim)[0], double(real(5.0 * V0)));
  }
  {  // offers of 0.003 V_0 each: below phi_min = 0.01, the liquid stays on the films
    auto sim = simOf(pairs({0.0, d}, {0.003, 0.003}));
    EXPECT_EQ(sim.liquidTotals().n_pair_bridges, 0);
    EXPECT_EQ(films(sim)[1], double(real(0.003 * V0)));
  }
}

// A wet sphere resting on the floor: the wall bridge takes V_0 from the sphere alone (the wall
// carries no film) and gives all of it back when the sphere is lifted off.
TEST(LiquidExchange, WallBridgeTakesAndReturnsTheParticlesLiquid) {
  const double V0 = v0(kR, 0);
  Bed b = pairs({0.0}, {3.0});
  b.init.x[1] = -0.01 + kR - 1e-8;  // on the floor y = -0.01
  WallSet walls;
  walls.n_planes = 1;
  walls.planes[0] = PlaneWall{{0, -0.01, 0}, {0, 1, 0}, {0, 0, 0}};
  auto sim = simOf(b, walls);
  LiquidTotals t = sim.liquidTotals();
  EXPECT_EQ(t.n_wall_bridges, 1);
  EXPECT_NEAR(t.wall_bridges / V0, 1.0, kTol);
  EXPECT_NEAR(films(sim)[0] / V0, 2.0, kTol);
  auto& p = sim.particles();
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  v(0, 1) = real(0.3);  // fast enough to break free
  Kokkos::deep_copy(p.v, v);
  sim.run(5000);
  t = sim.liquidTotals();
  EXPECT_EQ(t.n_wall_bridges, 0);
  EXPECT_NEAR(films(sim)[0] / V0, 3.0, kTol);
}

// A wet granular gas: 512 spheres at random velocities (up to 0.5 m/s a component) in a periodic
// box, no gravity: bridges form and rupture by the thousand. The total liquid stays what the
// films held at the start, to rounding (sums of ~500 films and bridges: ~1e-14 relative).
Bed gas() {
  std::vector<double> xs;
  Bed b = pairs({}, {});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const int m = 8;
  const double a = 2.6e-3;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        b.init.x.insert(b.init.x.end(), {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
        b.init.v.insert(b.init.v.end(), {u(rng), u(rng), u(rng)});
        b.init.w.insert(b.init.w.end(), {0.0, 0.0, 0.0});
        b.init.radius.push_back(1e-3);
        b.init.density.push_back(2500);
        b.init.species.push_back(0);
        b.init.liquid.push_back(3e-3 * 4.0 / 3.0 * kPi * 1e-9);
      }
  for (int k = 0; k < 3; ++k) {
    b.dom.lo[k] = 0;
    b.dom.hi[k] = m * a;
    b.dom.periodic[k] = true;
  }
  return b;
}

TEST(LiquidExchange, WetGasConservesLiquidAndMatchesAcrossBackendsAndRestarts) {
  const Bed g = gas();
  double initial = 0;
  for (double v : g.init.liquid) initial += v;
  auto a = simOf(g);
  long max_bridges = 0, refilled = 0;  // refilled: a film that grew, which only a rupture does
  std::vector<double> prev = films(a);
  for (int k = 0; k < 10; ++k) {
    a.run(100);
    const LiquidTotals t = a.liquidTotals();
    EXPECT_NEAR(t.total() / initial, 1.0, kSumTol) << "after " << a.stepCount() << " steps";
    max_bridges = std::max(max_bridges, t.n_pair_bridges);
    const std::vector<double> now = films(a);
    for (size_t i = 0; i < now.size(); ++i) refilled += now[i] > prev[i];
    prev = now;
  }
  std::printf("[liquid] wet gas: %ld pair bridges at most, %ld films refilled by ruptures, relative change %.2e\n",
              max_bridges, refilled, a.liquidTotals().total() / initial - 1);
  EXPECT_GT(max_bridges, 50);
  EXPECT_GT(refilled, 100) << "hardly any bridge ruptured: the test exercises little but formation";
  auto saved = [](const auto& sim) {
    Checkpoint c;
    sim.save(c);
    return c;
  };
  // the default backend (OpenMP in the OpenMP build) gives the same films bit for bit
  auto b = simOf<Kokkos::DefaultExecutionSpace>(g);
  b.run(1000);
  Checkpoint ca = saved(a), cb = saved(b);
  EXPECT_EQ(ca.f64["liquid/film"], cb.f64["liquid/film"]);
  EXPECT_EQ(ca.bytes["history/cohesion_pairs"], cb.bytes["history/cohesion_pairs"]);
  // a restart from the checkpoint continues bit for bit
  a.run(300);
  auto r = simOf(g);
  r.restore(ca);
  r.run(300);
  Checkpoint c1 = saved(a), c2 = saved(r);
  EXPECT_EQ(c1.f64["liquid/film"], c2.f64["liquid/film"]);
  EXPECT_EQ(c1.f64["particles/x"], c2.f64["particles/x"]);
  // the fixed-volume model does not resume a conserved-liquid checkpoint (nor the other way round)
  EXPECT_NE(a.modelName().find("+liquid=conserved"), std::string::npos) << a.modelName();
  Bed fixed = g;
  fixed.scene.cohesion.liquid_conserved = false;
  fixed.init.liquid.clear();
  auto f = simOf(fixed);
  const std::string e = dem::test::errorOf<std::runtime_error>([&] { f.restore(c1); });
  EXPECT_NE(e.find("liquid=conserved"), std::string::npos) << e;
}

TEST(LiquidScene, KeysAndRefusals) {
  const Scene s = loadScene(kScenes + "tumbler_wet.toml", {"capillary.liquid=\"conserved\"",
                                                           "capillary.film_volume_fraction=0.01"});
  EXPECT_TRUE(s.cohesion.liquid_conserved);
  EXPECT_EQ(s.cohesion.film_volume_fraction, 0.01);
  EXPECT_FALSE(loadScene(kScenes + "tumbler_wet.toml").cohesion.liquid_conserved);
  using dem::test::errorOf;
  EXPECT_NE(errorOf([&] { loadScene(kScenes + "tumbler_wet.toml", {"capillary.liquid=\"moving\""}); }).find("\"conserved\""),
            std::string::npos);
  const std::string e = errorOf([&] { loadScene(kScenes + "tumbler_wet.toml", {"capillary.volume_levels=8"}); });
  EXPECT_NE(e.find("capillary.liquid = \"conserved\""), std::string::npos) << e;
  EXPECT_NE(errorOf([&] {
              loadScene(kScenes + "tumbler_wet.toml", {"capillary.liquid=\"conserved\"", "capillary.volume_levels=1"});
            }).find("volume_levels"),
            std::string::npos);
  // the films: wet species only, film_volume_fraction x the particle's volume
  const Scene d = loadScene(kScenes + "tumbler_wet.toml", {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35",
                                                           "capillary.liquid=\"conserved\"", "species.1.wet=false"});
  const SceneSetup su = setupScene(d);
  for (size_t i = 0; i < su.init.radius.size(); ++i) {
    const double want = su.init.species[i] == 0 ? 3e-3 * 4.0 / 3.0 * kPi * std::pow(su.init.radius[i], 3) : 0.0;
    ASSERT_NEAR(su.init.liquid[i], want, 1e-12 * want) << i;
  }
}

// The snapshot carries each particle's film as /liquid (and the XDMF lists it for ParaView).
TEST(LiquidScene, SnapshotCarriesTheFilms) {
  const std::string dir = ::testing::TempDir() + "/dem_liquid_snapshot";
  std::filesystem::remove_all(dir);
  SnapshotWriter w(dir, "kind = \"box\"", true);
  const double x[6] = {0, 0, 0, 1, 0, 0};
  const real v[6] = {0, 0, 0, 0, 0, 0}, r[2] = {real(1e-3), real(1e-3)}, film[2] = {real(1.5e-12), real(0)};
  const int sp[2] = {0, 0};
  const std::int64_t id[2] = {0, 1};
  SnapshotData<real> s;
  s.n = 2;
  s.x = x; s.v = v; s.w = v; s.radius = r; s.species = sp; s.id = id; s.liquid = film;
  w.write(s);
  const hid_t f = H5Fopen((dir + "/snapshots/snap_000000.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "liquid", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  double got[2] = {0, 0};
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, got);
  H5Dclose(d);
  H5Fclose(f);
  EXPECT_EQ(got[0], double(film[0]));
  EXPECT_EQ(got[1], 0.0);
  std::ifstream xd(dir + "/particles.xdmf");
  const std::string text((std::istreambuf_iterator<char>(xd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Attribute Name=\"liquid\""), std::string::npos);
}

}  // namespace
}  // namespace t_liquid

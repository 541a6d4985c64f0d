// The capillary bridge's branch-free form in the vectorised pair pass (kernels/effects.hpp,
// capillaryChunkFast; CapillaryBridge::fastBegin / fastEnd): when the bridge is the one named
// effect, with the fixed volume, the pair pass (PairPath::Auto) must give the per-slot reference
// (PairPath::Reference, pairSlotEffects) bit for bit: every slot force, torque and history word,
// signed zeros included. Held on a wet, shaken, polydisperse bed whose listed slots are in every
// state the law distinguishes, and on slots built by hand where the branch-free image gives up.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "cohesion/bridge_table.hpp"
#include "simulation.hpp"

namespace t_capillary_fast {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::DefaultHostExecutionSpace;
using Mem = Exec::memory_space;
using TM = Model<ThorntonNormal, MindlinTangential>;
using H = CohesionSet::History;

constexpr double kR = 1e-3;

/// Species 0 (R) and 1 (R/2) wet, species 2 (R) dry; water, fixed volume.
CohesionSet wetSet() {
  cohesion::CapillaryParams p;
  p.radius = {kR, 0.5 * kR, kR};
  p.theta = {0.3, 1.0, 0.2};
  p.wet = {1, 1, 0};
  p.gamma = 0.072;
  CohesionSet s;
  s.enable(cohesion::buildCapillaryBridge(p));
  return s;
}

std::vector<PairMaterial> materials(int ns) {
  BodyMaterial b{5e7, 0.3, 0.5, 0};
  b.yield_stress = 0.2 * combine(b, b).E_star;
  return std::vector<PairMaterial>(size_t((ns + 1) * (ns + 1)), combine(b, b));
}

MaterialTable<Mem> materialTable(const std::vector<PairMaterial>& t, int ns) {
  MaterialTable<Mem> mat;
  mat.n_species = ns;
  mat.pair = Kokkos::View<PairMaterial**, Mem>("m", ns + 1, ns + 1);
  for (int a = 0; a <= ns; ++a)
    for (int b = 0; b <= ns; ++b) mat.pair(a, b) = t[size_t(a * (ns + 1) + b)];
  return mat;
}

/// Both paths of the pair pass from the same state; every output word bitwise the same.
void expectPathsIdentical(const Particles<Mem>& p, const ContactList<Mem>& cl, const Domain& dom,
                          const MaterialTable<Mem>& mat, const HistoryStore<TM::History, Mem>& model_hist,
                          const CohesionSet& cs, const HistoryStore<H, Mem>& coh_hist, real dt) {
  const index_t n = cl.n_slots;
  HistoryStore<TM::History, Mem> hr("hr", n), hf("hf", n);
  HistoryStore<H, Mem> cr("cr", n), cf("cf", n);
  Kokkos::deep_copy(hr.w, Kokkos::subview(model_hist.w, std::make_pair(0, int(n)), Kokkos::ALL()));
  Kokkos::deep_copy(hf.w, hr.w);
  Kokkos::deep_copy(cr.w, Kokkos::subview(coh_hist.w, std::make_pair(0, int(n)), Kokkos::ALL()));
  Kokkos::deep_copy(cf.w, cr.w);
  const EffectPasses<Mem> fr{cs, cr, {}, RollingSet{}, {}, {}}, ff{cs, cf, {}, RollingSet{}, {}, {}};
  ASSERT_TRUE(capillaryAlone(ff));  // the fast form is what PairPath::Auto runs here
  SlotForces<Mem> sr, sf;
  sr.resize(n);
  sf.resize(n);
  pairForces<Exec, TM, PairPath::Reference>(p, cl, dom, mat, TM{}, dt, hr, sr, fr);
  pairForces<Exec, TM, PairPath::Auto>(p, cl, dom, mat, TM{}, dt, hf, sf, ff);
  for (index_t s = 0; s < n; ++s) {
    for (int k = 0; k < 3; ++k) {
      const real a[3] = {sr.f(s, k), sr.ti(s, k), sr.tj(s, k)}, b[3] = {sf.f(s, k), sf.ti(s, k), sf.tj(s, k)};
      ASSERT_EQ(0, std::memcmp(a, b, sizeof a)) << "slot " << s << " component " << k << ": reference f "
                                                << double(a[0]) << ", fast " << double(b[0]);
    }
    for (int k = 0; k < cr.words; ++k)
      ASSERT_EQ(0, std::memcmp(&cr.w(s, k), &cf.w(s, k), sizeof(real))) << "slot " << s << " history word " << k;
    for (int k = 0; k < hr.words; ++k)
      ASSERT_EQ(0, std::memcmp(&hr.w(s, k), &hf.w(s, k), sizeof(real))) << "slot " << s << " model word " << k;
  }
}

TEST(CapillaryFastPath, WetShakenBedMatchesTheReferenceBitForBit) {
  // A loose periodic lattice of the three species, jittered, with fast random motion: after some
  // steps the listed slots are touching, bridged at a gap, ruptured, never bridged within S_c,
  // beyond S_c, and dry.
  const int m = 10, ns = 3;
  const double a = 1.98 * kR, L = m * a;  // neighbours of radius R overlap at the start
  Domain dom;
  for (int k = 0; k < 3; ++k) { dom.lo[k] = 0; dom.hi[k] = L; dom.periodic[k] = true; }
  InitialState init;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int iz = 0; iz < m; ++iz)
    for (int iy = 0; iy < m; ++iy)
      for (int ix = 0; ix < m; ++ix) {
        const int c[3] = {ix, iy, iz};
        const double pick = std::uniform_real_distribution<double>(0, 1)(rng);
        const int sp = pick < 0.45 ? 0 : (pick < 0.9 ? 1 : 2);
        for (int k = 0; k < 3; ++k) {
          init.x.push_back(dom.wrap(k, (c[k] + 0.5 + 0.02 * g(rng)) * a));
          init.v.push_back(0.1 * g(rng));
          init.w.push_back(100.0 * g(rng));
        }
        init.radius.push_back((sp == 1 ? 0.5 : 1.0) * kR * (1 + 0.03 * g(rng)));
        init.density.push_back(2500);
        init.species.push_back(sp);
      }
  const std::vector<PairMaterial> table = materials(ns);
  SimulationParams prm;
  prm.dt = 2e-6;
  prm.skin = 0.2 * kR;
  Simulation<Exec, TM> sim(init, dom, WallSet{}, table, ns, prm, TM{}, wetSet());
  sim.run(200);
  const CohesionSet& cs = sim.cohesion();
  const auto& cl = sim.contacts();
  const auto& p = sim.particles();
  const auto& coh = sim.cohesionHistory().pairs();
  const auto cap = cs.capillary();
  // The states the law distinguishes, each present (1567 slots: 103, 317, 233, 638, 276 when written).
  int touching = 0, bridged_gap = 0, unbridged_in_range = 0, beyond = 0, dry = 0;
  for (index_t s = 0; s < cl.n_slots; ++s) {
    const index_t i = cl.first(s), j = cl.second(s);
    const double xi[3] = {p.x(i, 0), p.x(i, 1), p.x(i, 2)}, xj[3] = {p.x(j, 0), p.x(j, 1), p.x(j, 2)};
    const double gap = double(norm(dom.separation(xi, xj))) - double(p.radius(i) + p.radius(j));
    const double sc = double(cap.range(p.species(i), p.species(j), p.radius(i), p.radius(j)));
    const bool formed = coh.w(s, 0) == real(1);
    if (!(sc > 0)) ++dry;
    else if (gap < 0) ++touching;
    else if (formed && gap < sc) ++bridged_gap;
    else if (gap < sc) ++unbridged_in_range;
    else ++beyond;
  }
  SCOPED_TRACE(testing::Message() << cl.n_slots << " slots: " << touching << " touching, " << bridged_gap
                                  << " bridged at a gap, " << unbridged_in_range << " unbridged within S_c, "
                                  << beyond << " beyond S_c, " << dry << " dry");
  EXPECT_GE(touching, 50);
  EXPECT_GE(bridged_gap, 50);
  EXPECT_GE(unbridged_in_range, 50);
  EXPECT_GE(beyond, 50);
  EXPECT_GE(dry, 50);
  expectPathsIdentical(p, cl, dom, materialTable(table, ns), sim.history(), cs, coh, real(prm.dt));
}

TEST(CapillaryFastPath, FarPeriodicImageFallsBackToTheReference) {
  // Slot 0: a bridged pair two periods plus a gap apart (beyond the branch-free image's one
  // shift), slot 1 the same pair geometry at its minimum image, slot 2 a touching pair.
  Domain dom;
  for (int k = 0; k < 3; ++k) { dom.lo[k] = 0; dom.hi[k] = 0.1; dom.periodic[k] = true; }
  const double gap = 0.05 * kR;
  const double xs[6][3] = {{0.01, 0.05, 0.05}, {0.01 + 0.2 + 2 * kR + gap, 0.05, 0.05},
                           {0.02, 0.02, 0.02}, {0.02 + 2 * kR + gap, 0.02, 0.02},
                           {0.07, 0.07, 0.07}, {0.07, 0.07, 0.07 + 2 * kR - 1e-6}};
  InitialState init;
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k) init.x.push_back(xs[i][k]);
    for (int k = 0; k < 3; ++k) init.v.push_back(0.01 * (k + 1) * (i % 2 ? -1 : 1));
    for (int k = 0; k < 3; ++k) init.w.push_back(0.0);
    init.radius.push_back(kR);
    init.density.push_back(2500);
    init.species.push_back(0);
  }
  Particles<Mem> p;
  fillParticles(p, init);
  ContactList<Mem> cl;
  cl.n_particles = 6;
  cl.n_slots = 3;
  cl.first = Kokkos::View<index_t*, Mem>("first", 3);
  cl.second = Kokkos::View<index_t*, Mem>("second", 3);
  for (int s = 0; s < 3; ++s) { cl.first(s) = 2 * s; cl.second(s) = 2 * s + 1; }
  const CohesionSet cs = wetSet();
  HistoryStore<H, Mem> coh("coh", 3);
  for (int s = 0; s < 3; ++s) coh.w(s, 0) = real(1);  // every pair holds a bridge
  HistoryStore<TM::History, Mem> mh("mh", 3);
  const int ns = 3;
  expectPathsIdentical(p, cl, dom, materialTable(materials(ns), ns), mh, cs, coh, real(1e-6));
  // and the far slot did get its bridge force (through the reference)
  SlotForces<Mem> sf;
  sf.resize(3);
  HistoryStore<H, Mem> c2("c2", 3);
  Kokkos::deep_copy(c2.w, coh.w);
  pairForces<Exec, TM, PairPath::Auto>(p, cl, dom, materialTable(materials(ns), ns), TM{}, real(1e-6), mh, sf,
                                       EffectPasses<Mem>{cs, c2, {}, RollingSet{}, {}, {}});
  EXPECT_GT(double(sf.f(0, 0)), 0.0);  // attraction along +x on the first of the pair
  // the same bridge as at its minimum image (to the rounding of the far image's separation)
  EXPECT_NEAR(double(sf.f(0, 0)), double(sf.f(1, 0)), 1e-6 * double(sf.f(1, 0)));
}

}  // namespace

}  // namespace t_capillary_fast

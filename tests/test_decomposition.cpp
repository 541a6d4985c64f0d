// The decomposition into ranks (issue 16) without MPI: the moves of src/parallel/decomposition.hpp
// on ranks that are threads of this process (ThreadComm below: the Comm interface over shared
// memory), and a Simulation decomposed on one rank, which must be bit for bit the plain run. The
// runs on 1, 2 and 3 MPI processes are tests/mpi/ (ctest mpi.*).
#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "checkpoint_compare.hpp"
#include "io/id_order.hpp"
#include "model_factory.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/pieces.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_decomposition {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using TM = Model<ThorntonNormal, MindlinTangential>;
using dem::test::firstDifference;
using dem::test::saved;
const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";

/// R ranks that are threads: every collective call meets at a barrier, messages go through a
/// shared table. Only for the host-side moves (no Kokkos kernel runs on these threads).
class ThreadWorld {
 public:
  explicit ThreadWorld(int ranks) : R_(ranks), box_(size_t(ranks) * size_t(ranks)), flags_(size_t(ranks)) {}
  void barrier() {
    std::unique_lock<std::mutex> l(m_);
    const long gen = gen_;
    if (++arrived_ == R_) {
      arrived_ = 0;
      ++gen_;
      cv_.notify_all();
    } else {
      cv_.wait(l, [&] { return gen_ != gen; });
    }
  }
  int R_;
  std::vector<Bytes> box_;  // box_[from * R + to]
  std::vector<long long> flags_;
  std::mutex m_;
  std::condition_variable cv_;
  int arrived_ = 0;
  long gen_ = 0;
};

class ThreadComm final : public Comm {
 public:
  ThreadComm(ThreadWorld& w, int rank) : w_(w), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return w_.R_; }
  std::uint32_t anyOf(std::uint32_t f) const override {
    long long o = 0;
    for (long long v : collect((long long)f)) o |= v;
    return std::uint32_t(o);
  }
  long long sum(long long v) const override {
    long long o = 0;
    for (long long x : collect(v)) o += x;
    return o;
  }
  std::vector<Bytes> exchange(const std::vector<Bytes>& send) const override {
    for (int r = 0; r < w_.R_; ++r) w_.box_[size_t(rank_ * w_.R_ + r)] = send[size_t(r)];
    w_.barrier();
    std::vector<Bytes> in(size_t(w_.R_));
    for (int r = 0; r < w_.R_; ++r) in[size_t(r)] = w_.box_[size_t(r * w_.R_ + rank_)];
    w_.barrier();
    return in;
  }
  std::vector<Bytes> allGather(const Bytes& mine) const override {
    return exchange(std::vector<Bytes>(size_t(w_.R_), mine));
  }
  [[noreturn]] void abort(int) const override { std::abort(); }
  std::string describe() const override { return "threads"; }

 private:
  std::vector<long long> collect(long long v) const {
    w_.flags_[size_t(rank_)] = v;
    w_.barrier();
    std::vector<long long> all = w_.flags_;
    w_.barrier();
    return all;
  }
  ThreadWorld& w_;
  int rank_;
};

/// fn(rank, comm) on R threads, one per rank.
template <class Fn>
void onRanks(int R, Fn fn) {
  ThreadWorld world(R);
  std::vector<ThreadComm> comms;
  for (int r = 0; r < R; ++r) comms.emplace_back(world, r);
  std::vector<std::thread> th;
  for (int r = 0; r < R; ++r) th.emplace_back([&, r] { fn(r, comms[size_t(r)]); });
  for (auto& t : th) t.join();
}

/// A dry drum (Thornton plastic history, Mindlin tangential history at pairs and wall) after
/// `steps` steps, and its whole checkpoint.
struct Drum {
  Scene sc = loadScene(kScenes + "tumbler.toml", {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35"});
  SceneSetup su = setupScene(sc);
  Simulation<Kokkos::Serial, TM> sim{su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params,
                                     buildModel<TM>(sc), buildCohesion(sc)};
  explicit Drum(long steps) { sim.run(steps); }
  double halo() const {
    double rmax = 0;
    for (double r : su.init.radius) rmax = std::max(rmax, r);
    return 2 * rmax + su.params.skin;
  }
};

/// (id of first, id of second) -> the bytes of every per-slot history of that slot, for slots
/// selected by `keep(first row, second row)`.
template <class Keep>
std::map<std::pair<std::int64_t, std::int64_t>, std::string> slotHistories(const Checkpoint& c, Keep keep) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::string> out;
  const auto& id = c.i64.at("particles/id");
  const auto& f = c.i64.at("contacts/first");
  const auto& s = c.i64.at("contacts/second");
  for (size_t q = 0; q < f.size(); ++q) {
    if (!keep(f[q], s[q])) continue;
    std::string h;
    for (const auto& [k, v] : c.bytes)
      if (checkpointRows('b', k) == CheckpointRows::Slot) {
        const size_t w = v.size() / f.size();
        h.append(reinterpret_cast<const char*>(v.data()) + q * w, w);
      }
    out[{id[size_t(f[q])], id[size_t(s[q])]}] = h;
  }
  return out;
}

TEST(Decomposition, OnePieceAssemblesToTheCheckpointInIdOrder) {
  Drum d(1500);
  const Checkpoint w = saved(d.sim);
  const size_t n = w.i64.at("particles/id").size(), ns = w.i64.at("contacts/first").size();
  ASSERT_GT(ns, 0u);
  std::vector<std::int64_t> rows(n), slots(ns);
  std::iota(rows.begin(), rows.end(), 0);
  std::iota(slots.begin(), slots.end(), 0);
  const Piece p = unpackPiece(packPiece(extractPiece(w, rows, std::vector<std::uint8_t>(n, 1), slots)));
  std::int64_t owned = -1;
  const Checkpoint a = assemblePieces({p}, w, owned);
  EXPECT_EQ(owned, std::int64_t(n));
  // assemble's lists are the engine's order for storage by id, as inIdOrder builds them
  EXPECT_EQ(firstDifference(inIdOrder(w), a), "");
  Bytes cut = packPiece(p);
  cut.resize(cut.size() / 2);
  EXPECT_THROW(unpackPiece(cut), std::runtime_error);
}

TEST(Decomposition, EveryParticleIsOwnedOnceAndEveryRankHasThePairsOfItsParticles) {
  Drum d(1500);
  const Checkpoint w = saved(d.sim);
  const int R = 3;
  // cut across the flow (x), through the bed: pairs and ghosts on both sides of each cut
  const Slabs sl = Decomposition::cutsFor(w, R, 0, d.su.domain.lo[0], d.su.domain.hi[0], false, false);
  std::vector<Checkpoint> local(R);
  std::vector<std::vector<std::vector<std::int64_t>>> send(R), recv(R);
  std::vector<std::int64_t> owned(R);
  onRanks(R, [&](int r, const Comm& c) {
    Decomposition dd(c, sl, d.halo());
    local[size_t(r)] = dd.fromFull(w);
    owned[size_t(r)] = dd.owned();
    send[size_t(r)] = dd.sendRows();
    recv[size_t(r)] = dd.recvRows();
  });
  const auto& x = w.f64.at("contacts/x_ref");
  const auto& wid = w.i64.at("particles/id");
  std::map<std::int64_t, int> owner;
  for (int r = 0; r < R; ++r) {
    EXPECT_GT(owned[size_t(r)], 0) << "rank " << r;
    const auto& id = local[size_t(r)].i64.at("particles/id");
    for (std::int64_t i = 0; i < std::int64_t(id.size()); ++i) {
      if (i < owned[size_t(r)]) {
        EXPECT_TRUE(owner.emplace(id[size_t(i)], r).second) << "id " << id[size_t(i)] << " owned twice";
      }
      if (i > 0 && i != owned[size_t(r)]) {
        EXPECT_LT(id[size_t(i - 1)], id[size_t(i)]) << "not by id";
      }
    }
  }
  EXPECT_EQ(owner.size(), wid.size());
  // The ghosts are exactly the particles within the halo of the slab; each rank has every pair
  // of its owned particles, with the whole run's history bytes.
  const auto whole = slotHistories(w, [](auto, auto) { return true; });
  for (int r = 0; r < R; ++r) {
    const Checkpoint& c = local[size_t(r)];
    const auto& id = c.i64.at("particles/id");
    std::set<std::int64_t> held(id.begin(), id.end());
    for (size_t i = 0; i < wid.size(); ++i) {
      const double cx = x[3 * i];
      const bool want = sl.owner(cx) == r || sl.distance(cx, r) < d.halo();
      EXPECT_EQ(held.count(wid[i]) == 1, want) << "id " << wid[i] << " on rank " << r;
    }
    const std::int64_t no = owned[size_t(r)];
    const auto mine = slotHistories(c, [&](std::int64_t a, std::int64_t b) { return a < no || b < no; });
    size_t expected = 0;
    for (const auto& [k, h] : whole) {
      if (owner.at(k.first) != r && owner.at(k.second) != r) continue;
      ++expected;
      const auto it = mine.find(k);
      ASSERT_NE(it, mine.end()) << "rank " << r << " lacks the pair " << k.first << "-" << k.second;
      EXPECT_EQ(it->second, h);
    }
    EXPECT_EQ(mine.size(), expected);
    // the per-step refresh: what rank r sends to q is, in order, what q expects from r
    for (int q = 0; q < R; ++q) {
      std::vector<std::int64_t> a, b;
      for (auto i : send[size_t(r)][size_t(q)]) a.push_back(id[size_t(i)]);
      for (auto i : recv[size_t(q)][size_t(r)]) b.push_back(local[size_t(q)].i64.at("particles/id")[size_t(i)]);
      EXPECT_EQ(a, b) << "ghosts " << r << " -> " << q;
    }
  }
}

TEST(Decomposition, MigrationMovesAParticleAcrossSeveralSlabsWithItsHistoryAndAnEmptyRankTakesPart) {
  Drum d(1500);
  const Checkpoint w = saved(d.sim);
  const int R = 4;
  // even cuts along y: the bed lies in the lower half of the drum, so the top slab is empty
  const Slabs sl = Decomposition::cutsFor(w, R, 1, d.su.domain.lo[1], d.su.domain.hi[1], false, true);
  const auto& wid = w.i64.at("particles/id");
  const auto& xr = w.f64.at("contacts/x_ref");
  // the particle to teleport: the lowest one, with its wall history, to the middle of slab 2
  size_t low = 0;
  for (size_t i = 0; i < wid.size(); ++i)
    if (xr[3 * i + 1] < xr[3 * low + 1]) low = i;
  const std::int64_t moved = wid[low];
  ASSERT_EQ(sl.owner(xr[3 * low + 1]), 0);
  const double target = 0.5 * (sl.cut[2] + sl.cut[3]);
  std::vector<Checkpoint> before(R), after(R);
  std::vector<std::int64_t> owned_before(R), owned_after(R);
  onRanks(R, [&](int r, const Comm& c) {
    Decomposition dd(c, sl, d.halo());
    Checkpoint l = dd.fromFull(w);
    owned_before[size_t(r)] = dd.owned();
    // positions as at the next rebuild: the listed ones, one particle teleported
    auto& x = l.f64.at("particles/x");
    x = l.f64.at("contacts/x_ref");
    const auto& id = l.i64.at("particles/id");
    for (std::int64_t i = 0; i < dd.owned(); ++i)
      if (id[size_t(i)] == moved) x[3 * size_t(i) + 1] = target;
    before[size_t(r)] = l;
    after[size_t(r)] = dd.migrate(l);
    owned_after[size_t(r)] = dd.owned();
  });
  EXPECT_EQ(owned_before[3], 0);
  EXPECT_EQ(owned_after[3], 0);
  EXPECT_EQ(after[3].i64.at("particles/id").size(), 0u) << "the empty slab is too far from the bed for ghosts";
  std::set<std::int64_t> all;
  for (int r = 0; r < R; ++r) {
    const auto& id = after[size_t(r)].i64.at("particles/id");
    for (std::int64_t i = 0; i < owned_after[size_t(r)]; ++i) EXPECT_TRUE(all.insert(id[size_t(i)]).second);
  }
  EXPECT_EQ(all.size(), wid.size());
  // the teleported particle: owned by rank 2 now, its velocity and wall history with it
  const auto& id2 = after[2].i64.at("particles/id");
  const auto it = std::find(id2.begin(), id2.begin() + owned_after[2], moved);
  ASSERT_NE(it, id2.begin() + owned_after[2]) << "the particle did not land on the rank of its slab";
  const size_t at = size_t(it - id2.begin());
  const auto& id0 = before[0].i64.at("particles/id");
  const size_t was = size_t(std::find(id0.begin(), id0.end(), moved) - id0.begin());
  for (const auto& [k, v] : before[0].bytes) {
    if (checkpointRows('b', k) != CheckpointRows::Particle) continue;
    const size_t w0 = v.size() / id0.size();
    const auto& v2 = after[2].bytes.at(k);
    EXPECT_EQ(std::memcmp(v.data() + was * w0, v2.data() + at * w0, w0), 0) << k;
  }
  for (int q = 0; q < 3; ++q)
    EXPECT_EQ(before[0].f64.at("particles/v")[3 * was + size_t(q)], after[2].f64.at("particles/v")[3 * at + size_t(q)]);
  // every pair with an owned particle on a rank after the move has the history it had before
  const auto whole = slotHistories(w, [](auto, auto) { return true; });
  size_t checked = 0;
  for (int r = 0; r < R; ++r) {
    const std::int64_t no = owned_after[size_t(r)];
    for (const auto& [k, h] : slotHistories(after[size_t(r)], [&](auto a, auto b) { return a < no || b < no; })) {
      ASSERT_TRUE(whole.count(k)) << k.first << "-" << k.second;
      EXPECT_EQ(whole.at(k), h);
      ++checked;
    }
  }
  EXPECT_GT(checked, whole.size() * 9 / 10);
}

TEST(Decomposition, GatheringTheRanksGivesTheWholeRunInIdOrder) {
  Drum d(1500);
  const Checkpoint w = saved(d.sim);
  const Slabs sl = Decomposition::cutsFor(w, 3, 0, d.su.domain.lo[0], d.su.domain.hi[0], false, false);
  std::vector<Checkpoint> whole(3);
  onRanks(3, [&](int r, const Comm& c) {
    Decomposition dd(c, sl, d.halo());
    whole[size_t(r)] = dd.gatherWhole(dd.fromFull(w), true);
  });
  for (int r = 0; r < 3; ++r) EXPECT_EQ(firstDifference(inIdOrder(w), whole[size_t(r)]), "") << "rank " << r;
}

TEST(Decomposition, ADecomposedRunOnOneRankIsBitwiseThePlainRun) {
  // Every rebuild goes through save, migrate, restore and a fresh detection with the history
  // remapped from the migrated list: nothing of that may change a bit.
  Drum plain(0), split(0);
  SingleProcess one;
  split.sim.decompose(one, DecompositionOptions{2, false});
  const long before = split.sim.rebuilds();
  for (int k = 0; k < 4; ++k) {
    plain.sim.run(1000);
    split.sim.run(1000);
    Checkpoint c;
    split.sim.saveWhole(c);
    ASSERT_EQ(firstDifference(inIdOrder(saved(plain.sim)), inIdOrder(c)), "") << "after step " << 1000 * (k + 1);
  }
  EXPECT_GT(split.sim.rebuilds() - before, 20);
  EXPECT_EQ(split.sim.contactCount(), plain.sim.contactCount());
  EXPECT_EQ(split.sim.listedPairs(), plain.sim.contacts().n_slots);
}

}  // namespace
}  // namespace t_decomposition

// A run split over the ranks of a Comm by spatial slabs (issue 16), host side: which particles
// this rank owns and holds as ghosts, and the state moves that keep every rank's part right.
// Owned particles are stored first (by id), ghosts after them (by id); each rank's contact list
// holds every listed pair with a particle of its own, so each owned particle sees exactly the
// partners it has in a one-process run, and sums them in the same (partner id) order: the result
// does not depend on the rank count, bit for bit. A pair across a cut is evaluated on both sides
// from the same inputs, so both copies of its history stay equal without being communicated.
//   - fromFull: every rank holds the whole state (the run's start, a resume): keep this rank's part.
//   - migrate: at a neighbour rebuild, each owned particle (with its wall histories and the
//     histories of its pairs) goes to its new owner and to the ranks that need it as a ghost.
//   - gatherWhole: every rank's owned part assembled into the whole state, in id order.
//   - sendRows/recvRows: the per-step ghost refresh (src/simulation_parallel.hpp does it).
// Host only, no kernels: the moves work on checkpoints (src/parallel/pieces.hpp).
#pragma once
#include <cstdint>
#include <vector>

#include "checkpoint.hpp"
#include "parallel/comm.hpp"
#include "parallel/slabs.hpp"

namespace dem {

/// How to cut (dem run --slab-axis, --cuts).
struct DecompositionOptions {
  int axis = -1;        ///< 0, 1, 2; -1: the drum axis (z) for a tumbler, else the box's longest axis
  bool even = false;    ///< equal widths instead of cuts weighted by each particle's listed pairs
};

class Decomposition {
 public:
  /// `halo`: the largest centre distance at which a pair can be listed (2 r_max + skin + range).
  Decomposition(const Comm& comm, Slabs slabs, double halo);

  /// The slabs for `whole` (a checkpoint every rank holds the same): weighted quantiles of the
  /// particles' coordinates along the axis, weight 1 + listed pairs, or equal widths.
  static Slabs cutsFor(const Checkpoint& whole, int ranks, int axis, double lo, double hi, bool periodic, bool even);

  Checkpoint fromFull(const Checkpoint& whole);
  Checkpoint migrate(const Checkpoint& local);
  /// Every rank gets the whole state (particles by id; with `slots`, the listed pairs and their
  /// histories too, each once, from the rank that owns its first particle).
  Checkpoint gatherWhole(const Checkpoint& local, bool slots) const;

  const Comm& comm() const { return comm_; }
  const Slabs& slabs() const { return slabs_; }
  double halo() const { return halo_; }
  std::int64_t owned() const { return owned_; }
  /// Per rank: this rank's owned particles that rank holds as ghosts (storage rows, by id), and
  /// the rows of this rank's ghosts that rank owns (by id): the same particles in the same order.
  const std::vector<std::vector<std::int64_t>>& sendRows() const { return send_; }
  const std::vector<std::vector<std::int64_t>>& recvRows() const { return recv_; }
  /// Ghost copies held by this rank.
  std::int64_t ghosts() const;

 private:
  Checkpoint assembleAndPlan(const std::vector<Bytes>& received, const Checkpoint& like, const char* coordinate);
  const Comm& comm_;
  Slabs slabs_;
  double halo_;
  std::int64_t owned_ = 0;
  std::vector<std::vector<std::int64_t>> send_, recv_;
};

}  // namespace dem

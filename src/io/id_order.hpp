// A checkpoint put in the order of the particles' ids: particles by id, contact slots by the
// (id of first, id of second) pair, the lists rebuilt for that storage. Two runs of one scene
// whose particles were stored in different orders (reorders at other rebuilds, a restart, later
// a different decomposition into processes) give the same bytes here exactly when they are the
// same run: what tests/test_storage_order.cpp compares. Per-particle and per-slot arrays are
// named explicitly; a key this function does not know is refused, not passed through unsorted.
#pragma once
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "checkpoint.hpp"

namespace dem {

/// What the rows of a checkpoint array are: one per particle (state, wall histories, films, the
/// neighbour reference positions), one per contact slot (pair histories, the slots' particles), the
/// list's index structure, or a scalar record (walls, bodies).
enum class CheckpointRows { Particle, Slot, List, Scalar };
/// The rows of key `key` in section 'f' (f64), 'i' (i64) or 'b' (bytes); std::logic_error for a
/// key of unknown kind (add it here, so that no array is ever carried over unsorted).
CheckpointRows checkpointRows(char section, const std::string& key);

/// The storage index of each particle in increasing id order: with ids 0..n-1 (each once) out[id]
/// = its index; otherwise the indices sorted by id (equal ids keep their storage order). `id(i)`
/// is the id of storage index i. The one mapping every output in id order uses (HostState,
/// SimView, Simulation::wallLoads).
template <class Ids>
std::vector<std::int64_t> storageOrderById(const Ids& id, size_t n) {
  std::vector<std::int64_t> order(n, -1);
  bool dense = true;
  for (size_t i = 0; i < n && dense; ++i) {
    const auto k = id(i);
    dense = k >= 0 && size_t(k) < n && order[size_t(k)] < 0;
    if (dense) order[size_t(k)] = std::int64_t(i);
  }
  if (!dense) {
    std::iota(order.begin(), order.end(), std::int64_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) { return id(size_t(a)) < id(size_t(b)); });
  }
  return order;
}

/// c in id order (ids must be 0..n-1, each once). Throws std::runtime_error naming a key whose
/// size does not fit its kind, or std::logic_error naming a key of unknown kind.
Checkpoint inIdOrder(const Checkpoint& c);

}  // namespace dem

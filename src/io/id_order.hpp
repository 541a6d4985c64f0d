// A checkpoint put in the order of the particles' ids: particles by id, contact slots by the
// (id of first, id of second) pair, the lists rebuilt for that storage. Two runs of one scene
// whose particles were stored in different orders (reorders at other rebuilds, a restart, later
// a different decomposition into processes) give the same bytes here exactly when they are the
// same run: what tests/test_storage_order.cpp compares. Per-particle and per-slot arrays are
// named explicitly; a key this function does not know is refused, not passed through unsorted.
#pragma once
#include <string>

#include "checkpoint.hpp"

namespace dem {

/// What the rows of a checkpoint array are: one per particle (state, wall histories, films, the
/// neighbour reference positions), one per contact slot (pair histories, the slots' particles), the
/// list's index structure, or a scalar record (walls, bodies).
enum class CheckpointRows { Particle, Slot, List, Scalar };
/// The rows of key `key` in section 'f' (f64), 'i' (i64) or 'b' (bytes); std::logic_error for a
/// key of unknown kind (add it here, so that no array is ever carried over unsorted).
CheckpointRows checkpointRows(char section, const std::string& key);

/// c in id order (ids must be 0..n-1, each once). Throws std::runtime_error naming a key whose
/// size does not fit its kind, or std::logic_error naming a key of unknown kind.
Checkpoint inIdOrder(const Checkpoint& c);

}  // namespace dem

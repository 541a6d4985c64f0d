// Half contact list in CSR order, built from a cell list with a skin, plus the transposed index
// that lets each particle gather the slots where it is the second partner. Each pair is listed
// once, in the row of the partner with the smaller global id (gid), and every row and every
// transposed segment is sorted by the partner's gid. So a gather over (own slots, then transposed
// slots) sums each particle's forces in an order fixed by the gids alone: the same for any thread
// count, any storage order of the particles (reorders, restarts) and, later, any decomposition
// into processes (tests/test_storage_order.cpp).
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/types.hpp"

namespace dem {

template <class MemSpace>
struct ContactList {
  template <class T> using View = Kokkos::View<T, MemSpace>;
  index_t n_particles = 0;
  index_t n_slots = 0;
  View<index_t*> offsets;     ///< [n+1] row i owns slots offsets(i)..offsets(i+1)-1
  View<index_t*> first;       ///< [n_slots] i of each slot
  View<index_t*> second;      ///< [n_slots] j of each slot (gid(j) > gid(i))
  View<index_t*> tr_offsets;  ///< [n+1] particle j's entries in tr_slots
  View<index_t*> tr_slots;    ///< [n_slots] slots where the particle is `second`, by increasing gid of `first`
};

}  // namespace dem

// Contact-history remap after a rebuild and/or reorder (LAMMPS fix neigh/history style, keyed by
// global ids). For every new slot (i, j) with gids (g_i, g_j):
//   o_i = inv(g_i), o_j = inv(g_j) (inv: gid -> old index, gids dense 0..n-1);
//   if old row o_i holds o_j:  h_new = h_old(slot)            (same orientation)
//   if old row o_j holds o_i:  h_new = h_old(slot).flip()     (pair order flipped)
//   otherwise (a new contact): h_new = History{}
// Lists oriented by gid (kernels/contact_detection.hpp) never flip; a list restored from a
// checkpoint written before 2026-12-18 (oriented and sorted by index) does, so both rows are
// searched in full (no early exit: the old rows' order is not assumed).
// History is stored "as seen from first"; flip() converts it to the partner's view. Values are
// copied, never recomputed, so a surviving pair's history is carried bit for bit. For an empty
// History (no state) nothing is allocated, copied or launched.
#pragma once
#include <Kokkos_Core.hpp>
#include <type_traits>

#include "dem/contact_list.hpp"
#include "dem/history_store.hpp"
#include "dem/types.hpp"
#include "kernels/reorder.hpp"

namespace dem {

/// new_hist is (re)allocated to new_list.n_slots when its size differs (ping-pong two Views to
/// avoid allocation); inv_scratch holds the gid -> old index map and is grown as needed.
template <class Exec, class History>
void remapHistory(const ContactList<typename Exec::memory_space>& old_list,
                  const HistoryStore<History, typename Exec::memory_space>& old_hist,
                  const Kokkos::View<gid_t*, typename Exec::memory_space>& old_gid,
                  const ContactList<typename Exec::memory_space>& new_list,
                  const Kokkos::View<gid_t*, typename Exec::memory_space>& new_gid,
                  HistoryStore<History, typename Exec::memory_space>& new_hist,
                  Kokkos::View<index_t*, typename Exec::memory_space>& inv_scratch) {
  static_assert(std::is_trivially_copyable_v<History>, "dem::remapHistory: History must be trivially copyable");
  if constexpr (std::is_empty_v<History>) {
    return;
  } else {
    using Mem = typename Exec::memory_space;
    using Range = Kokkos::RangePolicy<Exec>;
    const index_t n_old = old_list.n_particles, ns = new_list.n_slots;
    if (new_hist.size() != ns)
      new_hist = HistoryStore<History, Mem>::uninitialised("dem::remapHistory::history", ns);
    if (inv_scratch.extent(0) < size_t(n_old))
      inv_scratch = Kokkos::View<index_t*, Mem>(
          detail::noInit("dem::remapHistory::inverse"), n_old);
    const auto inv = inv_scratch;
    Kokkos::parallel_for("dem::remapHistory::inverse", Range(0, n_old), KOKKOS_LAMBDA(const index_t o) {
      const gid_t g = old_gid(o);
      if (g >= 0 && g < gid_t(n_old)) inv(g) = o;
    });
    const auto ooff = old_list.offsets, osec = old_list.second;
    const auto nfirst = new_list.first, nsec = new_list.second;
    const auto out = new_hist;
    const bool have_old = old_list.n_slots > 0 && old_hist.size() >= old_list.n_slots;
    Kokkos::parallel_for("dem::remapHistory::slots", Range(0, ns).set_chunk_size(256),
                         KOKKOS_LAMBDA(const index_t s) {
                           History h{};
                           const gid_t gi = new_gid(nfirst(s)), gj = new_gid(nsec(s));
                           if (have_old && gi >= 0 && gj >= 0 && gi < gid_t(n_old) && gj < gid_t(n_old)) {
                             const index_t oi = inv(gi), oj = inv(gj);
                             bool found = false;
                             for (index_t q = ooff(oi); q < ooff(oi + 1); ++q)
                               if (osec(q) == oj) {
                                 h = old_hist.load(q);
                                 found = true;
                                 break;
                               }
                             if (!found)
                               for (index_t q = ooff(oj); q < ooff(oj + 1); ++q)
                                 if (osec(q) == oi) {
                                   h = old_hist.load(q);
                                   h.flip();
                                   break;
                                 }
                           }
                           out.store(s, h);
                         });
    Exec().fence();
  }
}

/// Per-particle wall history (n x nwalls) after a reorder with permutation perm (new -> old).
/// A no-op for an empty WallHist.
template <class Exec, class WallHist>
void remapWallHistory(Kokkos::View<WallHist**, typename Exec::memory_space>& hist,
                      const Kokkos::View<index_t*, typename Exec::memory_space>& perm, index_t n,
                      Kokkos::View<WallHist**, typename Exec::memory_space>& scratch) {
  if constexpr (std::is_empty_v<WallHist>) {
    return;
  } else {
    permuteRows<Exec>(hist, perm, n, scratch);
  }
}

}  // namespace dem

// Per-slot contact history in structure-of-arrays layout: word k of slot s at w(s, k), one
// contiguous column per word (Kokkos::LayoutLeft). A History is a packed struct of reals
// (include/dem/model.hpp joins the laws' parts); kernels load it into registers with load(s) and
// write it back with store(s, h). Column-major storage is what lets the pair pass vectorise: each
// history word of 8 consecutive slots is one contiguous vector load, where the array-of-structs
// layout gave gcc an interleaved group of 10 words it cannot vectorise. An empty History (a model
// without state) allocates nothing and load/store are no-ops.
#pragma once
#include <Kokkos_Core.hpp>

#include <string>
#include <type_traits>

#include "dem/types.hpp"

namespace dem {

template <class History, class MemSpace>
struct HistoryStore {
  static_assert(std::is_trivially_copyable_v<History>, "contact history must be trivially copyable");
  static_assert(std::is_empty_v<History> || sizeof(History) % sizeof(real) == 0, "History must be made of reals");
  /// Words per slot (0 for an empty History).
  static constexpr int words = std::is_empty_v<History> ? 0 : int(sizeof(History) / sizeof(real));
  using view_type = Kokkos::View<real**, Kokkos::LayoutLeft, MemSpace>;

  view_type w;  ///< (slot, word)

  HistoryStore() = default;
  /// Over an existing (slot, word) array, e.g. a host mirror.
  explicit HistoryStore(const view_type& v) : w(v) {}
  /// n slots, zero-initialised (History{} is all zeros: a virgin contact).
  HistoryStore(const std::string& label, index_t n) {
    if constexpr (words > 0) w = view_type(label, size_t(n), size_t(words));
  }
  /// Without initialisation (every slot is written before it is read).
  static HistoryStore uninitialised(const std::string& label, index_t n) {
    HistoryStore s;
    if constexpr (words > 0) s.w = view_type(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), size_t(n), size_t(words));
    return s;
  }

  /// Slots held (0 when nothing is allocated).
  KOKKOS_INLINE_FUNCTION index_t size() const { return index_t(w.extent(0)); }
  const real* data() const { return w.data(); }

  KOKKOS_FORCEINLINE_FUNCTION History load(index_t s) const {
    History h{};
    if constexpr (words > 0) {
      real a[words];
      for (int k = 0; k < words; ++k) a[k] = w(s, k);
      __builtin_memcpy(static_cast<void*>(&h), a, sizeof(History));
    }
    return h;
  }
  KOKKOS_FORCEINLINE_FUNCTION void store(index_t s, const History& h) const {
    if constexpr (words > 0) {
      real a[words];
      __builtin_memcpy(a, static_cast<const void*>(&h), sizeof(History));
      for (int k = 0; k < words; ++k) w(s, k) = a[k];
    }
  }
};

}  // namespace dem

// The per-contact history of a runtime effect (a cohesive effect's, a rolling law's): per listed
// pair slot and per (particle, wall), allocated only when the scene names an effect that keeps
// one, carried over rebuilds by global id and over reorders like the model's own history, and
// saved in checkpoints under its own keys. Host-side bookkeeping of Simulation; the kernels see
// the Views.
#pragma once
#include <Kokkos_Core.hpp>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "checkpoint.hpp"
#include "dem/history_store.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/history_remap.hpp"

namespace dem {

template <class Exec, class H>
class EffectHistory {
 public:
  using mem = typename Exec::memory_space;

  /// `key`: the checkpoint prefix ("history/cohesion" -> "history/cohesion_pairs", "_walls").
  EffectHistory(std::string key = "history/effect") : key_(std::move(key)) {}

  /// Whether the history is kept (off: nothing is allocated, every call below is a no-op).
  void init(bool on, index_t n, int n_walls) {
    on_ = on;
    walls_ = Kokkos::View<H**, mem>(key_ + "_walls", on ? n : 0, on ? n_walls : 0);
  }
  bool on() const { return on_; }
  const HistoryStore<H, mem>& pairs() const { return pairs_; }
  const Kokkos::View<H**, mem>& walls() const { return walls_; }

  /// After a detection: virgin slots on the first, the old slots carried over by gid after that.
  void detected(const ContactDetector<Exec>& det, bool first, Kokkos::View<index_t*, mem>& inv) {
    if (!on_) return;
    if (first) {
      pairs_ = HistoryStore<H, mem>(key_ + "_pairs", det.list().n_slots);
    } else {
      remapHistory<Exec>(det.previousList(), pairs_, det.previousGid(), det.list(), det.gid(), spare_, inv);
      std::swap(pairs_, spare_);
    }
  }
  /// After a reorder of the particles (perm: new -> old).
  void reordered(const Kokkos::View<index_t*, mem>& perm, index_t n) {
    if (on_) remapWallHistory<Exec>(walls_, perm, n, wall_scratch_);
  }

  /// One History after another, per slot and per (particle, wall), as the model's own history.
  void save(Checkpoint& c, index_t n_slots) const {
    if (!on_) return;
    auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs_.w);
    const HistoryStore<H, Kokkos::HostSpace> host(hw);
    std::vector<std::uint8_t>& out = c.bytes[key_ + "_pairs"];
    out.resize(size_t(n_slots) * sizeof(H));
    for (index_t q = 0; q < n_slots; ++q) {
      const H h = host.load(q);
      std::memcpy(out.data() + size_t(q) * sizeof(H), static_cast<const void*>(&h), sizeof(H));
    }
    auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), walls_);
    const auto* b = reinterpret_cast<const std::uint8_t*>(w.data());
    c.bytes[key_ + "_walls"].assign(b, b + w.span() * sizeof(H));
  }
  void restore(const Checkpoint& c, index_t n_slots, index_t n, int n_walls) {
    if (!on_) return;
    const auto& src = need(c, key_ + "_pairs");
    if (src.size() != size_t(n_slots) * sizeof(H)) throw layoutError(key_ + "_pairs");
    pairs_ = HistoryStore<H, mem>(key_ + "_pairs", n_slots);
    auto hw = Kokkos::create_mirror_view(pairs_.w);
    const HistoryStore<H, Kokkos::HostSpace> host(hw);
    for (index_t q = 0; q < n_slots; ++q) {
      H h;
      std::memcpy(static_cast<void*>(&h), src.data() + size_t(q) * sizeof(H), sizeof(H));
      host.store(q, h);
    }
    Kokkos::deep_copy(pairs_.w, hw);
    const auto& sw = need(c, key_ + "_walls");
    walls_ = Kokkos::View<H**, mem>(key_ + "_walls", n, n_walls);
    auto h = Kokkos::create_mirror_view(walls_);
    if (sw.size() != h.span() * sizeof(H)) throw layoutError(key_ + "_walls");
    if (!sw.empty()) std::memcpy(static_cast<void*>(h.data()), sw.data(), sw.size());  // none: no walls
    Kokkos::deep_copy(walls_, h);
  }

 private:
  static const std::vector<std::uint8_t>& need(const Checkpoint& c, const std::string& k) {
    const auto it = c.bytes.find(k);
    if (it == c.bytes.end()) throw std::runtime_error("checkpoint lacks " + k);
    return it->second;
  }
  static std::runtime_error layoutError(const std::string& k) {
    return std::runtime_error("checkpoint " + k + " does not match this build's history layout");
  }

  std::string key_;
  bool on_ = false;
  HistoryStore<H, mem> pairs_, spare_;
  Kokkos::View<H**, mem> walls_, wall_scratch_;
};

}  // namespace dem

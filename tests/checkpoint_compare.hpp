// Bitwise comparison of two runs through their checkpoints (Simulation::save): shared by the
// tests that demand that two ways of running a scene are the same run (fused passes, storage order).
#pragma once
#include <cstring>
#include <string>

#include "checkpoint.hpp"

namespace dem::test {

/// Everything that decides the future of a run (Simulation::save), as raw arrays.
template <class Sim>
Checkpoint saved(const Sim& sim) {
  Checkpoint c;
  sim.save(c);
  return c;
}

/// The first array and element where two checkpoints differ, or "" when they are bitwise equal;
/// `part`: 1 the physical state (particles, histories, liquid, bodies, walls), 2 the contact
/// lists ("contacts/..."), 3 both.
inline std::string firstDifference(const Checkpoint& a, const Checkpoint& b, int part = 3) {
  for (const bool physics : {true, false}) {
    if (!(part & (physics ? 1 : 2))) continue;
    const auto wanted = [&](const std::string& key) { return (key.rfind("contacts/", 0) != 0) == physics; };
    for (const auto& [key, va] : a.f64) {
      if (!wanted(key)) continue;
      const auto it = b.f64.find(key);
      if (it == b.f64.end()) return key + " missing";
      const auto& vb = it->second;
      if (va.size() != vb.size()) return key + " sizes differ";
      for (size_t q = 0; q < va.size(); ++q)
        if (std::memcmp(&va[q], &vb[q], sizeof(double)) != 0)
          return key + "[" + std::to_string(q) + "]: " + std::to_string(va[q]) + " vs " + std::to_string(vb[q]);
    }
    for (const auto& [key, va] : a.i64) {
      if (!wanted(key)) continue;
      const auto it = b.i64.find(key);
      if (it == b.i64.end()) return key + " missing";
      if (va != it->second) return key + " differs";
    }
    for (const auto& [key, va] : a.bytes) {
      if (!wanted(key)) continue;
      const auto it = b.bytes.find(key);
      if (it == b.bytes.end()) return key + " missing";
      if (va.size() != it->second.size()) return key + " sizes differ";
      for (size_t q = 0; q < va.size(); ++q)
        if (va[q] != it->second[q]) return key + " byte " + std::to_string(q);
    }
  }
  if (a.rebuilds != b.rebuilds) return "rebuild counts differ";
  return "";
}

}  // namespace dem::test

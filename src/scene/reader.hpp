// Internal to the scene parser (src/scene.cpp, src/scene/*.cpp): the Reader that reads one TOML
// table of a scene, checking each key's type and range, and the helpers of its messages. Every
// error is a dem::SceneError of the form
//   "<file>: key '<dotted.key>': value <as written> is not allowed: <what is allowed>".
// Not part of the public interface (src/scene.hpp is).
#pragma once
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "scene.hpp"

namespace dem::scene_detail {

inline constexpr double kPi = 3.14159265358979323846;

using Keys = std::vector<std::string>;

inline std::string join(const Keys& keys, const char* sep = ", ") {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : sep) + k;
  return s;
}

/// "\"a\" | \"b\"": the allowed strings of a choice, for messages.
inline std::string quotedList(const Keys& keys) {
  Keys quoted;
  for (const auto& k : keys) quoted.push_back("\"" + k + "\"");
  return join(quoted, " | ");
}

inline std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Up to three allowed keys nearest to `key` (edit distance), nearest first.
inline Keys nearest(const std::string& key, const Keys& allowed) {
  Keys sorted = allowed;
  std::stable_sort(sorted.begin(), sorted.end(), [&](const std::string& a, const std::string& b) {
    return editDistance(key, a) < editDistance(key, b);
  });
  if (sorted.size() > 3) sorted.resize(3);
  return sorted;
}

/// Shortest decimal that reads back to the same double (so 0.1 prints as "0.1").
inline std::string shortestDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) {
      // %g switches to an exponent once it exceeds the precision: 90 would print as 9e+01.
      const double a = std::abs(v);
      if (a >= 1 && a < 1e15 && std::strchr(buf, 'e'))
        std::snprintf(buf, sizeof buf, "%.*g", static_cast<int>(std::floor(std::log10(a))) + 1, v);
      break;
    }
  }
  return buf;
}

/// The value roughly as written in TOML, for messages. Containers are summarised.
inline std::string valueText(const toml::node& n) {
  if (auto d = n.as_floating_point()) {  // keep a float looking like one: 20.0, not 20
    std::string t = shortestDouble(d->get());
    return t.find_first_of(".eni") == std::string::npos ? t + ".0" : t;
  }
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto s = n.as_string()) {
    std::string v = s->get();
    if (v.size() > 60) v = v.substr(0, 57) + "...";
    return "\"" + v + "\"";
  }
  if (auto a = n.as_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < a->size() && k < 6; ++k)
      s += (k ? ", " : "") + ((*a)[k].is_value() ? valueText((*a)[k]) : std::string("[...]"));
    return s + (a->size() > 6 ? ", ...]" : "]");
  }
  if (n.is_table()) return "{...}";
  std::ostringstream os;  // dates and times
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

inline const char* typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

/// Allowed interval of a real value; prints as "> 0", ">= 0" or "in (0, 1]".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
    if (lo_inf && hi_inf) return "finite";
    if (hi_inf) return std::string(lo_open ? "> " : ">= ") + shortestDouble(lo);
    if (lo_inf) return std::string(hi_open ? "< " : "<= ") + shortestDouble(hi);
    return std::string("in ") + (lo_open ? "(" : "[") + shortestDouble(lo) + ", " +
           shortestDouble(hi) + (hi_open ? ")" : "]");
  }
};
inline const Range kAny{};
inline const Range kPositive{0.0};
inline const Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, true};
inline Range interval(double lo, bool lo_open, double hi, bool hi_open) { return {lo, hi, lo_open, hi_open}; }

/// Reads one table of the scene, checking each key's type and range. `path` is the dotted
/// prefix used in messages ("tumbler", "species.1").
class Reader {
 public:
  Reader(const std::string& file, const toml::table* table, std::string path)
      : file_(file), table_(table), path_(std::move(path)) {}

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  const toml::node* find(const std::string& k) const { return table_ ? table_->get(k) : nullptr; }
  bool has(const std::string& k) const { return find(k) != nullptr; }

  [[noreturn]] void fail(const std::string& k, const std::string& msg) const {
    throw SceneError(file_ + ": key '" + key(k) + "': " + msg);
  }
  [[noreturn]] void reject(const std::string& k, const std::string& allowed) const {
    fail(k, "value " + valueText(*find(k)) + " is not allowed: " + allowed);
  }
  [[noreturn]] void missing(const std::string& k, const std::string& expected) const {
    fail(k, "required key is missing: must be " + expected);
  }

  /// Every key of the table must be in `allowed`; `hint` is appended to the message.
  void onlyKeys(const Keys& allowed, const std::string& hint = "") const {
    if (!table_) return;
    for (const auto& [k, node] : *table_) {
      const std::string name(k.str());
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      const std::string near = nearest(name, allowed).front();
      const bool close = editDistance(name, near) <= std::max<std::size_t>(2, name.size() / 3);
      const std::string where = path_.empty() ? " at top level"
                                : path_.rfind("species.", 0) == 0 ? " in [[species]]"
                                : path_.rfind("pair.", 0) == 0    ? " in [[pair]]"
                                                                  : " in [" + path_ + "]";
      fail(name, std::string("unknown key") + (close ? " (did you mean '" + near + "'?)" : "") +
                     "; allowed keys" + where + ": " + join(allowed) + hint);
    }
  }

  /// A real number (TOML float or integer), finite and within `range`; `def` when absent.
  double real(const std::string& k, const Range& range, const std::string& unit,
              std::optional<double> def = std::nullopt) const {
    const std::string want = "a number " + range.text() + (unit.empty() ? "" : " " + unit);
    const toml::node* n = find(k);
    if (!n) {
      if (!def) missing(k, want);
      return *def;
    }
    double v = 0;
    if (auto f = n->as_floating_point()) v = f->get();
    else if (auto i = n->as_integer()) v = static_cast<double>(i->get());
    else reject(k, "must be " + want + ", got " + typeName(*n));
    if (!std::isfinite(v)) reject(k, "must be a finite number (" + want + ")");
    if (!range.contains(v)) reject(k, "must be " + range.text() + (unit.empty() ? "" : " " + unit));
    return v;
  }

  /// An integer (TOML integer only: 3.0 is refused) in [lo, hi].
  long long integer(const std::string& k, long long lo, long long hi,
                    std::optional<long long> def = std::nullopt) const {
    const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const toml::node* n = find(k);
    if (!n) {
      if (!def) missing(k, range);
      return *def;
    }
    auto i = n->as_integer();
    if (!i) reject(k, "must be " + range + ", got " + typeName(*n));
    if (i->get() < lo || i->get() > hi) reject(k, "must be " + range);
    return i->get();
  }

  bool boolean(const std::string& k, bool def) const {
    const toml::node* n = find(k);
    if (!n) return def;
    auto b = n->as_boolean();
    if (!b) reject(k, std::string("must be true or false, got ") + typeName(*n));
    return b->get();
  }

  std::string string(const std::string& k) const {
    const toml::node* n = find(k);
    if (!n) missing(k, "a non-empty string");
    auto s = n->as_string();
    if (!s || s->get().empty()) reject(k, std::string("must be a non-empty string, got ") + typeName(*n));
    return s->get();
  }

  /// One of `allowed` (a string); returns its index.
  std::size_t choice(const std::string& k, const Keys& allowed,
                     std::optional<std::size_t> def = std::nullopt) const {
    const std::string want = "one of " + quotedList(allowed);
    const toml::node* n = find(k);
    if (!n) {
      if (!def) missing(k, want);
      return *def;
    }
    auto s = n->as_string();
    if (!s) reject(k, "must be " + want + ", got " + typeName(*n));
    auto it = std::find(allowed.begin(), allowed.end(), s->get());
    if (it == allowed.end()) reject(k, "must be " + want);
    return static_cast<std::size_t>(it - allowed.begin());
  }

  std::array<double, 3> vec3(const std::string& k, const std::string& unit,
                             std::array<double, 3> def) const {
    const toml::node* n = find(k);
    if (!n) return def;
    const std::string want = "an array of 3 finite numbers [x, y, z] " + unit;
    auto a = n->as_array();
    if (!a || a->size() != 3) reject(k, "must be " + want);
    std::array<double, 3> v{};
    for (std::size_t c = 0; c < 3; ++c) {
      const toml::node& e = (*a)[c];
      if (auto f = e.as_floating_point()) v[c] = f->get();
      else if (auto i = e.as_integer()) v[c] = static_cast<double>(i->get());
      else reject(k, "must be " + want);
      if (!std::isfinite(v[c])) reject(k, "must be " + want);
    }
    return v;
  }

 private:
  const std::string& file_;
  const toml::table* table_;
  std::string path_;
};

/// The sub-table `name` of the root: nullptr when absent, error when not a table.
inline const toml::table* subTable(const Reader& root, const toml::table& t, const std::string& name,
                            bool required, const std::string& why) {
  const toml::node* n = t.get(name);
  if (!n) {
    if (required) root.missing(name, "a table [" + name + "]" + why);
    return nullptr;
  }
  if (!n->is_table()) root.reject(name, "must be a table [" + name + "], got " + typeName(*n));
  return n->as_table();
}

}  // namespace dem::scene_detail

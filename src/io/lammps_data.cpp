#include "io/lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "output/series.hpp"
#include "scene.hpp"

namespace dem {
namespace {

constexpr std::size_t kMaxDataBytes = std::size_t(1) << 31;  // 2 GiB: far beyond any bed we run

const char* kAllowedHeader =
    "allowed header lines: 'N atoms', 'T atom types', 'lo hi xlo xhi', 'lo hi ylo yhi', "
    "'lo hi zlo zhi' (atom_style sphere, orthogonal box)";
const char* kAllowedSections = "allowed sections: Atoms (# sphere), Velocities, Masses";
const char* kAtomsColumns =
    "atom_style sphere needs 7 columns 'id type diameter density x y z' or 10 with image flags "
    "'id type diameter density x y z ix iy iz'";

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> t;
  std::istringstream in(s);
  for (std::string w; in >> w;) t.push_back(w);
  return t;
}

bool startsAlpha(const std::string& tok) {
  return !tok.empty() && std::isalpha(static_cast<unsigned char>(tok[0]));
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : src_(source) {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l.back() == '\r') l.pop_back();
      lines_.push_back(l);
    }
  }

  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw SceneError(src_ + ":" + std::to_string(line + 1) + ": " + msg);
  }
  [[noreturn]] void failFile(const std::string& msg) const { throw SceneError(src_ + ": " + msg); }

  double real(std::size_t line, const std::string& tok, const std::string& what) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0')
      fail(line, what + ": value '" + tok + "' is not a number");
    if (!std::isfinite(v)) fail(line, what + ": value '" + tok + "' is not allowed: must be finite");
    return v;
  }
  long long integer(std::size_t line, const std::string& tok, const std::string& what) const {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(tok.c_str(), &end, 10);
    if (end == tok.c_str() || *end != '\0' || errno == ERANGE)
      fail(line, what + ": value '" + tok + "' is not allowed: must be an integer");
    return v;
  }

  LammpsData parse() {
    LammpsData d;
    d.source = src_;
    if (lines_.empty()) failFile("empty file: a LAMMPS data file starts with a title line, then the header");
    long long n_atoms = -1, n_types = -1;
    bool box[3] = {false, false, false};
    std::size_t i = 1;  // line 0 is the title
    // --- header ---
    for (; i < lines_.size(); ++i) {
      const auto t = tokens(stripComment(lines_[i]));
      if (t.empty()) continue;
      if (startsAlpha(t[0])) break;  // first section keyword
      if (t.size() == 2 && t[1] == "atoms") {
        n_atoms = integer(i, t[0], "header 'atoms'");
        if (n_atoms < 1) fail(i, "header 'atoms': value " + t[0] + " is not allowed: must be >= 1");
      } else if (t.size() == 3 && t[1] == "atom" && t[2] == "types") {
        n_types = integer(i, t[0], "header 'atom types'");
        if (n_types < 1 || n_types > 1000000)
          fail(i, "header 'atom types': value " + t[0] + " is not allowed: must be in [1, 1000000]");
      } else if (t.size() == 4 && ((t[2] == "xlo" && t[3] == "xhi") || (t[2] == "ylo" && t[3] == "yhi") ||
                                   (t[2] == "zlo" && t[3] == "zhi"))) {
        const int k = t[2][0] - 'x';
        const std::string what = "header '" + t[2] + " " + t[3] + "'";
        d.lo[k] = real(i, t[0], what);
        d.hi[k] = real(i, t[1], what);
        if (!(d.hi[k] > d.lo[k]))
          fail(i, what + ": value " + t[0] + " " + t[1] + " is not allowed: must have " + t[3] + " > " + t[2]);
        box[k] = true;
      } else if (t.size() == 6 && t[3] == "xy" && t[4] == "xz" && t[5] == "yz") {
        fail(i, "header 'xy xz yz': triclinic (tilted) boxes are not supported: the box must be "
                "orthogonal (remove the tilt line; " + std::string(kAllowedHeader) + ")");
      } else {
        fail(i, "header line '" + lines_[i] + "' is not allowed: " + kAllowedHeader);
      }
    }
    if (n_atoms < 0) failFile("header line 'N atoms' is missing (" + std::string(kAllowedHeader) + ")");
    if (n_types < 0) failFile("header line 'T atom types' is missing (" + std::string(kAllowedHeader) + ")");
    for (int k = 0; k < 3; ++k)
      if (!box[k])
        failFile(std::string("header line 'lo hi ") + char('x' + k) + "lo " + char('x' + k) +
                 "hi' is missing (the box bounds along every axis are required)");
    d.n_types = int(n_types);

    // --- sections ---
    struct Row { std::size_t line; std::vector<std::string> t; };
    std::map<std::string, std::size_t> seen;  // section -> header line
    std::vector<Row> atoms, vels;
    while (i < lines_.size()) {
      const std::string raw = lines_[i];
      const auto hash = raw.find('#');
      const std::string style = hash == std::string::npos ? "" : raw.substr(hash + 1);
      const auto t = tokens(stripComment(raw));
      if (t.empty()) { ++i; continue; }
      const std::string name = t[0];
      if (name != "Atoms" && name != "Velocities" && name != "Masses")
        fail(i, "section '" + raw + "' is not allowed: " + kAllowedSections +
                    " (atom_style sphere; bonds, molecules and pair coefficients are not read)");
      if (t.size() != 1) fail(i, "section header '" + raw + "': expected '" + name + "' alone on its line");
      if (seen.count(name))
        fail(i, "section '" + name + "' appears twice (first at line " + std::to_string(seen[name] + 1) + ")");
      seen[name] = i;
      if (name == "Atoms") {
        const auto st = tokens(style);
        if (!st.empty() && st[0] != "sphere")
          fail(i, "section 'Atoms # " + st[0] + "': atom style '" + st[0] +
                      "' is not allowed: only atom_style sphere ('Atoms # sphere') is read");
      }
      const std::size_t head = i++;
      std::vector<Row>* rows = name == "Atoms" ? &atoms : name == "Velocities" ? &vels : nullptr;
      std::size_t count = 0;
      for (; i < lines_.size(); ++i) {
        auto r = tokens(stripComment(lines_[i]));
        if (r.empty()) continue;
        if (startsAlpha(r[0])) break;
        ++count;
        if (rows) rows->push_back({i, std::move(r)});
        else if (r.size() != 2) fail(i, "section 'Masses': expected 2 columns 'type mass', got " + std::to_string(r.size()));
      }
      const long long want = name == "Masses" ? n_types : n_atoms;
      if ((long long)count != want)
        fail(head, "section '" + name + "' has " + std::to_string(count) + " lines, the header says " +
                       std::to_string(want) + (name == "Masses" ? " atom types" : " atoms") + ": must match");
    }
    if (!seen.count("Atoms")) failFile("section 'Atoms' is missing (" + std::string(kAllowedSections) + ")");

    // --- atoms ---
    const std::size_t n = atoms.size();
    std::vector<long long> id(n);
    std::vector<int> type(n);
    std::vector<double> rad(n), rho(n), x(3 * n), v(3 * n, 0.0), w(3 * n, 0.0);
    std::map<long long, std::size_t> where;  // id -> row
    for (std::size_t a = 0; a < n; ++a) {
      const Row& r = atoms[a];
      if (r.t.size() != 7 && r.t.size() != 10)
        fail(r.line, "section 'Atoms': " + std::to_string(r.t.size()) + " columns are not allowed: " + kAtomsColumns);
      id[a] = integer(r.line, r.t[0], "Atoms column 'id'");
      if (id[a] < 1) fail(r.line, "Atoms column 'id': value " + r.t[0] + " is not allowed: must be >= 1");
      const auto dup = where.find(id[a]);
      if (dup != where.end())
        fail(r.line, "Atoms column 'id': value " + r.t[0] + " is not allowed: duplicate id (also at line " +
                         std::to_string(atoms[dup->second].line + 1) + "); ids must be unique");
      where[id[a]] = a;
      const long long ty = integer(r.line, r.t[1], "Atoms column 'type'");
      if (ty < 1 || ty > n_types)
        fail(r.line, "Atoms column 'type': value " + r.t[1] + " is not allowed: must be in [1, " +
                         std::to_string(n_types) + "] (header 'atom types')");
      type[a] = int(ty);
      const double dia = real(r.line, r.t[2], "Atoms column 'diameter'");
      if (!(dia > 0)) fail(r.line, "Atoms column 'diameter': value " + r.t[2] + " is not allowed: must be > 0");
      rad[a] = 0.5 * dia;
      rho[a] = real(r.line, r.t[3], "Atoms column 'density'");
      if (!(rho[a] > 0))
        fail(r.line, "Atoms column 'density': value " + r.t[3] + " is not allowed: must be > 0 (mass / volume)");
      for (int k = 0; k < 3; ++k) {
        x[3 * a + k] = real(r.line, r.t[4 + k], std::string("Atoms column '") + char('x' + k) + "'");
        if (r.t.size() == 10) {
          const long long im = integer(r.line, r.t[7 + k], std::string("Atoms image flag 'i") + char('x' + k) + "'");
          if (std::llabs(im) > 1000000)
            fail(r.line, std::string("Atoms image flag 'i") + char('x' + k) + "': value " + r.t[7 + k] +
                             " is not allowed: must be in [-1000000, 1000000]");
          x[3 * a + k] += double(im) * (d.hi[k] - d.lo[k]);
        }
      }
    }
    // --- velocities ---
    std::map<long long, std::size_t> vseen;
    for (const Row& r : vels) {
      if (r.t.size() != 7)
        fail(r.line, "section 'Velocities': " + std::to_string(r.t.size()) +
                         " columns are not allowed: atom_style sphere needs 7 'id vx vy vz wx wy wz'");
      const long long vid = integer(r.line, r.t[0], "Velocities column 'id'");
      const auto it = where.find(vid);
      if (it == where.end())
        fail(r.line, "Velocities column 'id': value " + r.t[0] + " is not allowed: no atom has this id in section 'Atoms'");
      if (vseen.count(vid))
        fail(r.line, "Velocities column 'id': value " + r.t[0] + " is not allowed: duplicate (also at line " +
                         std::to_string(vseen[vid] + 1) + ")");
      vseen[vid] = r.line;
      static const char* col[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
      for (int k = 0; k < 3; ++k) {
        v[3 * it->second + k] = real(r.line, r.t[1 + k], std::string("Velocities column '") + col[k] + "'");
        w[3 * it->second + k] = real(r.line, r.t[4 + k], std::string("Velocities column '") + col[3 + k] + "'");
      }
    }
    // --- sort by id ---
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    for (std::size_t q : order) {
      d.id.push_back(id[q]);
      d.type.push_back(type[q]);
      d.radius.push_back(rad[q]);
      d.density.push_back(rho[q]);
      for (int k = 0; k < 3; ++k) {
        d.x.push_back(x[3 * q + k]);
        d.v.push_back(v[3 * q + k]);
        d.w.push_back(w[3 * q + k]);
      }
    }
    return d;
  }

 private:
  static std::string stripComment(const std::string& l) {
    const auto h = l.find('#');
    return h == std::string::npos ? l : l.substr(0, h);
  }
  std::string src_;
  std::vector<std::string> lines_;
};

}  // namespace

LammpsData parseLammpsData(const std::string& text, const std::string& source) {
  return Parser(text, source).parse();
}

LammpsData readLammpsData(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(path + ": cannot open LAMMPS data file (missing or not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open LAMMPS data file (unreadable)");
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0 || std::size_t(size) > kMaxDataBytes)
    throw SceneError(path + ": cannot read LAMMPS data file (not a regular file or larger than 2 GiB)");
  in.seekg(0);
  std::string text(std::size_t(size), '\0');
  in.read(&text[0], size);
  return parseLammpsData(text, path);
}

std::string formatLammpsData(const LammpsData& d, const std::string& title) {
  const std::size_t n = d.id.size();
  if (d.type.size() != n || d.radius.size() != n || d.density.size() != n || d.x.size() != 3 * n ||
      d.v.size() != 3 * n || d.w.size() != 3 * n)
    throw std::invalid_argument("formatLammpsData: inconsistent array sizes");
  std::string out;
  char buf[512];
  out += "LAMMPS data file (atom_style sphere) written by dem" + (title.empty() ? "" : ": " + title) + "\n\n";
  std::snprintf(buf, sizeof buf, "%zu atoms\n%d atom types\n\n", n, d.n_types);
  out += buf;
  static const char* ax[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  for (int k = 0; k < 3; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %s\n", d.lo[k], d.hi[k], ax[k]);
    out += buf;
  }
  out += "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%lld %d %.17g %.17g %.17g %.17g %.17g\n", d.id[i], d.type[i], 2 * d.radius[i],
                  d.density[i], d.x[3 * i], d.x[3 * i + 1], d.x[3 * i + 2]);
    out += buf;
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", d.id[i], d.v[3 * i], d.v[3 * i + 1],
                  d.v[3 * i + 2], d.w[3 * i], d.w[3 * i + 1], d.w[3 * i + 2]);
    out += buf;
  }
  return out;
}

void writeLammpsData(const std::string& path, const LammpsData& d, const std::string& title) {
  writeTextAtomic(path, formatLammpsData(d, title));
}

}  // namespace dem

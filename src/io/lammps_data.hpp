// LAMMPS data files with `atom_style sphere` (host only): read, to start a run from a LAMMPS or
// LIGGGHTS set-up, and write, for the final state of every run (`final.data`).
//
// Format (https://docs.lammps.org/read_data.html), as read here:
//   line 1            title (ignored)
//   header            "N atoms", "T atom types", "lo hi xlo xhi", "lo hi ylo yhi", "lo hi zlo zhi";
//                     a tilt line "xy xz yz" (triclinic box) is refused
//   Atoms # sphere    N lines "id type diameter density x y z [ix iy iz]"; image flags are
//                     unwrapped (x += ix * (xhi - xlo)); the "# sphere" style hint is optional,
//                     any other style hint ("# atomic") is refused, as is any other column count
//   Velocities        optional; N lines "id vx vy vz wx wy wz" (one per atom)
//   Masses            optional; T lines "type mass", ignored (a sphere's mass comes from its
//                     diameter and density)
// Comments (# to end of line), blank lines, sections in any order and ids in any order are
// accepted; atoms are returned sorted by id. Density is what LAMMPS means by it for spheres:
// mass / volume (mass = density * pi/6 * diameter^3), in the file's units (SI for this engine).
// Every refusal is a dem::SceneError "<file>:<line>: <what>: <value> ... <what is allowed>".
//
// Written files use the same layout with %.17g numbers (no image flags; positions as given), so
// readLammpsData(writeLammpsData(d)) reproduces every double bit for bit.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace dem {

struct LammpsData {
  std::string source;              ///< file it was read from (for messages)
  std::array<double, 3> lo{}, hi{};  ///< box bounds [m]
  int n_types = 0;                 ///< "atom types" of the header
  std::vector<long long> id;       ///< atom ids, increasing
  std::vector<int> type;           ///< 1..n_types
  std::vector<double> radius;      ///< diameter / 2 [m]
  std::vector<double> density;     ///< mass / volume [kg/m^3]
  std::vector<double> x, v, w;     ///< xyz interleaved (n * 3): unwrapped positions, velocities, angular velocities
  std::size_t size() const { return id.size(); }
};

/// Parse `text` (the file's content); `source` names it in messages.
LammpsData parseLammpsData(const std::string& text, const std::string& source);
/// Read and parse a file (throws SceneError when it cannot be read).
LammpsData readLammpsData(const std::string& path);

/// The file text of `d` (sizes must be consistent; throws std::invalid_argument otherwise).
std::string formatLammpsData(const LammpsData& d, const std::string& title = "");
/// Write `d` to `path` atomically (temp file + rename).
void writeLammpsData(const std::string& path, const LammpsData& d, const std::string& title = "");

}  // namespace dem

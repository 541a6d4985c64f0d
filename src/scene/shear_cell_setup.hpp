// The shear cell's set-up (host only): the engine's species list, the rough floor and lid made by
// the mold step, the bed insertion, the walls, the lid as a rigid body, and the checks that refuse
// a cell which cannot run stably before step 0. Frame and keys: ShearCellSpec (src/scene.hpp).
//
// Species: the scene's bed species 0..n-1, then "floor beads" (n) and "lid beads" (n+1), both of
// the [wall] material (elasticity, friction, yield, wetting, adhesion), density = the densest bed
// species (a bead's mass enters no law of a frozen particle except through m* of damping terms).
//
// Mold step (the source's "steel beads affixed in a random pattern", sec. 7.3): random sequential
// adsorption of bead centres on the x-z rectangle (periodic along x, and along z when the side
// walls are periodic; with side walls, a bare strip of 1.1 smallest particle diameters along each
// wall: a bead nearer the wall makes a wedge that locks a particle against it as the lid moves),
// each new bead at least 2 r_b (1 + 1e-3) from every placed one, until the projected coverage
// N pi r_b^2 / (L x the strip the beads may cover) reaches mold_coverage (<= 0.5: RSA jams near
// 0.547) or 2000 tries per bead fail (refused). Floor beads
// rest on the floor plane y = 0 (centres at r_b (1 + 1e-4): tangent, no force between bead and
// plane); lid beads hang under the lid plane the same way. The planes make the bodies tight: a
// particle small enough to pass between beads meets the plane (its load counts for the body).
//
// Bed: N_s = round(fraction_s 0.58 L W bed_height / (4/3 pi r_s^3)) particles of species s.
// "layered": species by decreasing radius from the floor up (large at the bottom, as the source
// loads its cell), each on square layers of spacing >= 2 r_s (1.04) stacked face-centred cubic
// (every other layer in the hollows of the one below: windows of 0.15 d, so small beads cannot rain
// into the large layer while the pile settles), x and y jittered by up to a quarter of the spare
// spacing, sites filled layer by layer in random order. The start is crystalline; shearing breaks it. "mixed": one
// lattice of spacing (mean particle volume / 0.40)^(1/3), species a random permutation of the exact
// counts, then pushed apart (relaxOverlaps). The lid starts 0.1 r_min above the highest particle,
// at rest; the bed and the lid settle under gravity and the (ramped) load.
#pragma once
#include <string>

#include "scene.hpp"

namespace dem {

struct SceneSetup;

/// Where the shear cell's pieces are (SceneSetup::shear).
struct ShearLayout {
  int n_bed = 0;                 ///< particles with gid < n_bed are the bed
  int floor_species = -1, lid_species = -1;
  int n_floor_beads = 0, n_lid_beads = 0;
  int floor_plane = -1, lid_plane = -1, side_walls[2] = {-1, -1};  ///< wall indices
  double area = 0;               ///< L W [m^2]
  double mold_radius = 0;        ///< r_b [m]
  double floor_surface = 0;      ///< top of the floor beads, 2 r_b (1 + 1e-4) [m]
  double lid_height0 = 0;        ///< initial lid plane height [m]
  double lid_mass = 0;           ///< M [kg]
  double lid_load = 0;           ///< W = M g + P A [N]
  double lid_speed = 0;          ///< U [m/s]
  double bed_mass = 0;           ///< [kg]
  double load_overlap = 0;       ///< predicted overlap under the full load / smallest radius [-]
};

/// The scene as the engine runs it: the bed species followed by the two bead species ([[pair]]
/// overrides with the wall hold for the beads too; the wall index is the last).
Scene withMoldSpecies(const Scene& s);

/// Geometry, particles, walls (out.domain, out.walls, out.init, out.shear, out.end_time).
void setupShearCell(const Scene& s, SceneSetup& out);

/// After the time step and skin are known: the lid body (out.params.bodies) and the refusals (lid
/// speed beyond the skin per step, a load that overlaps beyond the guard, a massless lid).
void finishShearCell(const Scene& s, SceneSetup& out);

}  // namespace dem

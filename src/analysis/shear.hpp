// The shear cell's measurements on one host state (no Kokkos; callers pass host-mirror data).
//
// Scene (Li 2005 sec. 7.3-7.4, figs 25-28): a pseudo-2-D slab, x streamwise and periodic with
// length L, y vertical (gravity -y), z across the gap of width W. A rough floor at y = 0 and a rough
// lid whose plane is at height H (it may move in y to let the bed dilate) driven at +x speed U.
//
// Which particles are analysed: ShearState::bed is an explicit mask, one entry per particle, non-zero
// for a bed particle. Floor and lid beads (extra species) must have bed = 0; every function below
// ignores them. bedMask() builds the usual mask "species < bed_species". A bed particle must be of
// species 0 or 1 (std::invalid_argument otherwise): the source's beds are binary, and IS is the
// concentration of one component. The "small species" is the one of the smaller radius; the caller
// passes its index (0 or 1), the other one is the "large" species.
//
// Volumes: a particle of radius r counts with weight r^3 in every average (its volume up to 4pi/3;
// equal densities, so also its mass), with 4pi/3 r^3 in the solid fraction.
#pragma once
#include <vector>

#include "analysis.hpp"

namespace dem {

/// The cell. length = L (periodic, x), width = W (gap, z), height = H (the lid plane above the floor
/// at y = 0), lid_speed = U (lid velocity along +x; may be 0 or negative).
struct ShearCellGeometry {
  double length = 0, width = 0, height = 0, lid_speed = 0;  ///< [m], [m], [m], [m/s]
};

/// One state; all arrays of equal length n (z and vx may be left empty where a function does not
/// need them: z only for the side view, vx only for the profiles).
struct ShearState {
  std::vector<double> x, y, z;    ///< centres [m]
  std::vector<double> vx;         ///< streamwise velocity [m/s]
  std::vector<double> radius;     ///< [m]
  std::vector<int> species;
  std::vector<char> bed;          ///< non-zero: a bed particle; zero: a floor/lid bead (ignored)
};

/// bed[i] = species[i] in [0, bed_species): the mask for a scene whose bed species come first.
std::vector<char> bedMask(const std::vector<int>& species, int bed_species);

// ---------------------------------------------------------------------------------------------
// 1. Height profiles.
//
// `bins` equal bins of height dy = H / bins on [0, H); a bed particle belongs to the bin of its
// centre (centres outside [0, H), e.g. a bead pushed above the lid plane, are counted in `outside`
// and enter nothing else). Per bin k:
//   u_k        = sum r^3 vx / sum r^3                        (volume-weighted streamwise velocity)
//   y_mean_k   = sum r^3 y / sum r^3                         (where u_k is measured; see ShearRate)
//   phi_k      = sum (4pi/3 r^3) / (L W dy)                  (solid fraction)
//   c_small_k  = sum_{small} r^3 / sum r^3
//   c_norm_k   = c_small_k / c_overall,  c_overall = the same ratio over all binned bed particles:
//                the "dimensionless concentration profiles of smaller beads versus height" of the
//                source's figs 25-27 (1 everywhere in a uniform mixture).
// Centre binning: phi_k gives a bin the whole volume of each sphere whose centre lies in it, not the
// part of the sphere inside the bin. It is exact on average over bins (the sum over bins is the
// total solid volume) but a bin of height dy comparable to the diameter d sees lattice-like
// layering as an error up to ~ d / dy (for a simple-cubic lattice of spacing a, |phi_k - pi/6| <=
// (pi/6) a / dy, exactly pi/6 when dy is a multiple of a). Use dy >= 2-3 large diameters for phi;
// the ratios u, c are unaffected by this choice. Empty bins: u, y_mean, c_small, c_norm NaN; phi 0.
// ---------------------------------------------------------------------------------------------
struct ShearProfiles {
  double height = 0, lid_speed = 0;  ///< H and U the profiles were taken with
  int small_species = 1;
  double c_overall = 0;              ///< volume concentration of the small species in the binned bed (NaN if empty)
  int outside = 0;                   ///< bed particles with centres outside [0, H)
  std::vector<double> y_mid;         ///< bin centres [m]
  std::vector<double> y_norm;        ///< y_mid / H
  std::vector<double> y_mean;        ///< volume-weighted mean centre height per bin [m]
  std::vector<int> count;            ///< particles per bin
  std::vector<double> u;             ///< [m/s]
  std::vector<double> u_norm;        ///< u / U (NaN when U = 0)
  std::vector<double> solid_fraction;
  std::vector<double> c_small;
  std::vector<double> c_norm;        ///< c_small / c_overall (NaN when c_overall = 0)
  int bins() const { return static_cast<int>(y_mid.size()); }
};

/// Throws std::invalid_argument naming the argument: bins < 1, length/width/height <= 0 or not
/// finite, small_species not 0 or 1, arrays of different lengths (x, y, vx, radius, species, bed;
/// z is not used), a bed particle of species other than 0 or 1.
ShearProfiles shearProfiles(const ShearState& state, const ShearCellGeometry& cell, int bins, int small_species);

/// Time average of profiles with the same number of bins and small species. Bins are matched by
/// index, i.e. at the same normalised height y/H while the lid rises and falls. Per bin, u, u_norm,
/// y_mean, c_small and c_norm are the means of their finite values over the profiles (a bin empty
/// in one sample does not poison the mean; NaN when empty in all); solid_fraction is the mean over
/// all profiles (0 counts); count the SUM over the profiles (particle samples in the bin); height,
/// lid_speed and c_overall are means, y_mid and y_norm those of the mean height; outside a sum.
/// y_mean is the mean of each sample's y_mean: with a moving lid, prefer y_norm for plotting.
/// Throws std::invalid_argument for an empty list or profiles that differ in bins or small species.
ShearProfiles averageShearProfiles(const std::vector<ShearProfiles>& profiles);

// ---------------------------------------------------------------------------------------------
// 2. Shear rate and shear band.
//
// Shear rate: the least-squares slope of u_k against y_mean_k (each non-empty bin one point, equal
// weights; y_mean rather than the bin centre so that a bin's velocity is paired with the height it
// was measured at, which makes a linear field come out exactly whatever the binning) over
//   rule 1: the bins with 0.1 <= u_k / U <= 0.9: the flowing part of the bed, away from the zone
//           locked to the lid and from the (nearly) static bottom; used when it gives >= 3 bins;
//   rule 2 (fallback, `fallback` = true): the bins whose centres lie in the central half of the
//           bed, H/4 <= y_mid <= 3H/4 (also used when U = 0).
// slope_se: the usual standard error sqrt( (sum of squared residuals / (n - 2)) / sum (y - ybar)^2 ).
// y_from, y_to: the lowest and highest y_mean of the fitted bins. ok = false (slope NaN) when the
// rule in use leaves fewer than 3 bins.
//
// Shear band: y10 and y90 are the lowest heights at which the piecewise-linear profile through the
// non-empty bins' (y_mean_k, u_k / U), scanned from the floor up, reaches 0.1 and 0.9; thickness =
// y90 - y10. NaN (each) when the profile never reaches the level, or already exceeds it in the
// lowest non-empty bin (the band then reaches into the floor's bins: the height is not measured),
// or U = 0.
// ---------------------------------------------------------------------------------------------
struct ShearRate {
  bool ok = false;
  bool fallback = false;       ///< rule 2 was used
  double slope = 0;            ///< du/dy [1/s]
  double slope_se = 0;         ///< its standard error [1/s]
  double y_from = 0, y_to = 0; ///< fitted range [m]
  int bins_used = 0;
  double y10 = 0, y90 = 0;     ///< [m]
  double band_thickness = 0;   ///< y90 - y10 [m]
};

ShearRate shearRate(const ShearProfiles& profiles);

// ---------------------------------------------------------------------------------------------
// 3. Segregation on the side view.
//
// IS: segregationStats() of src/analysis.hpp, the same definitions (normalised `is`, Li's `is_li`
// eq. 6.11 verbatim, `random_floor`, `min_particles`), on the (x, y) side view. Cells: squares of
// side s on x in [0, L) (periodic: centres are wrapped into it) and y from the floor up, edges at
// y = 0, s, 2s, ...; s = L / round(L / cell) (at least one column) so that the columns tile the
// periodic length exactly and no column is cut by the periodic boundary; s is `cell` up to that
// rounding. Rows: ceil(H / s - 1e-9); a top row cut by the lid plane holds fewer particles and
// counts only if it reaches min_particles. Bed particles with centres outside [0, H] are left out.
// segregationStats() places its cells at integer multiples of its cell size about the origin and
// uses drum_radius only to size that grid; it serves here as it is, given each particle at the
// centre of its box cell (the cell membership computed here) and a drum_radius that covers the box.
// The concentration of SegregationStats (c_mean, c_global) is that of species 0; `is` and `is_li`
// do not depend on which species is counted.
//
// Centre-of-mass ratio: com_ratio = y_small / y_large, y_s = sum_s r^3 y / sum_s r^3 over the same
// bed particles, heights from the floor: > 1 when the small species rides high (the source's dry
// initial loading, small on top), < 1 when it has percolated down (figs 25(a)-27(a)). NaN when a
// species is absent.
// ---------------------------------------------------------------------------------------------
struct ShearSegregation {
  SegregationStats cells;       ///< IS and friends on the side view
  double cell_side = 0;         ///< s [m]
  int columns = 0, rows = 0;
  double y_com_small = 0, y_com_large = 0;  ///< [m] (NaN when absent)
  double com_ratio = 0;
};

/// Throws std::invalid_argument naming the argument: cell <= 0, min_particles < 1, a bad geometry
/// or mask (as shearProfiles; vx and z are not used).
ShearSegregation shearSegregation(const ShearState& state, const ShearCellGeometry& cell_geometry,
                                  int small_species, double cell, int min_particles = 10);

}  // namespace dem

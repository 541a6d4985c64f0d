// Host-side analysis of a tumbler state (no Kokkos; callers pass host-mirror data).
// Frame: drum axis along z, centre x = y = 0, gravity along -y; the slab is projected along z.
#pragma once
#include <cstddef>
#include <vector>

namespace dem {

// ---------------------------------------------------------------------------------------------
// Intensity of segregation.
//
// Source: Li (2005) eq. 6.11 (transcript lines 1271-1279): "a mixing measure (IS), essentially the
// standard deviation of the concentration, calculated from multiple spot concentration
// measurements",  IS_Li = sqrt( sum_{i=1}^{N} (C_i - C_avg)^2 / (N - 1) ),  N = number of
// *useful* cells, C_i = concentration of one component in cell i, C_avg = concentration in the
// entire image. Li's IS is unnormalised (its maximum is sqrt(C_avg(1-C_avg)) ~ 0.5; tables 2-3
// report 0.16-0.41), so we also return it, with C_avg over all counted particles, as `is_li`.
//
// Our IS (`is`, returned by intensityOfSegregation) is eq. 6.11 normalised by its fully segregated
// value (Danckwerts' intensity):
//     IS = sqrt( (1/N) sum_i (C_i - Cbar)^2 / (Cbar (1 - Cbar)) ),   Cbar = (1/N) sum_i C_i,
// which lies in [0, 1] exactly (C_i in [0,1] gives sum C_i^2 <= sum C_i), equals 1 iff every
// counted cell holds one species only, and is unchanged when the labels are swapped (C -> 1-C).
//
// Cells: squares of side cell_size on the (x, y) cross-section with edges at integer multiples
// of cell_size (so x = 0 and y = 0 are always cell edges); a particle belongs to the cell of its
// centre. C_i is the *volume* concentration of species 0 (sum r^3 of species 0 / sum r^3): the
// 3D analogue of Li's pixel-area concentration. A cell is "useful" when it holds at least
// `min_particles` particles (default 10): cells cut by the free surface or the wall, and
// saltating particles, would otherwise add sampling noise.
//
// Finite-sample floor: for a random mixture a cell of n particles (equal volumes) has
// Var(C_i) = Cbar(1-Cbar)/n, so IS ~ sqrt(mean 1/n_eff) > 0 even when perfectly mixed;
// `random_floor` gives this value with the Kish effective count n_eff = (sum v)^2 / sum v^2.
// Use cells of several large diameters (the source's segregation_cells default: ~3) and compare IS
// against random_floor, not against 0.
// ---------------------------------------------------------------------------------------------
struct SegregationStats {
  double is = 0;            ///< normalised IS in [0, 1] (NaN when undefined: < 2 cells or one species)
  double is_li = 0;         ///< Li's eq. 6.11 verbatim (N-1, global C_avg)
  double c_mean = 0;        ///< Cbar, mean cell concentration of species 0
  double c_global = 0;      ///< C_avg, volume concentration of species 0 over counted particles
  int cells_used = 0;       ///< N
  double mean_particles_per_cell = 0;
  double random_floor = 0;  ///< expected IS of a random mixture with the same cell contents
};

SegregationStats segregationStats(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<double>& radius, const std::vector<int>& species,
                                  double drum_radius, double cell_size, int min_particles = 10);

/// The normalised IS of segregationStats (see above) [-].
double intensityOfSegregation(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& radius, const std::vector<int>& species,
                              double drum_radius, double cell_size, int min_particles = 10);

// ---------------------------------------------------------------------------------------------
// Kinetic energy  E_t = sum 1/2 m |v|^2,  E_r = sum 1/2 I |w|^2  [J]  (I = 2/5 m r^2 for a solid
// sphere). v and w are interleaved [n][3] arrays, as a host mirror of Particles::v / ::w stores
// them (LayoutRight), so `kineticEnergy(n, m.data(), I.data(), v.data(), w.data())` works on
// mirrors of either precision.
// ---------------------------------------------------------------------------------------------
struct KineticEnergy {
  double translational = 0;  ///< [J]
  double rotational = 0;     ///< [J]
  double total() const { return translational + rotational; }
};

template <class T>
KineticEnergy kineticEnergy(std::size_t n, const T* mass, const T* inertia, const T* v, const T* w) {
  KineticEnergy e;
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = double(v[3 * i]) * v[3 * i] + double(v[3 * i + 1]) * v[3 * i + 1] +
                      double(v[3 * i + 2]) * v[3 * i + 2];
    const double w2 = double(w[3 * i]) * w[3 * i] + double(w[3 * i + 1]) * w[3 * i + 1] +
                      double(w[3 * i + 2]) * w[3 * i + 2];
    e.translational += 0.5 * double(mass[i]) * v2;
    e.rotational += 0.5 * double(inertia[i]) * w2;
  }
  return e;
}
/// Mass 4/3 pi r^3 rho [kg] and solid-sphere moment of inertia 2/5 m r^2 [kg m^2].
double sphereMass(double radius, double density);
inline double sphereInertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

// ---------------------------------------------------------------------------------------------
// Dynamic angle of repose [deg] of the bed's free surface.
//
// Convention: angle = atan(slope) of the surface line y = a + slope x, positive when the surface
// rises to the right (+x). A drum turning counter-clockwise about +z (rpm > 0) carries the bed up
// on its right side, so it gives a positive angle; clockwise gives a negative one.
//
// Method: (1) surface extent [x_lo, x_hi] = the x-range of the particles inside the drum;
// (2) ~15 vertical bins across the middle 60 % of it (bin width >= one largest diameter, at least
// 3 bins); in each bin the particle with the highest top y + r gives the point (x, y + r), among
// the particles more than 1.5 largest diameters from the drum wall (a wet bed coats the wall with
// beads that ride over the top of the drum: they are not its surface);
// (3) least-squares line through those points; (4) bins whose residual exceeds two largest
// diameters (saltating particles) are dropped and the line refitted; (5) the extent is replaced by
// the chord where the line meets the drum wall (for beds above half full the widest level is not
// the surface) and steps 2-4 repeated. Returns NaN when fewer than 3 bins hold particles.
// ---------------------------------------------------------------------------------------------
double dynamicAngleOfRepose(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& radius, double drum_radius);

/// The fitted free surface behind dynamicAngleOfRepose: y = a + b x, and the chord [x_lo, x_hi]
/// where that line meets the drum wall (the particles' x-range when it does not); ok = false
/// where the angle would be NaN.
struct FreeSurface {
  bool ok = false;
  double a = 0, b = 0, x_lo = 0, x_hi = 0;
};
FreeSurface freeSurface(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& radius, double drum_radius);

}  // namespace dem

// Initial packing of the rotating tumbler (host only, no Kokkos).
//
// Geometry: drum axis along z, centre at x = y = 0, inner radius R = diameter/2, periodic depth
// z in [0, depth), gravity along -y. The settled bed is the circular segment below the free
// surface y = h, where h solves  A(h) = R^2 acos(-h/R) + h sqrt(R^2 - h^2) = fill_fraction pi R^2.
//
// Particle count: species s gets N_s = round(fraction_s * phi_settled * A(h) * depth / (4/3 pi r_s^3))
// with phi_settled = kSettledSolidFraction (0.58, a random loose packing).
//
// Placement (fast, deterministic, overlap-free by construction): space is tiled by boxes of
// L x L x Lz (L = k * 2 r_max (1+g), Lz = depth / floor(depth / L), so boxes tile the periodic
// depth exactly). Each species has a template: a simple-cubic or FCC lattice (whichever holds
// more) of nearest-neighbour spacing 2 r_s (1+g), kept a margin r_s + j + gap/2 inside the box.
// Every particle is jittered uniformly within a ball of radius j = (2 r_s g - gap)/2, so any two
// particles, in one box or in neighbouring boxes (also across z = 0 / depth), are >= `gap` apart,
// gap = kGapFraction * r_min (>= 1e-3 r_min as required). Boxes are filled bottom-up (random order
// within a row); a particle is kept only if it lies at least kWallClearance * r_min inside the
// drum wall. The lattice placement has solid fraction <= 0.52/(1+g)^3 = 0.47 (SC; ~0.32-0.40
// measured over the occupied segment, with wall and depth-quantisation losses), so the pile
// starts taller than the settled bed and settles under gravity in the run. Fill fractions up to
// ~0.6 fit (mixed a little more); larger ones raise std::invalid_argument.
//
// k (1..4) is chosen per call: the first layout that fits, trying for "blocks" the smallest box
// needing at most 15 % more room than the densest one, otherwise densest first.
//  initial = "blocks":     each box gets one species with probability proportional to that
//                          species' remaining volume: single-species blocks alternating at
//                          random, one particle when the sizes are equal, ~2-3 large diameters
//                          for unequal sizes (IS of the start ~0.4-0.6 on cells of 3 large
//                          diameters, far above a random mixture's). Not a random mixture.
//  initial = "segregated": vertical bands, species 0 leftmost, species 1 to its right, ...; the
//                          band edges x_k split the settled segment's area by cumulative volume
//                          fraction. Particles keep gap/2 from every interior band edge.
//  initial = "mixed":      a random mixture: the species of the particles are a random
//                          permutation of the exact counts N_s, laid onto the lowest sites (random
//                          order within a layer) of a face-centred cubic lattice whose site volume
//                          holds the mean particle volume at kRandomStartSolidFraction (0.40;
//                          cube stretched along z to a whole number of cubes over the depth, x and
//                          y scaled to keep its volume), each jittered uniformly by
//                          +-kRandomStartJitter (0.15) nearest-neighbour spacings per axis; the
//                          lattice is then pushed apart with the dynamics frozen (relaxOverlaps,
//                          src/relax_overlaps.hpp: at most kRandomStartMaxSweeps sweeps; ~20-70
//                          for 1.5e3-1e5 particles of size ratio 0.67-1, ~450 for ratio 0.25)
//                          until every surface gap is >= gap and every particle is >=
//                          kWallClearance r_min inside the wall. Site and species are drawn
//                          independently and the push-apart never looks at species, so each
//                          cell's composition is binomial (IS of the start at the random floor).
//                          The sites needed must lie within kRandomStartMaxRegion (0.9) of the
//                          drum cross-section (fill_fraction up to ~0.6).
//
// Throws std::invalid_argument on bad input or when the particles cannot fit in the drum.
#pragma once
#include <string>
#include <vector>

#include "scene.hpp"

namespace dem {

constexpr double kSettledSolidFraction = 0.58;  ///< phi of the settled bed used for the count [-]
constexpr double kLatticeGap = 0.04;            ///< g: lattice spacing 2r(1+g) [-]
constexpr double kGapFraction = 2e-3;           ///< minimum surface gap / r_min [-]
constexpr double kWallClearance = 0.02;         ///< minimum gap to the drum wall / r_min [-]
constexpr double kRandomStartSolidFraction = 0.40;  ///< "mixed": solid fraction of the random start [-]
constexpr double kRandomStartMaxRegion = 0.9;       ///< "mixed": largest start segment / drum area [-]
constexpr long kRandomStartMaxSweeps = 20000;       ///< "mixed": push-apart sweeps before giving up
constexpr double kRandomStartJitter = 0.15;         ///< "mixed": lattice jitter / spacing, per axis [-]

struct TumblerFill {
  std::vector<double> x, y, z;   ///< particle centres [m]
  std::vector<double> radius;    ///< [m]
  std::vector<int> species;      ///< species index
  double surface_height = 0;     ///< h of the settled bed's free surface [m]
  double bed_area = 0;           ///< settled bed cross-section A(h) [m^2]
  std::vector<double> band_edges;///< segregated: interior band edges x_k [m] (empty otherwise)
  long relax_sweeps = 0;         ///< mixed: push-apart sweeps the random start needed
  double min_gap = 0;            ///< guaranteed minimum surface gap between particles [m]
  double wall_clearance = 0;     ///< guaranteed minimum gap to the drum wall [m]
  std::size_t size() const { return x.size(); }
};

/// Area of the part of a circle of radius R below the chord y = h (|h| <= R) [m^2].
double circularSegmentArea(double R, double h);
/// The h with circularSegmentArea(R, h) = fraction * pi R^2 (bisection, 0 <= fraction <= 1).
double segmentHeightForFraction(double R, double fraction);
/// The particle count of each species that fillTumbler places (see the header comment).
std::vector<long> tumblerSpeciesCounts(const TumblerSpec& t, const std::vector<SpeciesSpec>& sp);

TumblerFill fillTumbler(const TumblerSpec& t, const std::vector<SpeciesSpec>& species,
                        unsigned long long seed);

}  // namespace dem

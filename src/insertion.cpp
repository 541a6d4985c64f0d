// Tumbler fill; the method and its guarantees are described in insertion.hpp.
#include "insertion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "relax_overlaps.hpp"

namespace dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Uniform double in [0, 1) from the top 53 raw bits (identical on every standard library).
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

struct Point { double x, y, z; };

/// Lattice template of one species in a box [0,Lx]x[0,Ly]x[0,Lz]: points a margin m inside the
/// faces, simple cubic (spacing s) or FCC (cube a = sqrt2 s, nearest neighbour s), the larger one,
/// centred in the box and sorted bottom-up.
std::vector<Point> makeTemplate(double s, double m, double Lx, double Ly, double Lz) {
  auto lattice = [&](double a, const std::vector<Point>& basis) {
    std::vector<Point> pts;
    const double eps = 1e-9 * a;
    const int nx = int(std::floor((Lx - 2 * m) / a)) + 1, ny = int(std::floor((Ly - 2 * m) / a)) + 1,
              nz = int(std::floor((Lz - 2 * m) / a)) + 1;
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        for (int k = 0; k <= nz; ++k)
          for (const Point& b : basis) {
            Point p{m + (i + b.x) * a, m + (j + b.y) * a, m + (k + b.z) * a};
            if (p.x <= Lx - m + eps && p.y <= Ly - m + eps && p.z <= Lz - m + eps) pts.push_back(p);
          }
    return pts;
  };
  std::vector<Point> sc = lattice(s, {{0, 0, 0}});
  std::vector<Point> fcc = lattice(std::sqrt(2.0) * s, {{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}});
  std::vector<Point> pts = fcc.size() > sc.size() ? fcc : sc;
  if (pts.empty()) return pts;
  // Centre the extent in the box (keeps the margins on opposite faces equal).
  Point lo = pts[0], hi = pts[0];
  for (const Point& p : pts) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Point shift{0.5 * (Lx - lo.x - hi.x), 0.5 * (Ly - lo.y - hi.y), 0.5 * (Lz - lo.z - hi.z)};
  for (Point& p : pts) p = {p.x + shift.x, p.y + shift.y, p.z + shift.z};
  std::stable_sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) {
    return a.y != b.y ? a.y < b.y : (a.x != b.x ? a.x < b.x : a.z < b.z);
  });
  return pts;
}

/// Area of the settled bed (segment below y = h) left of x = X, by the midpoint rule on the
/// column height min(h, sqrt(R^2-x^2)) + sqrt(R^2-x^2).
double bedAreaLeftOf(double R, double h, double X) {
  const int n = 4096;
  const double a = -R, b = std::min(std::max(X, -R), R), dx = (b - a) / n;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a + (i + 0.5) * dx, c = std::sqrt(std::max(0.0, R * R - x * x));
    area += std::max(0.0, std::min(h, c) + c) * dx;
  }
  return area;
}


/// initial = "mixed": species drawn per particle (a shuffled list of the exact counts) onto the
/// lowest sites of a jittered simple cubic lattice whose spacing holds the mean particle volume at
/// kRandomStartSolidFraction, then pushed apart (relaxOverlaps, dynamics frozen) until every gap
/// is >= `gap` and every particle >= `clear` inside the drum wall.
TumblerFill fillRandomMixture(const TumblerSpec& t, const std::vector<SpeciesSpec>& species,
                              unsigned long long seed, const std::vector<long>& count, TumblerFill out) {
  const double R = 0.5 * t.diameter, gap = out.min_gap, clear = out.wall_clearance;
  double solids = 0, r_max = 0;
  std::vector<int> label;
  for (std::size_t s = 0; s < species.size(); ++s) {
    solids += double(count[s]) * sphereVolume(species[s].radius);
    r_max = std::max(r_max, species[s].radius);
    label.insert(label.end(), std::size_t(std::max(0L, count[s])), int(s));
  }
  const std::size_t n = label.size();
  auto cannotFit = [&](const std::string& why) {
    std::ostringstream msg;
    msg << "cannot fit the bed: " << why << " (drum diameter " << t.diameter << " m, depth " << t.depth
        << " m, fill_fraction " << t.fill_fraction << "); lower fill_fraction or enlarge the drum";
    throw std::invalid_argument("fillTumbler: " + msg.str());
  };
  if (n == 0) return out;
  std::mt19937_64 rng(seed);
  for (std::size_t i = n; i > 1; --i) {  // Fisher-Yates (library-independent draws)
    const std::size_t j = std::min(i - 1, std::size_t(uniform01(rng) * double(i)));
    std::swap(label[i - 1], label[j]);
  }
  // Lattice: face-centred cubic, nearest-neighbour spacing a (cube side c = sqrt2 a, 4 sites per
  // cube, the cube stretched along z to tile the depth), sites a clearance inside the wall for the
  // largest particle; the lowest n sites (random order within a layer) get the labels.
  // The cube side along z is depth / nz (nz = the nearest whole number of cubes, >= 1) and the
  // sides in x and y are scaled so that the cube volume, hence the solid fraction, is kept.
  const double a0 = std::cbrt(std::sqrt(2.0) * solids / double(n) / kRandomStartSolidFraction);
  const double c0 = std::sqrt(2.0) * a0;
  const int nz = std::max(1, int(std::lround(t.depth / c0)));
  const double cz = t.depth / nz, c = std::sqrt(c0 * c0 * c0 / cz), a = c / std::sqrt(2.0), az = cz / std::sqrt(2.0);
  const double rc = R - clear - r_max - kRandomStartJitter * a * std::sqrt(2.0);
  const int m = int(std::ceil(R / c)) + 1;
  struct Site { int j; double key, x, y, z; };
  std::vector<Site> sites;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i)
      for (int k = 0; k < nz; ++k)
        for (const auto& b : basis) {
          const double x = (i + b[0]) * c, y = (j + b[1]) * c;
          if (x * x + y * y <= rc * rc) sites.push_back({2 * j + int(2 * b[1]), uniform01(rng), x, y, (k + b[2] + 0.25) * cz});
        }
  if (sites.size() < n || double(n) > kRandomStartMaxRegion * double(sites.size()) / (kPi * rc * rc) * (kPi * R * R))
    cannotFit("the random mixed start needs " + std::to_string(n) + " lattice sites at solid fraction " +
              std::to_string(kRandomStartSolidFraction) + ", more than " + std::to_string(kRandomStartMaxRegion) +
              " of the drum cross-section holds");
  std::stable_sort(sites.begin(), sites.end(),
                   [](const Site& p, const Site& q) { return p.j != q.j ? p.j < q.j : p.key < q.key; });
  // The n lowest sites, then in lattice order (memory locality for the push-apart; the species
  // were shuffled independently of the sites).
  sites.resize(n);
  std::stable_sort(sites.begin(), sites.end(), [](const Site& p, const Site& q) {
    return p.j != q.j ? p.j < q.j : (p.x != q.x ? p.x < q.x : p.z < q.z);
  });
  std::vector<double> x(3 * n), radius(n);
  for (std::size_t i = 0; i < n; ++i) {
    radius[i] = species[std::size_t(label[i])].radius;
    x[3 * i] = sites[i].x + kRandomStartJitter * a * (2 * uniform01(rng) - 1);
    x[3 * i + 1] = sites[i].y + kRandomStartJitter * a * (2 * uniform01(rng) - 1);
    x[3 * i + 2] = sites[i].z + kRandomStartJitter * az * (2 * uniform01(rng) - 1);
  }
  Domain dom;
  for (int k = 0; k < 2; ++k) dom.lo[k] = -R - 2 * r_max, dom.hi[k] = R + 2 * r_max;
  dom.lo[2] = 0, dom.hi[2] = t.depth, dom.periodic[2] = true;
  WallSet walls;
  walls.has_drum = true;
  walls.drum = DrumWall{0.0, 0.0, R, real(0)};
  RelaxSpec rs;
  rs.target = 0;
  rs.pad = gap;
  rs.wall_pad = clear;
  rs.max_iterations = kRandomStartMaxSweeps;
  const RelaxResult rr = relaxOverlaps(x, radius, dom, walls, rs);
  if (!rr.converged)
    cannotFit("the random mixed start still overlaps after " + std::to_string(rr.iterations) +
              " push-apart sweeps (largest overlap " + std::to_string(rr.final_fraction) + " x the smaller radius)");
  out.relax_sweeps = rr.iterations;
  for (std::size_t i = 0; i < n; ++i) {
    out.x.push_back(x[3 * i]);
    out.y.push_back(x[3 * i + 1]);
    out.z.push_back(std::min(std::max(x[3 * i + 2], 0.0), std::nextafter(t.depth, 0.0)));
    out.radius.push_back(radius[i]);
    out.species.push_back(label[i]);
  }
  return out;
}

}  // namespace

double circularSegmentArea(double R, double h) {
  h = std::min(std::max(h, -R), R);
  return R * R * std::acos(-h / R) + h * std::sqrt(std::max(0.0, R * R - h * h));
}

double segmentHeightForFraction(double R, double fraction) {
  const double target = fraction * kPi * R * R;
  double lo = -R, hi = R;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * R; ++it) {
    const double mid = 0.5 * (lo + hi);
    (circularSegmentArea(R, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<long> tumblerSpeciesCounts(const TumblerSpec& t, const std::vector<SpeciesSpec>& sp) {
  const double R = 0.5 * t.diameter;
  const double bed_volume = circularSegmentArea(R, segmentHeightForFraction(R, t.fill_fraction)) * t.depth;
  std::vector<long> n;
  for (const SpeciesSpec& s : sp)
    n.push_back(std::lround(s.fraction * kSettledSolidFraction * bed_volume / sphereVolume(s.radius)));
  return n;
}

TumblerFill fillTumbler(const TumblerSpec& t, const std::vector<SpeciesSpec>& species,
                        unsigned long long seed) {
  auto fail = [](const std::string& msg) { throw std::invalid_argument("fillTumbler: " + msg); };
  // ---- validation
  if (!(t.diameter > 0) || !(t.depth > 0)) fail("tumbler.diameter and tumbler.depth must be > 0");
  if (!(t.fill_fraction > 0 && t.fill_fraction < 1)) fail("tumbler.fill_fraction must be in (0, 1)");
  if (t.initial != "segregated" && t.initial != "mixed" && t.initial != "blocks")
    fail("tumbler.initial = \"" + t.initial + "\"; allowed: \"segregated\", \"mixed\", \"blocks\"");
  if (species.empty()) fail("no species");
  double fsum = 0, r_min = 1e300, r_max = 0;
  for (const SpeciesSpec& s : species) {
    if (!(s.radius > 0)) fail("species '" + s.name + "' radius must be > 0");
    if (!(s.fraction >= 0)) fail("species '" + s.name + "' fraction must be >= 0");
    fsum += s.fraction;
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
  }
  if (std::abs(fsum - 1.0) > 1e-6) fail("species fractions sum to " + std::to_string(fsum) + ", not 1");

  const double R = 0.5 * t.diameter;
  const double gap = kGapFraction * r_min, clear = kWallClearance * r_min;
  const double s_max = 2 * r_max * (1 + kLatticeGap);  // nearest-neighbour spacing of the largest
  if (t.depth < s_max)
    fail("depth " + std::to_string(t.depth) + " m is below one lattice spacing of the largest particle (" +
         std::to_string(s_max) + " m)");

  TumblerFill out;
  out.surface_height = segmentHeightForFraction(R, t.fill_fraction);
  out.bed_area = circularSegmentArea(R, out.surface_height);
  out.min_gap = gap;
  out.wall_clearance = clear;
  const std::vector<long> count = tumblerSpeciesCounts(t, species);
  const std::size_t ns = species.size();
  if (t.initial == "mixed") return fillRandomMixture(t, species, seed, count, out);

  // ---- box sizes k = 1..4 largest spacings, each with its per-species templates
  struct Layout { double L, Lz; std::vector<std::vector<Point>> tmpl; double volume; };
  auto layout = [&](int k) {
    Layout lay;
    lay.L = k * s_max * (1 + 1e-12);
    lay.Lz = t.depth / std::max(1.0, std::floor(t.depth / lay.L));
    lay.volume = 0;  // region volume the templates need for all particles
    for (std::size_t s = 0; s < ns; ++s) {
      const double r = species[s].radius, jit = 0.5 * (2 * r * kLatticeGap - gap);
      lay.tmpl.push_back(makeTemplate(2 * r * (1 + kLatticeGap), r + jit + 0.5 * gap, lay.L, lay.L, lay.Lz));
      const double phi = lay.tmpl[s].size() * sphereVolume(r) / (lay.L * lay.L * lay.Lz);
      lay.volume += count[s] > 0 ? (phi > 0 ? count[s] * sphereVolume(r) / phi : 1e300) : 0;
    }
    return lay;
  };
  std::vector<Layout> lays;
  for (int k = 1; k <= 4; ++k) lays.push_back(layout(k));
  // Try order. Blocks: the smallest box (finest interleaving) needing at most 15 % more room than
  // the densest, then the rest by density. Segregated: by density. The first that fits wins.
  std::vector<std::size_t> order{0, 1, 2, 3};
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t p, std::size_t q) { return lays[p].volume < lays[q].volume; });
  if (t.initial == "blocks") {
    const double best = lays[order[0]].volume;
    for (std::size_t k = 0; k < lays.size(); ++k)
      if (lays[k].volume <= 1.15 * best) {
        order.erase(std::find(order.begin(), order.end(), k));
        order.insert(order.begin(), k);
        break;
      }
  }

  // ---- bands: [edges[b], edges[b+1]] in x per band; blocks = one band holding every species
  std::vector<double> edges{-R};
  if (t.initial == "segregated") {
    double cum = 0;
    for (std::size_t s = 0; s + 1 < ns; ++s) {
      cum += species[s].fraction;
      double lo = -R, hi = R;  // bisection on the bed area left of X
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (bedAreaLeftOf(R, out.surface_height, mid) < cum * out.bed_area ? lo : hi) = mid;
      }
      edges.push_back(0.5 * (lo + hi));
      out.band_edges.push_back(edges.back());
    }
  }
  edges.push_back(R);
  const std::size_t nbands = edges.size() - 1;

  // ---- placement with one layout; returns the particles still unplaced per species
  auto place = [&](const Layout& lay, TumblerFill& f) {
    std::mt19937_64 rng(seed);
    std::vector<long> left(count.begin(), count.end());
    const int nbz = int(std::lround(t.depth / lay.Lz));
    for (std::size_t b = 0; b < nbands; ++b) {
      const double xa = edges[b], xb = edges[b + 1];
      const bool inner_lo = b > 0, inner_hi = b + 1 < nbands;
      // Boxes of this band, bottom-up, random order within a row.
      const int nbx = int(std::ceil((xb - xa) / lay.L)), nby = int(std::ceil(2 * R / lay.L));
      struct Box { int i, j, k; double key; };
      std::vector<Box> boxes;
      for (int j = 0; j < nby; ++j)
        for (int i = 0; i < nbx; ++i)
          for (int k = 0; k < nbz; ++k) boxes.push_back({i, j, k, uniform01(rng)});
      std::stable_sort(boxes.begin(), boxes.end(),
                       [](const Box& p, const Box& q) { return p.j != q.j ? p.j < q.j : p.key < q.key; });
      for (const Box& box : boxes) {
        // Species of this box: the band's own (segregated) or by remaining volume (blocks).
        std::size_t s = b;
        if (nbands == 1) {
          double total = 0;
          for (std::size_t q = 0; q < ns; ++q) total += left[q] * sphereVolume(species[q].radius);
          if (total <= 0) break;
          double u = uniform01(rng) * total;
          for (s = 0; s + 1 < ns; ++s) {
            u -= left[s] * sphereVolume(species[s].radius);
            if (u < 0 && left[s] > 0) break;
          }
          while (left[s] == 0) --s;  // guards round-off at the top of the cumulative sum
        }
        if (left[s] == 0) break;
        const double r = species[s].radius, jit = 0.5 * (2 * r * kLatticeGap - gap);
        const double ox = xa + box.i * lay.L, oy = -R + box.j * lay.L, oz = box.k * lay.Lz;
        for (const Point& p : lay.tmpl[s]) {
          // Jitter uniform in a ball of radius jit (a cube would let diagonal FCC neighbours
          // approach by 2 sqrt2 jit): every pair then approaches by at most 2 jit.
          double jx, jy, jz;
          do {
            jx = 2 * uniform01(rng) - 1, jy = 2 * uniform01(rng) - 1, jz = 2 * uniform01(rng) - 1;
          } while (jx * jx + jy * jy + jz * jz > 1);
          const double x = ox + p.x + jit * jx, y = oy + p.y + jit * jy, z = oz + p.z + jit * jz;
          if (std::sqrt(x * x + y * y) > R - clear - r) continue;
          if (inner_lo && x - r < xa + 0.5 * gap) continue;
          if (inner_hi && x + r > xb - 0.5 * gap) continue;
          f.x.push_back(x);
          f.y.push_back(y);
          f.z.push_back(std::min(std::max(z, 0.0), std::nextafter(t.depth, 0.0)));
          f.radius.push_back(r);
          f.species.push_back(int(s));
          if (--left[s] == 0) break;
        }
      }
    }
    return left;
  };

  std::vector<long> left;  // of the attempt that came closest, for the message
  long fewest = -1;
  for (std::size_t k : order) {
    TumblerFill f = out;
    const std::vector<long> l = place(lays[k], f);
    const long unplaced = std::accumulate(l.begin(), l.end(), 0L);
    if (unplaced == 0) return f;
    if (fewest < 0 || unplaced < fewest) fewest = unplaced, left = l;
  }
  for (std::size_t s = 0; s < ns; ++s)
    if (left[s] > 0) {
      std::ostringstream msg;
      msg << "cannot fit the bed: " << left[s] << " of " << count[s] << " particles of species '"
          << species[s].name << "' (radius " << species[s].radius << " m) did not fit in the drum (diameter "
          << t.diameter << " m, depth " << t.depth << " m, fill_fraction " << t.fill_fraction
          << "; the lattice start needs roughly fill_fraction <= 0.6); lower fill_fraction or enlarge the drum";
      fail(msg.str());
    }
  return out;  // unreachable
}

}  // namespace dem

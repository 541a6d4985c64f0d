#include "scene/shear_cell_setup.hpp"
#include "model/model_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "relax_overlaps.hpp"
#include "setup_scene.hpp"

namespace dem {
namespace {

constexpr double kBedSolidFraction = 0.58;   // settled bulk solid fraction for the particle count
constexpr double kLatticeGap = 0.04;         // lattice spacing 2 r (1 + g)
constexpr double kMixedSolidFraction = 0.40; // "mixed": solid fraction of the start lattice
constexpr double kBeadGap = 1e-4;            // bead centre at r_b (1 + gap) from its plane
constexpr double kBeadSpacing = 1e-3;        // beads keep 2 r_b (1 + this) apart, r_b this from side walls
constexpr long kTriesPerBead = 2000;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// Deterministic uniform numbers in [0, 1) (splitmix64): the same on every platform.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[size_t(next() % i)]);
  }
};

/// Random sequential adsorption of bead centres (x, z) on [0, L) x [zlo, zhi] (see the header).
/// `clearance`: the bare strip along each side wall (no bead surface closer to it).
std::vector<std::array<double, 2>> moldPattern(const Scene& s, double rb, double clearance, Rng& rng) {
  const ShearCellSpec& c = s.shear;
  const bool pz = c.side_walls == "periodic";
  const double L = c.length, W = c.width;
  const double zlo = pz ? 0.0 : rb * (1 + kBeadSpacing) + clearance, zhi = pz ? W : W - zlo;
  if (!(zhi >= zlo))
    throw SceneError(s.source + ": key 'shear_cell.width': value " + num(W) + " m is not allowed: the floor and lid "
                     "beads (radius " + num(rb) + " m) with a bare strip of " + num(clearance) +
                     " m along each side wall do not fit; widen the gap or lower shear_cell.mold_radius");
  const double strip = pz ? W : zhi - zlo + 2 * rb;  // the width the beads may cover
  const long target = std::max(1L, long(std::llround(c.mold_coverage * L * strip / (M_PI * rb * rb))));
  const double dmin = 2 * rb * (1 + kBeadSpacing);
  const int gx = std::max(1, int(L / dmin)), gz = std::max(1, int(W / dmin));
  std::vector<std::vector<int>> grid(size_t(gx) * size_t(gz));
  std::vector<std::array<double, 2>> out;
  auto cellOf = [&](double x, double z, int& ix, int& iz) {
    ix = std::min(gx - 1, int(x / L * gx));
    iz = std::min(gz - 1, std::max(0, int(z / W * gz)));
  };
  long tries = 0;
  while (long(out.size()) < target) {
    if (++tries > kTriesPerBead * std::max(1L, target))
      throw SceneError(s.source + ": key 'shear_cell.mold_coverage': value " + num(c.mold_coverage) +
                       " is not allowed: the mold step placed only " + std::to_string(out.size()) + " of " +
                       std::to_string(target) + " beads of radius " + num(rb) +
                       " m; lower mold_coverage, or widen the cell (random sequential adsorption jams near 0.547, "
                       "fewer fit next to side walls)");
    const double x = rng.uniform() * L, z = zlo + rng.uniform() * (zhi - zlo);
    int ix, iz;
    cellOf(x, z, ix, iz);
    bool ok = true;
    for (int dx = -1; dx <= 1 && ok; ++dx)
      for (int dz = -1; dz <= 1 && ok; ++dz) {
        int jx = ix + dx, jz = iz + dz;
        if (jx < 0 || jx >= gx) jx = (jx + gx) % gx;  // periodic along x
        if (jz < 0 || jz >= gz) {
          if (!pz) continue;
          jz = (jz + gz) % gz;
        }
        for (int k : grid[size_t(jx) * size_t(gz) + size_t(jz)]) {
          double ddx = std::abs(out[size_t(k)][0] - x), ddz = std::abs(out[size_t(k)][1] - z);
          ddx = std::min(ddx, L - ddx);
          if (pz) ddz = std::min(ddz, W - ddz);
          if (ddx * ddx + ddz * ddz < dmin * dmin) { ok = false; break; }
        }
      }
    if (!ok) continue;
    grid[size_t(ix) * size_t(gz) + size_t(iz)].push_back(int(out.size()));
    out.push_back({x, z});
  }
  return out;
}

void addParticle(InitialState& st, double x, double y, double z, double r, double rho, int species) {
  st.x.insert(st.x.end(), {x, y, z});
  st.v.insert(st.v.end(), {0.0, 0.0, 0.0});
  st.w.insert(st.w.end(), {0.0, 0.0, 0.0});
  st.radius.push_back(r);
  st.density.push_back(rho);
  st.species.push_back(species);
}

/// Lattice sites along one axis: count and spacing for spheres of radius r and minimum spacing a,
/// on [0, len) periodic, or between walls at 0 and len (centres r (1 + 1e-3) inside).
struct Axis {
  int n;
  double first, step;
};
Axis axisSites(double len, double r, double a, bool periodic) {
  if (periodic) {
    const int n = std::max(1, int(std::floor(len / a)));
    return {n, 0.5 * len / n, len / n};
  }
  const double lo = r * (1 + kBeadSpacing), usable = len - 2 * lo;
  const int n = usable < 0 ? 0 : int(std::floor(usable / a)) + 1;
  return {n, n == 1 ? 0.5 * len : lo, n > 1 ? usable / (n - 1) : 0.0};
}

}  // namespace

Scene withMoldSpecies(const Scene& s) {
  Scene e = s;
  double rho = 0;
  for (const auto& sp : s.species) rho = std::max(rho, sp.density);
  for (const char* name : {"floor beads", "lid beads"}) {
    SpeciesSpec b;
    b.name = name;
    b.radius = s.shear.mold_radius;
    b.density = rho;
    b.youngs_modulus = s.wall.youngs_modulus;
    b.poisson_ratio = s.wall.poisson_ratio;
    b.friction = s.wall.friction;
    b.yield_stress = s.wall.yield_stress;
    b.fraction = 0;
    b.wet = s.wall.wet;
    b.contact_angle_deg = s.wall.contact_angle_deg;
    b.surface_energy = s.wall.surface_energy;
    b.hamaker = s.wall.hamaker;
    b.rolling_friction = s.wall.rolling_friction;
    b.rolling_damping = s.wall.rolling_damping;
    e.species.push_back(b);
  }
  // [[pair]]: the wall index moves past the beads, which are wall material: a (species, wall)
  // override also holds for that species against the floor and lid beads.
  const int ns = int(s.species.size()), wall = int(e.species.size());
  e.pairs.clear();
  for (PairSpec p : s.pairs) {
    if (p.b != ns) {
      e.pairs.push_back(p);
      continue;
    }
    for (const int w : {ns, ns + 1, wall}) {
      p.b = w;
      e.pairs.push_back(p);
    }
  }
  return e;
}

void setupShearCell(const Scene& s, SceneSetup& out) {
  const ShearCellSpec& c = s.shear;
  ShearLayout& lay = out.shear;
  const int ns = int(s.species.size());
  const bool pz = c.side_walls == "periodic";
  const double L = c.length, W = c.width, rb = c.mold_radius;
  double rmin = 1e300, rmax = 0;
  for (const auto& sp : s.species) { rmin = std::min(rmin, sp.radius); rmax = std::max(rmax, sp.radius); }
  if (rb < rmin)
    throw SceneError(s.source + ": key 'shear_cell.mold_radius': value " + num(rb) +
                     " m is not allowed: the floor and lid beads must be at least as large as the smallest particle "
                     "(radius " + num(rmin) + " m); a mold thinner than a particle does not grip the bed");
  if (c.mold_coverage > 0.5)
    throw SceneError(s.source + ": key 'shear_cell.mold_coverage': value " + num(c.mold_coverage) +
                     " is not allowed: must be <= 0.5 (the beads are placed by random sequential adsorption, which "
                     "jams near 0.547)");
  lay.n_bed = 0;
  lay.floor_species = ns;
  lay.lid_species = ns + 1;
  lay.area = L * W;
  lay.mold_radius = rb;
  lay.lid_speed = c.lid_speed;
  const double bead_y = rb * (1 + kBeadGap);
  lay.floor_surface = 2 * bead_y;

  // The bed.
  InitialState& st = out.init;
  Rng rng(s.run.seed * 0x100000001B3ull + 17);
  std::vector<long> count(static_cast<size_t>(ns));
  for (int k = 0; k < ns; ++k) {
    const SpeciesSpec& sp = s.species[size_t(k)];
    count[size_t(k)] = long(std::llround(sp.fraction * kBedSolidFraction * L * W * c.bed_height /
                                         (4.0 / 3.0 * M_PI * std::pow(sp.radius, 3))));
  }
  const double gap = 0.1 * rmin;
  double y_top = lay.floor_surface;  // highest particle top so far
  if (c.initial == "layered") {
    std::vector<int> order(static_cast<size_t>(ns));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return s.species[size_t(a)].radius > s.species[size_t(b)].radius; });
    double y0 = lay.floor_surface + gap;
    for (int k : order) {
      const SpeciesSpec& sp = s.species[size_t(k)];
      const double r = sp.radius, a = 2 * r * (1 + kLatticeGap);
      const Axis ax = axisSites(L, r, a, true), az = axisSites(W, r, a, pz);
      if (az.n < 1) throw SceneError(s.source + ": key 'shear_cell.width': the gap is narrower than a particle");
      const double q = 0.25 * (std::min(ax.step, a) - 2 * r);  // jitter bound (x, y)
      // Face-centred cubic stacking of square layers: every other layer shifted by half a site in
      // x and z into the hollows of the one below, at the height that keeps neighbours a apart.
      // (A simple-cubic stack has square windows of 0.47 d: at size ratio 1/3 the small beads
      // rained through the large layer while the loose pile settled, dry but not wet, so dry and
      // wet beds started differently; the FCC windows between layers are 0.15 d.)
      const bool shift_z = pz || az.n > 1;
      const double hx = 0.5 * ax.step, hz = shift_z ? 0.5 * az.step : 0.0;
      const double h = std::max(0.5 * a, std::sqrt(std::max(0.0, a * a - hx * hx - hz * hz)));
      long left = count[size_t(k)];
      for (int layer = 0; left > 0; ++layer) {
        const bool odd = layer % 2 == 1;
        std::vector<std::array<double, 2>> sites;
        const int nz = odd && shift_z && !pz ? az.n - 1 : az.n;
        for (int i = 0; i < ax.n; ++i)
          for (int j = 0; j < nz; ++j)
            sites.push_back({std::fmod(ax.first + i * ax.step + (odd ? hx : 0.0), L),
                             std::fmod(az.first + j * az.step + (odd ? hz : 0.0), pz ? W : 2 * W)});
        rng.shuffle(sites);
        const double y = y0 + r + q + layer * h;
        for (const auto& p : sites) {
          if (left == 0) break;
          const double jx = (2 * rng.uniform() - 1) * q, jy = (2 * rng.uniform() - 1) * q;
          addParticle(st, p[0] + jx, y + jy, p[1], r, sp.density, k);
          y_top = std::max(y_top, y + jy + r);
          --left;
        }
        if (left == 0) y0 = y + r + q + gap;
      }
    }
  } else {  // mixed
    std::vector<int> kinds;
    double vol = 0;
    for (int k = 0; k < ns; ++k) {
      kinds.insert(kinds.end(), size_t(count[size_t(k)]), k);
      vol += double(count[size_t(k)]) * 4.0 / 3.0 * M_PI * std::pow(s.species[size_t(k)].radius, 3);
    }
    rng.shuffle(kinds);
    const double a = std::cbrt(vol / std::max<size_t>(1, kinds.size()) / kMixedSolidFraction);
    const Axis ax = axisSites(L, rmax, a, true), az = axisSites(W, rmax, a, pz);
    if (az.n < 1) throw SceneError(s.source + ": key 'shear_cell.width': the gap is narrower than a particle");
    size_t q = 0;
    for (int layer = 0; q < kinds.size(); ++layer)
      for (int i = 0; i < ax.n && q < kinds.size(); ++i)
        for (int j = 0; j < az.n && q < kinds.size(); ++j, ++q) {
          const SpeciesSpec& sp = s.species[size_t(kinds[q])];
          addParticle(st, ax.first + i * ax.step + 0.1 * a * (rng.uniform() - 0.5),
                      lay.floor_surface + gap + rmax + layer * a, az.first + j * az.step, sp.radius, sp.density,
                      kinds[q]);
        }
    Domain dom;
    dom.lo[0] = 0; dom.hi[0] = L; dom.periodic[0] = true;
    dom.lo[1] = 0; dom.hi[1] = 1e300;
    dom.lo[2] = 0; dom.hi[2] = W; dom.periodic[2] = pz;
    WallSet w;
    w.planes[w.n_planes++] = PlaneWall{{0, lay.floor_surface, 0}, {0, 1, 0}, {0, 0, 0}};
    if (!pz) {
      w.planes[w.n_planes++] = PlaneWall{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
      w.planes[w.n_planes++] = PlaneWall{{0, 0, W}, {0, 0, -1}, {0, 0, 0}};
    }
    RelaxSpec rs;
    rs.target = 0.0;
    rs.pad = gap;
    rs.wall_pad = gap;
    rs.max_iterations = 20000;
    const RelaxResult rr = relaxOverlaps(st.x, st.radius, dom, w, rs);
    if (!rr.converged)
      throw SceneError(s.source + ": key 'shear_cell.initial': value \"mixed\": the random start could not be "
                       "pushed apart in " + std::to_string(rs.max_iterations) + " sweeps (largest overlap " +
                       num(rr.final_fraction) + " x the smaller radius); use \"layered\"");
    out.notes.push_back("shear cell: mixed start pushed apart in " + std::to_string(rr.iterations) + " sweeps");
    for (size_t i = 0; i < st.radius.size(); ++i) y_top = std::max(y_top, st.x[3 * i + 1] + st.radius[i]);
  }
  lay.n_bed = int(st.radius.size());
  for (int i = 0; i < lay.n_bed; ++i) lay.bed_mass += 4.0 / 3.0 * M_PI * std::pow(st.radius[size_t(i)], 3) * st.density[size_t(i)];

  // The floor and the lid (the mold step), species ns and ns + 1.
  double rho_b = 0;
  for (const auto& sp : s.species) rho_b = std::max(rho_b, sp.density);
  Rng floor_rng(s.run.seed * 0x100000001B3ull + 101), lid_rng(s.run.seed * 0x100000001B3ull + 202);
  // Along a side wall the beads leave a bare strip of 1.1 smallest diameters: a bead closer to the
  // wall than a particle's diameter makes a wedge with it in which the moving lid locks a particle
  // against the wall (measured: the contact overlap then grows with the lid's travel, whatever the
  // stiffness, until the guard stops the run).
  const double clearance = pz ? 0.0 : 1.1 * 2 * rmin;
  const auto floor_beads = moldPattern(s, rb, clearance, floor_rng);
  for (const auto& p : floor_beads) addParticle(st, p[0], bead_y, p[1], rb, rho_b, lay.floor_species);
  lay.lid_height0 = y_top + gap + 2 * bead_y;
  const auto lid_beads = moldPattern(s, rb, clearance, lid_rng);
  for (const auto& p : lid_beads) addParticle(st, p[0], lay.lid_height0 - bead_y, p[1], rb, rho_b, lay.lid_species);
  lay.n_floor_beads = int(floor_beads.size());
  lay.n_lid_beads = int(lid_beads.size());

  // Domain and walls: x periodic, the floor plane, the lid plane, the side walls (or periodic z).
  out.domain.lo[0] = 0; out.domain.hi[0] = L; out.domain.periodic[0] = true;
  out.domain.lo[1] = -2 * rb;
  out.domain.hi[1] = lay.lid_height0 + std::max(lay.lid_height0, 20 * rmax);
  out.domain.lo[2] = 0; out.domain.hi[2] = W; out.domain.periodic[2] = pz;
  WallSet& w = out.walls;
  lay.floor_plane = w.n_planes;
  w.planes[w.n_planes++] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  lay.lid_plane = w.n_planes;
  w.planes[w.n_planes++] = PlaneWall{{0, lay.lid_height0, 0}, {0, -1, 0}, {0, 0, 0}};
  if (!pz) {
    lay.side_walls[0] = w.n_planes;
    w.planes[w.n_planes++] = PlaneWall{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
    lay.side_walls[1] = w.n_planes;
    w.planes[w.n_planes++] = PlaneWall{{0, 0, W}, {0, 0, -1}, {0, 0, 0}};
  }
  const double g = -s.run.gravity[1];
  lay.lid_mass = c.lid_mass_per_area * lay.area;
  lay.lid_load = lay.lid_mass * g + c.lid_pressure * lay.area;
  out.end_time = c.settle_time + (c.until_stationary ? c.max_duration : s.run.duration);
  out.notes.push_back("shear cell: " + std::to_string(lay.n_bed) + " bed particles, " +
                      std::to_string(lay.n_floor_beads) + " floor and " + std::to_string(lay.n_lid_beads) +
                      " lid beads of radius " + num(rb) + " m; lid at y = " + num(lay.lid_height0) + " m, mass " +
                      num(lay.lid_mass) + " kg, load " + num(lay.lid_load / lay.area) + " Pa, speed " +
                      num(lay.lid_speed) + " m/s");
}

void finishShearCell(const Scene& s, SceneSetup& out) {
  const ShearCellSpec& c = s.shear;
  ShearLayout& lay = out.shear;
  const double dt = out.params.dt, skin = out.params.skin;
  const std::string speed_key = c.rps > 0 ? "shear_cell.rps" : "shear_cell.lid_speed";
  if (c.lid_speed * dt > skin)
    throw SceneError(s.source + ": key '" + speed_key + "': the lid would move " + num(c.lid_speed * dt) +
                     " m per step (speed " + num(c.lid_speed) + " m/s x dt " + num(dt) +
                     " s), more than the neighbour skin " + num(skin) +
                     " m: contacts would be missed. Lower the speed, or lower run.dt_fraction / raise run.skin");
  if (!(lay.lid_mass > 0))
    throw SceneError(s.source + ": key 'shear_cell.lid_mass_per_area': value " + num(c.lid_mass_per_area) +
                     " is not allowed: the lid is a rigid body free along y and needs a mass > 0 kg/m^2 (the source's "
                     "2.0 kg ring on its annulus: 149 kg/m^2); add load with lid_pressure");
  // The deepest contact the full load makes: the pressure at the floor (lid load + bed weight)
  // carried by one contact per (2 r_max)^2 of area, on the softest, smallest pair (Hertz; beyond
  // yield, Thornton's plastic branch F = F_y + pi p_y R* (d - d_y)).
  const double g = -s.run.gravity[1];
  const double P = (lay.lid_load + lay.bed_mass * g) / lay.area;
  double rmin = 1e300, rmax = 0;
  for (const auto& sp : s.species) { rmin = std::min(rmin, sp.radius); rmax = std::max(rmax, sp.radius); }
  const double F = P * 4 * rmax * rmax;
  const Scene e = withMoldSpecies(s);
  double worst = 0;
  for (size_t a = 0; a < e.species.size(); ++a)
    for (size_t b = a; b < s.species.size(); ++b) {  // every pair with a bed particle
      const SpeciesSpec &A = e.species[a], &B = e.species[b];
      const double Es = 1.0 / ((1 - A.poisson_ratio * A.poisson_ratio) / A.youngs_modulus +
                               (1 - B.poisson_ratio * B.poisson_ratio) / B.youngs_modulus);
      const double Rs = A.radius * B.radius / (A.radius + B.radius);
      double d = std::pow(3 * F / (4 * Es * std::sqrt(Rs)), 2.0 / 3.0);
      double py = 0;
      if (plasticNormal(s)) {
        const double ya = A.yield_stress, yb = B.yield_stress;
        py = ya > 0 && yb > 0 ? std::min(ya, yb) : std::max(ya, yb);
        for (const PairSpec& p : e.pairs)  // a [[pair]] yield_stress replaces the rule
          if (p.yield_stress && p.a == int(a) && p.b == int(b)) py = *p.yield_stress;
      }
      if (py > 0) {
        const double dy = std::pow(M_PI * py / (2 * Es), 2) * Rs;
        const double Fy = 4.0 / 3.0 * Es * std::sqrt(Rs) * std::pow(dy, 1.5);
        if (F > Fy) d = dy + (F - Fy) / (M_PI * py * Rs);
      }
      worst = std::max(worst, d / std::min(A.radius, B.radius));
    }
  lay.load_overlap = worst;
  if (worst > out.params.max_overlap_fraction)
    throw SceneError(s.source + ": key '" + std::string(c.lid_pressure > 0 ? "shear_cell.lid_pressure" : "shear_cell.lid_mass_per_area") +
                     "': the load (" + num(P) + " Pa at the floor: lid " + num(lay.lid_load / lay.area) + " Pa + bed weight) would press contacts " +
                     num(worst) + " x the smaller radius deep, beyond the overlap guard's " +
                     num(out.params.max_overlap_fraction) + "; lower the load, or stiffen the particles (youngs_modulus, yield_stress)");
  BodyParams& b = out.params.bodies;
  b.motion.n_species = int(e.species.size());
  for (int k = 0; k < b.motion.n_species; ++k) b.motion.role[k] = kFree;
  b.motion.role[lay.floor_species] = kFixedBody;
  b.motion.role[lay.lid_species] = kLidBody;
  b.fixed_plane = lay.floor_plane;
  b.lid_plane = lay.lid_plane;
  b.side_walls[0] = lay.side_walls[0];
  b.side_walls[1] = lay.side_walls[1];
  b.lid_mass = lay.lid_mass;
  b.lid_load = lay.lid_load;
  b.lid_damping = c.lid_damping;
  b.load_ramp = c.load_ramp;
  b.lid_speed = c.lid_speed;
  b.shear_start = c.settle_time;
  b.speed_ramp = c.speed_ramp;
  b.approach_speed = c.approach_speed;
}

}  // namespace dem

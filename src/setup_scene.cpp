#include "setup_scene.hpp"
#include "model/model_space.hpp"

#include <algorithm>
#include <cmath>

#include "insertion.hpp"
#include "io/lammps_data.hpp"
#include "relax_overlaps.hpp"
#include "scene/probe_setup.hpp"

#include <cstdio>
#include <numeric>
#include <string>

namespace dem {

std::vector<PairMaterial> materialTable(const Scene& s) {
  const int ns = int(s.species.size());
  std::vector<BodyMaterial> body;
  for (const auto& sp : s.species) body.push_back({sp.youngs_modulus, sp.poisson_ratio, sp.friction, sp.yield_stress});
  body.push_back({s.wall.youngs_modulus, s.wall.poisson_ratio, s.wall.friction, s.wall.yield_stress});
  std::vector<PairMaterial> t(size_t(ns + 1) * (ns + 1));
  for (int a = 0; a <= ns; ++a)
    for (int b = 0; b <= ns; ++b) t[size_t(a) * (ns + 1) + b] = combine(body[a], body[b]);
  for (const PairSpec& p : s.pairs)  // [[pair]] overrides replace the combining rule, in both orders
    for (const size_t k : {size_t(p.a) * (ns + 1) + p.b, size_t(p.b) * (ns + 1) + p.a}) {
      if (p.friction) t[k].mu = real(*p.friction);
      if (p.yield_stress) t[k].yield_stress = real(*p.yield_stress);
    }
  if (!plasticNormal(s))
    for (auto& m : t) m.yield_stress = 0;
  return t;
}

namespace {

void setupImpact(const Scene& s, SceneSetup& out) {
  const ImpactSpec& im = s.impact;
  const SpeciesSpec& a = s.species.at(size_t(im.species));
  const double th = im.angle_deg * M_PI / 180.0;
  const double gap = 1e-6 * a.radius;  // start just out of contact
  InitialState& st = out.init;
  auto add = [&](const SpeciesSpec& sp, int species, double x, double y, double vx, double vy, double wz) {
    st.x.insert(st.x.end(), {x, y, 0.0});
    st.v.insert(st.v.end(), {vx, vy, 0.0});
    st.w.insert(st.w.end(), {0.0, 0.0, wz});
    st.radius.push_back(sp.radius);
    st.density.push_back(sp.density);
    st.species.push_back(species);
  };
  const double vx = im.speed * std::sin(th), vy = -im.speed * std::cos(th);
  double extent = 4 * a.radius + im.speed * s.run.duration;
  if (im.target == "plane") {
    add(a, im.species, 0.0, a.radius + gap, vx, vy, im.spin);
    out.walls.n_planes = 1;
    out.walls.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  } else {
    const SpeciesSpec& b = s.species.at(size_t(im.target_species));
    add(b, im.target_species, 0.0, 0.0, 0.0, 0.0, 0.0);
    add(a, im.species, 0.0, a.radius + b.radius + gap, vx, vy, im.spin);
    extent += 2 * b.radius;
  }
  for (int k = 0; k < 3; ++k) { out.domain.lo[k] = -extent; out.domain.hi[k] = extent; }
  out.end_time = s.run.duration;
}

/// The initial state from initial.lammps_data: atom type t is species t-1, ids kept for final.data.
void fromData(const Scene& s, SceneSetup& out) {
  const LammpsData& d = *s.data;
  InitialState& st = out.init;
  st.x = d.x;
  st.v = d.v;
  st.w = d.w;
  st.radius = d.radius;
  st.density = d.density;
  st.species.resize(d.size());
  for (size_t i = 0; i < d.size(); ++i) st.species[i] = d.type[i] - 1;
  out.ids = d.id;
}

std::string atomText(const LammpsData& d, size_t i) {
  char b[200];
  std::snprintf(b, sizeof b, "atom id %lld (x = %.9g, %.9g, %.9g m, radius %.6g m)", d.id[i], d.x[3 * i], d.x[3 * i + 1],
                d.x[3 * i + 2], d.radius[i]);
  return b;
}

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// The deepest particle-wall overlap accepted at load (index -1: none touches a wall).
struct WallMax {
  double overlap = 0, fraction = 0;
  long index = -1;
  std::string wall;
};

/// A particle overlapping a wall by ov [m] (<= 0: not touching). Accepted up to the runtime
/// guard's overlap limit (SimulationParams::max_overlap_fraction x its radius), as a resting
/// contact; beyond it refused with the atom named, unless initial.relax_overlaps pushes it back.
void checkWallOverlap(const Scene& s, const LammpsData& d, size_t i, double ov, const std::string& wall,
                      const SceneSetup& out, WallMax& m) {
  if (!(ov > 0)) return;
  const double fr = ov / d.radius[i], limit = out.params.max_overlap_fraction;
  if (fr > limit && !s.initial.relax_overlaps)
    throw SceneError(s.source + ": key 'initial.lammps_data': " + d.source + ": " + atomText(d, i) +
                     " is not allowed: it overlaps " + wall + " by " + fmt(ov) + " m = " + fmt(fr) +
                     " x its radius, beyond the limit " + fmt(limit) +
                     " x its radius (the runtime guard's max_overlap_fraction; resting contacts overlap far less). "
                     "Fix the file, or set initial.relax_overlaps = true to push the particles back inside the walls before step 0");
  if (fr > m.fraction) m = {ov, fr, long(i), wall};
}

void noteWallOverlap(const LammpsData& d, const WallMax& m, SceneSetup& out) {
  if (m.index < 0) return;
  const size_t i = size_t(m.index);
  out.notes.push_back("initial state: largest particle-wall overlap " + fmt(m.overlap) + " m = " +
                      fmt(m.fraction) + " x the radius, " + atomText(d, i) + " on " + m.wall +
                      (m.fraction <= out.params.max_overlap_fraction
                           ? "; accepted (resting contact; limit " + fmt(out.params.max_overlap_fraction) + ")"
                           : "; to be relaxed (initial.relax_overlaps)"));
}

void setupBox(const Scene& s, SceneSetup& out) {
  const BoxSpec& b = s.box;
  const LammpsData& d = *s.data;
  fromData(s, out);
  WallMax wall_max;
  double rmax = 0;
  for (double r : d.radius) rmax = std::max(rmax, r);
  const double cell = 2 * rmax + s.run.skin * 2 * *std::min_element(d.radius.begin(), d.radius.end());
  for (int k = 0; k < 3; ++k) {
    out.domain.lo[k] = b.lo[k];
    out.domain.hi[k] = b.hi[k];
    out.domain.periodic[k] = b.periodic[k];
    const char ax = char('x' + k);
    if (b.periodic[k]) {
      if (b.hi[k] - b.lo[k] < 3 * cell)
        throw SceneError(s.source + ": key 'box.periodic': periodic axis " + ax + " of length " +
                         std::to_string(b.hi[k] - b.lo[k]) + " m is not allowed: a periodic axis must be >= 3 x (2 x largest radius + skin) = " +
                         std::to_string(3 * cell) + " m (the periodic cell list needs 3 cells)");
      continue;
    }
    // Plane walls at lo and hi, normals into the box.
    PlaneWall lo{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, hi = lo;
    lo.point[k] = b.lo[k];
    lo.normal[k] = 1;
    hi.point[k] = b.hi[k];
    hi.normal[k] = -1;
    out.walls.planes[out.walls.n_planes++] = lo;
    out.walls.planes[out.walls.n_planes++] = hi;
    for (size_t i = 0; i < d.size(); ++i) {
      const double xk = d.x[3 * i + k];
      if (!(xk >= b.lo[k] && xk <= b.hi[k]))
        throw SceneError(s.source + ": key 'initial.lammps_data': " + d.source + ": " + atomText(d, i) +
                         " is not allowed: outside the box along the non-periodic axis " + ax + " [" +
                         std::to_string(b.lo[k]) + ", " + std::to_string(b.hi[k]) +
                         "] m (walls at box.lo and box.hi); centres must lie inside");
      const double ov = d.radius[i] - std::min(xk - b.lo[k], b.hi[k] - xk);
      const std::string wall = std::string("the plane wall at ") + ax + " = " +
                               fmt(xk - b.lo[k] < b.hi[k] - xk ? b.lo[k] : b.hi[k]) + " m";
      checkWallOverlap(s, d, i, ov, wall, out, wall_max);
    }
  }
  noteWallOverlap(d, wall_max, out);
  out.steps = b.steps;
  out.end_time = double(b.steps) * out.timestep.dt;
}

void setupTumbler(const Scene& s, SceneSetup& out) {
  const TumblerSpec& tb = s.tumbler;
  const double R = 0.5 * tb.diameter;
  out.drum_radius = R;
  out.omega = 2 * M_PI * tb.rpm / 60.0;
  out.walls.has_drum = true;
  out.walls.drum = DrumWall{0.0, 0.0, R, real(out.omega)};
  double rmax = 0;
  for (const auto& sp : s.species) rmax = std::max(rmax, sp.radius);
  for (int k = 0; k < 2; ++k) { out.domain.lo[k] = -R - 2 * rmax; out.domain.hi[k] = R + 2 * rmax; }
  out.domain.lo[2] = 0;
  out.domain.hi[2] = tb.depth;
  out.domain.periodic[2] = true;
  out.end_time = tb.revolutions * 60.0 / tb.rpm;
  if (s.data) {  // the particles of the data file replace the insertion; they must be inside the drum
    fromData(s, out);
    const LammpsData& d = *s.data;
    WallMax wall_max;
    for (size_t i = 0; i < d.size(); ++i) {
      const double rho = std::hypot(d.x[3 * i], d.x[3 * i + 1]);
      if (!(rho < R))
        throw SceneError(s.source + ": key 'initial.lammps_data': " + d.source + ": " + atomText(d, i) +
                         " is not allowed: its centre lies at r = " + fmt(rho) +
                         " m from the drum axis, outside the drum (radius tumbler.diameter/2 = " + fmt(R) +
                         " m, axis z through x = y = 0); centres must lie inside the drum");
      checkWallOverlap(s, d, i, rho + d.radius[i] - R, "the drum wall (radius tumbler.diameter/2 = " + fmt(R) + " m)",
                       out, wall_max);
    }
    noteWallOverlap(d, wall_max, out);
    return;
  }
  const TumblerFill fill = fillTumbler(tb, s.species, s.run.seed);
  InitialState& st = out.init;
  const size_t n = fill.radius.size();
  st.x.resize(3 * n);
  for (size_t i = 0; i < n; ++i) {
    st.x[3 * i] = fill.x[i];
    st.x[3 * i + 1] = fill.y[i];
    st.x[3 * i + 2] = fill.z[i];
  }
  st.v.assign(3 * n, 0.0);
  st.w.assign(3 * n, 0.0);
  st.radius = fill.radius;
  st.species = fill.species;
  st.density.resize(n);
  for (size_t i = 0; i < n; ++i) st.density[i] = s.species[size_t(fill.species[i])].density;
}

/// Before step 0: the largest particle-particle overlap of the initial state (tumbler, box), the
/// opt-in relaxation (initial.relax_overlaps) and the refusal of an overlap beyond the runtime
/// guard's limit, naming the pair; the figures go to out.notes.
void checkInitialOverlaps(const Scene& s, SceneSetup& out) {
  InitialState& st = out.init;
  const double limit = out.params.max_overlap_fraction;
  auto idOf = [&](long i) { return out.ids.empty() ? (long long)(i) + 1 : out.ids[size_t(i)]; };
  auto pairText = [&](const PairOverlap& p) {
    return "atom ids " + std::to_string(idOf(p.a)) + " and " + std::to_string(idOf(p.b)) + " (radii " +
           fmt(st.radius[size_t(p.a)]) + " and " + fmt(st.radius[size_t(p.b)]) + " m) overlap by " + fmt(p.overlap) +
           " m = " + fmt(p.fraction) + " x the smaller radius";
  };
  const std::string where = s.data ? s.data->source : std::string(s.kind == SceneKind::ShearCell ? "the shear-cell insertion" : "the tumbler insertion");
  PairOverlap p = largestPairOverlap(st.x, st.radius, out.domain);
  if (s.initial.relax_overlaps) {
    RelaxSpec rs;
    rs.target = s.initial.relax_target;
    rs.max_iterations = s.initial.relax_max_iterations;
    const RelaxResult rr = relaxOverlaps(st.x, st.radius, out.domain, out.walls, rs);
    if (!rr.converged)
      throw SceneError(s.source + ": key 'initial.relax_overlaps': value true: " + where +
                       ": the push-apart did not bring the largest overlap below initial.relax_target = " +
                       fmt(rs.target) + " x the smaller radius within initial.relax_max_iterations = " +
                       std::to_string(rs.max_iterations) + " sweeps (still " + fmt(rr.final_fraction) +
                       "; at the start " + fmt(rr.initial_fraction) +
                       "). The particles may not fit the drum or box at all; raise relax_max_iterations or "
                       "relax_target (< 0.3), or fix the file");
    char b[400];
    std::snprintf(b, sizeof b,
                  "initial.relax_overlaps: largest overlap %.4g -> %.4g x the smaller radius (target %.4g) in %ld "
                  "sweeps, largest displacement %.4g m",
                  rr.initial_fraction, rr.final_fraction, rs.target, rr.iterations, rr.largest_displacement);
    out.notes.push_back(b);
    p = largestPairOverlap(st.x, st.radius, out.domain);
  }
  if (p.a < 0) {
    out.notes.push_back("initial state: no particle-particle overlap");
    return;
  }
  if (p.fraction > limit)
    throw SceneError(s.source + (s.data ? ": key 'initial.lammps_data': " : ": key 'tumbler.initial': ") + where + ": " + pairText(p) +
                     ", beyond the limit " + fmt(limit) +
                     " x the smaller radius (the runtime guard's max_overlap_fraction, which would stop the run "
                     "in its first steps). The initial state overlaps, not the material: set "
                     "initial.relax_overlaps = true to push the particles apart before step 0 (dynamics frozen, "
                     "until the largest overlap is <= initial.relax_target), or fix the file");
  out.notes.push_back("initial state: largest particle-particle overlap: " + pairText(p) + " (limit " + fmt(limit) + ")");
}

}  // namespace

SceneSetup setupScene(const Scene& s) {
  SceneSetup out;
  const bool shear = s.kind == SceneKind::ShearCell;
  const Scene engine_scene = shear ? withMoldSpecies(s) : Scene{};
  const Scene& es = shear ? engine_scene : s;  // the shear cell runs with its bead species
  out.timestep = chooseTimeStep(es);
  out.materials = materialTable(es);
  if (s.kind == SceneKind::Impact) setupImpact(s, out);
  else if (s.kind == SceneKind::Box) setupBox(s, out);
  else if (shear) setupShearCell(s, out);
  else if (s.kind == SceneKind::Probe) setupProbe(s, out);
  else setupTumbler(s, out);
  if (s.kind != SceneKind::Impact && s.kind != SceneKind::Probe) checkInitialOverlaps(s, out);
  double rmin = 1e300;
  if (s.data)  // the smallest radius actually present
    for (double r : s.data->radius) rmin = std::min(rmin, r);
  else
    for (const auto& sp : s.species) rmin = std::min(rmin, sp.radius);
  out.params.dt = out.timestep.dt;
  out.params.skin = s.run.skin * 2 * rmin;
  out.params.reorder_every = s.run.reorder_every;
  out.params.gravity = {real(s.run.gravity[0]), real(s.run.gravity[1]), real(s.run.gravity[2])};
  if (shear) finishShearCell(s, out);
  if (s.cohesion.capillary && s.cohesion.liquid_conserved) {  // each wet particle's initial film
    InitialState& in = out.init;
    in.liquid.assign(in.radius.size(), 0.0);
    for (size_t i = 0; i < in.radius.size(); ++i)
      if (es.species.at(size_t(in.species[i])).wet)
        in.liquid[i] = s.cohesion.film_volume_fraction * 4.0 / 3.0 * M_PI * std::pow(in.radius[i], 3);
  }
  return out;
}

}  // namespace dem

namespace dem {

void writeFinalData(const std::string& path, const FinalState& st, const SceneSetup& su, int n_species,
                    const std::string& title) {
  LammpsData d;
  d.n_types = n_species;
  for (int k = 0; k < 3; ++k) {
    d.lo[size_t(k)] = su.domain.lo[k];
    d.hi[size_t(k)] = su.domain.hi[k];
  }
  const size_t n = size_t(st.n);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t(0));
  auto idOf = [&](size_t i) {
    const auto g = size_t(st.gid[i]);
    return su.ids.empty() || g >= su.ids.size() ? (long long)(g) + 1 : su.ids[g];
  };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return idOf(a) < idOf(b); });
  for (size_t i : order) {
    const auto g = size_t(st.gid[i]);
    d.id.push_back(idOf(i));
    d.type.push_back(st.species[i] + 1);
    d.radius.push_back(st.radius[i]);
    d.density.push_back(g < su.init.density.size() ? su.init.density[g] : 0.0);
    for (int k = 0; k < 3; ++k) {
      d.x.push_back(su.domain.wrap(k, st.x[3 * i + size_t(k)]));  // periodic axes: inside [lo, hi)
      d.v.push_back(st.v[3 * i + size_t(k)]);
      d.w.push_back(st.w[3 * i + size_t(k)]);
    }
  }
  writeLammpsData(path, d, title);
}

}  // namespace dem

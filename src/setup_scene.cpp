#include "setup_scene.hpp"

#include <algorithm>
#include <cmath>

#include "insertion.hpp"
#include "io/lammps_data.hpp"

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
  if (s.normal == NormalModel::Hertz)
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

void setupBox(const Scene& s, SceneSetup& out) {
  const BoxSpec& b = s.box;
  const LammpsData& d = *s.data;
  fromData(s, out);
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
    }
  }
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
    for (size_t i = 0; i < d.size(); ++i) {
      const double rho = std::hypot(d.x[3 * i], d.x[3 * i + 1]);
      if (!(rho + d.radius[i] <= R))
        throw SceneError(s.source + ": key 'initial.lammps_data': " + d.source + ": " + atomText(d, i) +
                         " is not allowed: it reaches r = " + std::to_string(rho + d.radius[i]) +
                         " m from the drum axis; particles must lie inside the drum (radius tumbler.diameter/2 = " +
                         std::to_string(R) + " m, axis z through x = y = 0)");
    }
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

}  // namespace

SceneSetup setupScene(const Scene& s) {
  SceneSetup out;
  out.timestep = chooseTimeStep(s);
  out.materials = materialTable(s);
  if (s.kind == SceneKind::Impact) setupImpact(s, out);
  else if (s.kind == SceneKind::Box) setupBox(s, out);
  else setupTumbler(s, out);
  double rmin = 1e300;
  if (s.data)  // the smallest radius actually present
    for (double r : s.data->radius) rmin = std::min(rmin, r);
  else
    for (const auto& sp : s.species) rmin = std::min(rmin, sp.radius);
  out.params.dt = out.timestep.dt;
  out.params.skin = s.run.skin * 2 * rmin;
  out.params.reorder_every = s.run.reorder_every;
  out.params.gravity = {real(s.run.gravity[0]), real(s.run.gravity[1]), real(s.run.gravity[2])};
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

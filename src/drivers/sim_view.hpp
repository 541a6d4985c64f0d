// StepView of a Simulation (src/step_hook.hpp): host copies of the particles and of the acting
// contacts, ordered by particle id so that they do not depend on the backend, the thread count or
// the cell reordering. Host only; built by SteppingLoop for RunOptions::hook.
#pragma once
#include <algorithm>
#include <numeric>

#include "io/id_order.hpp"
#include "simulation.hpp"
#include "step_hook.hpp"

namespace dem {

template <class Sim>
class SimView final : public StepView {
 public:
  explicit SimView(const Sim& sim) : sim_(sim) {}
  double time() const override { return sim_.time(); }
  long step() const override { return sim_.stepCount(); }
  double dt() const override { return sim_.dt(); }

  ParticleArrays particles() const override {
    Kokkos::fence();
    const auto& p = sim_.particles();
    const auto x = mirror(p.x), v = mirror(p.v), w = mirror(p.w), f = mirror(p.f), t = mirror(p.t);
    const auto r = mirror(p.radius), m = mirror(p.mass);
    const auto sp = mirror(p.species);
    const auto gid = mirror(p.gid);
    const size_t n = size_t(p.n);
    const std::vector<std::int64_t> order = storageOrderById(gid, n);
    ParticleArrays a;
    a.id.resize(n); a.radius.resize(n); a.mass.resize(n); a.species.resize(n);
    for (auto* vec : {&a.position, &a.velocity, &a.angular_velocity, &a.force, &a.torque}) vec->resize(3 * n);
    for (size_t k = 0; k < n; ++k) {
      const index_t i = order[k];
      a.id[k] = std::int64_t(gid(i));
      a.radius[k] = double(r(i));
      a.mass[k] = double(m(i));
      a.species[k] = sp(i);
      for (int d = 0; d < 3; ++d) {
        a.position[3 * k + size_t(d)] = x(i, d);
        a.velocity[3 * k + size_t(d)] = double(v(i, d));
        a.angular_velocity[3 * k + size_t(d)] = double(w(i, d));
        a.force[3 * k + size_t(d)] = double(f(i, d));
        a.torque[3 * k + size_t(d)] = double(t(i, d));
      }
    }
    return a;
  }

  ContactArrays contacts() const override {
    Kokkos::fence();
    const auto& p = sim_.particles();
    const auto& cl = sim_.contacts();
    const auto x = mirror(p.x);
    const auto r = mirror(p.radius);
    const auto gid = mirror(p.gid);
    const auto first = mirror(cl.first), second = mirror(cl.second);
    const auto f = mirror(sim_.slotForces().f);
    const index_t slots = std::min(cl.n_slots, index_t(f.extent(0)));
    struct Row {
      std::int64_t a, b;
      double overlap, fn[3], ft[3];
    };
    std::vector<Row> rows;
    for (index_t s = 0; s < slots; ++s) {
      index_t i = first(s), j = second(s);
      const double xi[3] = {x(i, 0), x(i, 1), x(i, 2)}, xj[3] = {x(j, 0), x(j, 1), x(j, 2)};
      const Vec3 d = sim_.domain().separation(xi, xj);  // from i to j
      const double dist = std::sqrt(double(dot(d, d)));
      const double overlap = double(r(i)) + double(r(j)) - dist;
      double fi[3] = {double(f(s, 0)), double(f(s, 1)), double(f(s, 2))};
      if (!(overlap > 0) && fi[0] == 0 && fi[1] == 0 && fi[2] == 0) continue;
      double nrm[3] = {double(d.x) / dist, double(d.y) / dist, double(d.z) / dist};
      if (gid(i) > gid(j)) {  // report the force on the smaller id
        std::swap(i, j);
        for (int k = 0; k < 3; ++k) { fi[k] = -fi[k]; nrm[k] = -nrm[k]; }
      }
      const double fnn = fi[0] * nrm[0] + fi[1] * nrm[1] + fi[2] * nrm[2];
      Row row{std::int64_t(gid(i)), std::int64_t(gid(j)), overlap, {}, {}};
      for (int k = 0; k < 3; ++k) {
        row.fn[k] = fnn * nrm[k];
        row.ft[k] = fi[k] - row.fn[k];
      }
      rows.push_back(row);
    }
    std::sort(rows.begin(), rows.end(), [](const Row& u, const Row& v) { return u.a != v.a ? u.a < v.a : u.b < v.b; });
    ContactArrays c;
    for (const Row& row : rows) {
      c.id_i.push_back(row.a);
      c.id_j.push_back(row.b);
      c.overlap.push_back(row.overlap);
      c.normal_force.insert(c.normal_force.end(), row.fn, row.fn + 3);
      c.tangential_force.insert(c.tangential_force.end(), row.ft, row.ft + 3);
    }
    return c;
  }

 private:
  template <class V>
  static auto mirror(const V& v) { return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v); }
  const Sim& sim_;
};

}  // namespace dem

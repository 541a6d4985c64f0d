#include "scene/probe_setup.hpp"

#include <algorithm>

#include "analysis/probe.hpp"
#include "setup_scene.hpp"

namespace dem {

void setupProbe(const Scene& s, SceneSetup& out) {
  const ProbeSpec& p = s.probe;
  const SpeciesSpec& a = s.species.at(std::size_t(p.species));
  InitialState& st = out.init;
  auto add = [&](const SpeciesSpec& sp, int species, double y) {
    st.x.insert(st.x.end(), {0.0, y, 0.0});
    st.v.insert(st.v.end(), {0.0, 0.0, 0.0});
    st.w.insert(st.w.end(), {0.0, 0.0, 0.0});
    st.radius.push_back(sp.radius);
    st.density.push_back(sp.density);
    st.species.push_back(species);
  };
  const double far = std::max(p.start_gap, p.retract_gap);
  double extent = 4 * a.radius + far + p.tangential_displacement;
  if (p.partner == "plane") {
    add(a, p.species, a.radius + p.start_gap);
    out.walls.n_planes = 1;
    out.walls.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  } else {
    const SpeciesSpec& b = s.species.at(std::size_t(p.partner_species));
    add(b, p.partner_species, 0.0);
    add(a, p.species, a.radius + b.radius + p.start_gap);
    extent += 2 * b.radius;
  }
  for (int k = 0; k < 3; ++k) {
    out.domain.lo[k] = -extent;
    out.domain.hi[k] = extent;
  }
  out.end_time = ProbePath(p).duration();
}

}  // namespace dem

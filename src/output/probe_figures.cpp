#include "output/probe_figures.hpp"

#include "output/images.hpp"

namespace dem {

std::vector<std::string> drawProbeFigures(const std::string& dir, const std::vector<ProbeSample>& rows,
                                          const std::string& model_name, bool loop) {
  std::vector<std::string> files;
  PlotOptions po;
  po.markers = false;
  {
    PlotSeries ap{"approach", {}, {}}, hold{"hold / tangential loop", {}, {}}, re{"retraction", {}, {}};
    for (const ProbeSample& s : rows) {
      PlotSeries& c = s.phase == ProbePhase::Approach ? ap : s.phase == ProbePhase::Retract ? re : hold;
      c.x.push_back(s.gap);
      c.y.push_back(s.Fn);
    }
    std::vector<PlotSeries> all;
    for (PlotSeries* c : {&ap, &hold, &re})
      if (!c->x.empty()) all.push_back(*c);
    if (!all.empty()) {
      plotSeries(dir + "/normal_force.png", "Normal force against gap (" + model_name + ")",
                 "gap [m] (< 0: overlap)", "normal force [N] (< 0: attractive)", all, po);
      files.push_back("normal_force.png");
    }
  }
  if (loop) {
    PlotSeries ld{"loading 0 -> +A", {}, {}}, un{"unloading +A -> -A", {}, {}}, rl{"reloading -A -> +A", {}, {}};
    for (const ProbeSample& s : rows) {
      PlotSeries* c = s.phase == ProbePhase::Loading     ? &ld
                      : s.phase == ProbePhase::Unloading ? &un
                      : s.phase == ProbePhase::Reloading ? &rl
                                                         : nullptr;
      if (!c) continue;
      c->x.push_back(s.u);
      c->y.push_back(s.Ft);
    }
    std::vector<PlotSeries> all;
    for (PlotSeries* c : {&ld, &un, &rl})
      if (!c->x.empty()) all.push_back(*c);
    if (!all.empty()) {
      plotSeries(dir + "/tangential_force.png", "Tangential force against displacement (" + model_name + ")",
                 "tangential displacement [m]", "tangential force [N] (resisting +u)", all, po);
      files.push_back("tangential_force.png");
    }
  }
  return files;
}

}  // namespace dem

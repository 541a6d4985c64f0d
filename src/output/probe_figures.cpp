#include "output/probe_figures.hpp"

#include <algorithm>
#include <cmath>

#include "output/images.hpp"

namespace dem {

namespace {
/// An SI prefix for values up to `maxabs` in `unit`: the factor to multiply by and the label.
struct Scale {
  double factor;
  std::string label;
};
Scale siScale(double maxabs, const std::string& unit) {
  static const struct { double f; const char* p; } kPrefixes[] = {
      {1e12, "p"}, {1e9, "n"}, {1e6, "\u00b5"}, {1e3, "m"}, {1, ""}};
  for (const auto& pr : kPrefixes)
    if (maxabs * pr.f < 1000 || pr.f == 1) return {pr.f, std::string(pr.p) + unit};
  return {1, unit};
}
Scale scaleOf(const std::vector<PlotSeries>& all, bool x, const std::string& unit) {
  double m = 0;
  for (const PlotSeries& c : all)
    for (double v : x ? c.x : c.y)
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
  return siScale(m, unit);
}
void rescale(std::vector<PlotSeries>& all, double fx, double fy) {
  for (PlotSeries& c : all) {
    for (double& v : c.x) v *= fx;
    for (double& v : c.y) v *= fy;
  }
}
}  // namespace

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
      const Scale sx = scaleOf(all, true, "m"), sy = scaleOf(all, false, "N");
      rescale(all, sx.factor, sy.factor);
      plotSeries(dir + "/normal_force.png", "Normal force against gap (" + model_name + ")",
                 "gap [" + sx.label + "] (< 0: overlap)", "normal force [" + sy.label + "] (< 0: attractive)", all, po);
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
      const Scale sx = scaleOf(all, true, "m"), sy = scaleOf(all, false, "N");
      rescale(all, sx.factor, sy.factor);
      plotSeries(dir + "/tangential_force.png", "Tangential force against displacement (" + model_name + ")",
                 "tangential displacement [" + sx.label + "]", "tangential force [" + sy.label + "] (resisting +u)",
                 all, po);
      files.push_back("tangential_force.png");
    }
  }
  return files;
}

}  // namespace dem

// Phase-diagram pictures (PNG, cairo), as the source's figs. 15, 23 and 36: the M phase shaded over
// size ratio beta = R1/R2 in (0, 1] and strength ratio x (lambda = cos1/cos2, or phi) in (0, 2] at a
// given density ratio alpha, the analytic boundaries (eq. 6.6-6.7, 7.10-7.12, 8.27-8.32) drawn as
// lines, dashed contours of max(R1, R2) in the E phase, and labelled points (the table experiments,
// or a scene). Host only.
#pragma once
#include <string>
#include <vector>

#include "analysis/phase.hpp"

namespace dem {

struct PhasePoint {
  std::string label;
  double beta = 0, x = 0;
};

/// Throws std::invalid_argument for alpha <= 0, std::runtime_error when cairo cannot write `path`.
/// The shading is computed from phase::ratios() pixel by pixel, the boundary lines from
/// phase::mBand(): where they disagree the picture shows it.
void drawPhaseDiagram(const std::string& path, phase::Diagram d, double alpha, const std::vector<PhasePoint>& points,
                      const std::string& title, int width = 760, int height = 600);

/// The experiments of the source's tables 1 and 4 at the given density ratio (size ratio, lambda):
/// the static ones (6.4b-6.8d) for Diagram::Static, the shear-cell ones (7.4b-7.6d) for Dynamic.
std::vector<PhasePoint> sourceExperiments(phase::Diagram d, double alpha);

}  // namespace dem

// The pair probe's figures (kind = "probe"; host only, cairo through plotSeries): the normal force
// against the gap, one curve per phase group (approach; hold and tangential loop; retraction),
// and, with a tangential loop, the tangential force against the tangential displacement (loading,
// unloading, reloading). docs/probe.md.
#pragma once
#include <string>
#include <vector>

#include "analysis/probe.hpp"

namespace dem {

/// Draw DIR/normal_force.png and, when `loop`, DIR/tangential_force.png from the rows written
/// (probe.csv's); returns the file names drawn (relative to DIR). Throws std::runtime_error.
std::vector<std::string> drawProbeFigures(const std::string& dir, const std::vector<ProbeSample>& rows,
                                          const std::string& model_name, bool loop);

}  // namespace dem

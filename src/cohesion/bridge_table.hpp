// Host-side builders for the capillary-bridge law (include/dem/laws/capillary.hpp): the F(S)
// table of one body pair from the Laplace-Young solver, and the law for all species pairs and
// the species-wall pairs. Units: SI.
#pragma once
#include <vector>

#include "cohesion/laplace_young.hpp"
#include "dem/laws/capillary.hpp"

namespace dem {
namespace cohesion {

/// One pair's table, dimensional (host).
struct BridgeTable {
  double S_c = 0;              ///< rupture gap [m]
  double eps = 0.1;            ///< node clustering parameter of the q map
  std::vector<double> S;       ///< node gaps [m]
  std::vector<double> F;       ///< node forces [N] (attractive > 0)
  std::vector<double> slope;   ///< dF/du at the nodes (u = node index), monotone (Fritsch-Butland)
  long shots = 0;              ///< meridian integrations used
};

/// Node gap of q in [0, 1]: t = eps((1 + 1/eps)^q - 1), S = S_c (1 - (1 - t)^2).
double tableGap(double S_c, double eps, double q);
/// The table of F(S) on [0, S_c] with n >= 2 nodes. S_c = 0 (no solution) gives an empty table.
BridgeTable buildBridgeTable(const BridgeParams& p, int n = 64, double eps = 0.1);
/// Host evaluation of the table at gap S (same formula as CapillaryBridge::bridgeForce).
double evalBridgeTable(const BridgeTable& t, double S);

/// Contact angle of a pair: the larger angle (the source's Bo_g uses (cos theta)_min, transcript
/// lines 941-949) or the mean of the two.
enum class PairAngleRule { Max, Mean };

struct CapillaryParams {
  std::vector<double> radius;   ///< nominal radius per species [m]
  std::vector<double> theta;    ///< contact angle per species [rad]
  std::vector<int> wet;         ///< 1 = wet species, 0 = dry (a pair bridges if both are wet)
  double gamma = 0.072;         ///< surface tension [N/m]
  double volume_fraction = 1e-3;  ///< bridge volume / volume of the larger body (line 1355)
  bool wall_wet = true;         ///< wet particles bridge to the wall
  double wall_theta = 0;        ///< contact angle of the wall [rad]
  PairAngleRule angle_rule = PairAngleRule::Max;
  int n_nodes = 64;
  double eps = 0.1;
  /// Conserved liquid (0: the source's fixed volume): tables at this many bridge volumes
  /// phi V_0, phi from min_bridge_fraction to 1, equal steps in ln(phi) (CapillaryBridge::levels).
  int volume_levels = 0;
  double min_bridge_fraction = 0.01;
};

/// Build the law: a table for every species pair and species-wall pair (sphere-plane).
CapillaryBridge buildCapillaryBridge(const CapillaryParams& p, long* shots = nullptr);

}  // namespace cohesion
}  // namespace dem

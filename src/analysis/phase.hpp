// The dissertation's dimensionless analysis of a binary cohesive mixture and its phase
// prediction (host only; Li 2005 ch. 5-8, transcript lines 782-1076, 1390-1500, 2012-2135).
//
// Species 1 is the smaller one (beta = R1/R2 <= 1), as the source defines it; a scene's species are
// ordered by radius before any ratio is formed. With alpha = rho1/rho2, beta = R1/R2 and the
// cohesion-strength ratio lambda (cos theta1 / cos theta2 for liquid bridges) or phi
// (sqrt(Gamma11/Gamma22) for van der Waals):
//
//   static (Bo_g-dominated, eq. 6.4-6.5):
//     R1 = (beta+1)/2  * lambda/min(lambda,1) * min(alpha beta^3, 1)/(alpha beta^3)
//     R2 = (beta+1)/(2 beta) * 1/min(lambda,1) * min(alpha beta^3, 1)
//   van der Waals (eq. 8.25-8.26): the static forms with lambda/min(lambda,1) -> phi and
//     1/min(lambda,1) -> 1/phi (the unlike surface energy is Gamma12 = sqrt(Gamma11 Gamma22)).
//   dynamic (Co-dominated, eq. 7.4-7.9 as printed; c_k = cos theta_k / min cos):
//     alpha < (3beta-1)/(beta^3(beta+1)):           R1 = (1+beta)/2 c1
//     between:                                        R1 = (1 + 1/(alpha beta^3))(beta + 1/beta + 2)/8 c1
//     alpha > (beta+1)/(beta^3(3beta-1)):           R1 = 2/(alpha beta^3 + 1) c1
//     always:                                         R2 = 2 alpha beta^3/(alpha beta^3 + 1) c2
//
// Phase: M (mitigated segregation: the unlike pair is the most cohesive, both R < 1) or E
// (enhanced: either R > 1). Boundaries in lambda at fixed alpha, beta: eq. 6.6-6.7 (static),
// 7.10-7.12 (dynamic), 8.27-8.32 (van der Waals); see mBand().
//
// Known defect (documented in docs/science.md and tested in tests/test_phase.cpp): no single choice
// of the "more affected" particle e in eq. 7.1 yields both eq. 7.4 and eq. 7.5, and table 5's R2 of
// 7.4d, 7.5d and 7.6b-d follow none of eq. 7.5/7.7/7.9. We use the printed eq. 7.4-7.9, which
// reproduce table 4's phase column; table 5's R1 for 7.6 needs beta rounded to 0.33.
#pragma once
#include <string>
#include <vector>

namespace dem {

struct Scene;

namespace phase {

enum class Phase { M, E };
inline const char* phaseName(Phase p) { return p == Phase::M ? "M" : "E"; }

struct Ratios {
  double r1 = 0, r2 = 0;  ///< script R1 = X11/X12, script R2 = X22/X12
  Phase phase() const { return (r1 < 1 && r2 < 1) ? Phase::M : Phase::E; }
};

/// Static (Bo_g) ratios, eq. 6.4-6.5. alpha = rho1/rho2, beta = R1/R2 in (0, 1], lambda = cos1/cos2 > 0.
Ratios staticRatios(double alpha, double beta, double lambda);
/// Dynamic (Co) ratios, eq. 7.4-7.9 as printed.
Ratios dynamicRatios(double alpha, double beta, double lambda);
/// Van der Waals ratios, eq. 8.25-8.26; phi = sqrt(Gamma11/Gamma22).
Ratios vdwRatios(double alpha, double beta, double phi);

enum class Diagram { Static, Dynamic, VanDerWaals };
const char* diagramName(Diagram d);
Ratios ratios(Diagram d, double alpha, double beta, double x);

/// The M phase at fixed (alpha, beta) is the open interval lo < x < hi of the strength ratio x
/// (lambda or phi); empty (lo >= hi) when there is none. Derived from the ratios themselves (see
/// phase.cpp). Where the printed boundaries apply they agree: static eq. 6.6-6.7 (lo = alpha(beta^3 +
/// beta^2)/2, hi = 2/(1+beta), none for alpha beta^3 > 1), dynamic eq. 7.10 (lo = 2 alpha beta^3/(alpha
/// beta^3 + 1)) in the regime of eq. 7.4 only (beyond it, R1 of eq. 7.6/7.8 is > 1: no M phase), van
/// der Waals eq. 8.30 for alpha beta^3 < 1 (for alpha beta^3 > 1 an M band A2 < phi < 1/A1 exists
/// where 4 alpha beta^4 > (1+beta)^2, which eq. 8.27-8.29 miss).
struct Band { double lo = 0, hi = 0; bool empty() const { return !(lo < hi); } };
Band mBand(Diagram d, double alpha, double beta);

// ---- dimensional numbers --------------------------------------------------------------------
/// Granular Bond number of a pair, eq. 6.1 (eq. 5.1 for like particles):
///   Bo = 3 gamma R_e (cos theta)_min / (2 g (R^3 rho)_min),  R_e = 2 R1 R2/(R1 + R2).
/// A plane wall is R2 = infinity (R_e = 2 R1) with (R^3 rho)_min the particle's.
double bondNumber(double gamma, double g, double R1, double rho1, double cos1, double R2, double rho2, double cos2);
/// Van der Waals Bond number, eq. 8.22: Bo = 2 pi Gamma12 R* / (4/3 pi g (R^3 rho)_min), R* = R1R2/(R1+R2).
double vdwBondNumber(double gamma12, double g, double R1, double rho1, double R2, double rho2);
/// Monodisperse collision number, eq. 5.2: Co = 2 gamma cos(theta) / (rho R^3 lambda2 shear^2).
double collisionNumber(double gamma, double cos_theta, double R, double rho, double lambda2, double shear_rate);

// ---- a scene's analysis ----------------------------------------------------------------------
struct Options {
  double shear_rate = 0;  ///< [1/s]; 0 = the scene's estimate (tumbler: 2 omega R^2/delta^2, delta = R/5)
  double lambda2 = 1.0;   ///< the collisional-force constant of eq. 5.2 (the source gives no value)
};

struct PairRow {
  std::string name;   ///< "small-small", "large-large", "small-large", "small-wall", ...
  double bond = 0;    ///< Bo_g (capillary) or Bo_vdw; 0 where the pair carries no cohesion
};

struct Report {
  std::string effect;              ///< "capillary" or "van_der_waals"
  std::string strength_name;       ///< "lambda = cos1/cos2" or "phi = sqrt(G11/G22)"
  int small = 0, large = 1;        ///< scene species indices of particles 1 and 2
  double alpha = 0, beta = 0, x = 0;  ///< density, size and strength (lambda or phi) ratios
  std::vector<PairRow> pairs;
  Ratios stat, dyn;                ///< static (or vdW) and dynamic ratios
  bool has_dynamic = false;        ///< capillary scenes only
  double shear_rate = 0, lambda2 = 1;  ///< used for Co
  std::string shear_source;        ///< "given", "tumbler estimate"
  double co11 = 0, co22 = 0;       ///< eq. 5.2 per species (0 without a shear rate)
  double weight_to_collision = 0;  ///< W/F_coll of the larger particle = Co/Bo = 4g/(3 lambda2 shear^2 R2)
  Diagram governing = Diagram::Static;  ///< static when W/F_coll >= 1 (slow flow), else dynamic
  Phase predicted() const { return governing == Diagram::Dynamic ? dyn.phase() : stat.phase(); }
  std::vector<std::string> notes;  ///< caveats (wall bridges, non-wet species, ...)
};

/// Analyse a scene: one report per cohesive effect it names that has a Bond number (capillary,
/// van der Waals: `van_der_waals` or a `thornton_ning` normal law). Needs exactly two species and
/// gravity; throws SceneError with the reason otherwise (a dry scene has no Bond number).
std::vector<Report> analyse(const Scene& scene, const Options& opt = {});
/// The reports as a text table (for `dem phase`).
std::string formatReports(const std::vector<Report>& r);
/// The reports as JSON text (an array; for summary.json and `dem phase --json`).
std::string reportsJson(const std::vector<Report>& r);

}  // namespace phase
}  // namespace dem

// Dimensionless analysis and phase prediction; see phase.hpp for the equations and their sources.
#include "analysis/phase.hpp"
#include "model/model_space.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "scene.hpp"

namespace dem::phase {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

void checkRatios(double alpha, double beta, double x, const char* xname) {
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw std::invalid_argument("phase: density ratio alpha = " + std::to_string(alpha) + "; allowed: > 0");
  if (!(beta > 0 && beta <= 1))
    throw std::invalid_argument("phase: size ratio beta = R1/R2 = " + std::to_string(beta) +
                                "; allowed: 0 < beta <= 1 (species 1 is the smaller)");
  if (!(x > 0) || !std::isfinite(x))
    throw std::invalid_argument(std::string("phase: ") + xname + " = " + std::to_string(x) + "; allowed: > 0");
}

/// The shared static form of eq. 6.4-6.5 and 8.25-8.26: s1, s2 are the strength factors of the
/// like pairs relative to the unlike one (lambda/min(lambda,1), 1/min(lambda,1) or phi, 1/phi).
Ratios staticForm(double alpha, double beta, double s1, double s2) {
  const double m = alpha * beta * beta * beta;  // m1/m2
  Ratios r;
  r.r1 = 0.5 * (beta + 1) * s1 * std::min(m, 1.0) / m;
  r.r2 = 0.5 * (beta + 1) / beta * s2 * std::min(m, 1.0);
  return r;
}

}  // namespace

Ratios staticRatios(double alpha, double beta, double lambda) {
  checkRatios(alpha, beta, lambda, "lambda = cos(theta1)/cos(theta2)");
  const double mn = std::min(lambda, 1.0);
  return staticForm(alpha, beta, lambda / mn, 1.0 / mn);
}

Ratios vdwRatios(double alpha, double beta, double phi) {
  checkRatios(alpha, beta, phi, "phi = sqrt(Gamma11/Gamma22)");
  return staticForm(alpha, beta, phi, 1.0 / phi);
}

Ratios dynamicRatios(double alpha, double beta, double lambda) {
  checkRatios(alpha, beta, lambda, "lambda = cos(theta1)/cos(theta2)");
  const double mn = std::min(lambda, 1.0);
  const double c1 = lambda / mn, c2 = 1.0 / mn;
  const double b3 = beta * beta * beta, m = alpha * b3;
  // Regime bounds of eq. 7.4-7.9. For beta <= 1/3 the printed lower bound is <= 0 and the upper
  // one changes sign through infinity: the middle regime then holds for every alpha.
  const double lower = (3 * beta - 1) / (b3 * (beta + 1));
  const bool above_upper = (3 * beta - 1) > 0 && alpha > (beta + 1) / (b3 * (3 * beta - 1));
  Ratios r;
  if (alpha < lower)
    r.r1 = 0.5 * (1 + beta) * c1;                                        // eq. 7.4
  else if (!above_upper)
    r.r1 = 0.125 * (1 + 1 / m) * (beta + 1 / beta + 2) * c1;             // eq. 7.6
  else
    r.r1 = 2 / (m + 1) * c1;                                             // eq. 7.8
  r.r2 = 2 * m / (m + 1) * c2;                                           // eq. 7.5, 7.7, 7.9
  return r;
}

const char* diagramName(Diagram d) {
  switch (d) {
    case Diagram::Static: return "static (Bo_g, eq. 6.4-6.5)";
    case Diagram::Dynamic: return "dynamic (Co, eq. 7.4-7.9)";
    case Diagram::VanDerWaals: return "van der Waals (Bo_vdw, eq. 8.25-8.26)";
  }
  return "?";
}

Ratios ratios(Diagram d, double alpha, double beta, double x) {
  switch (d) {
    case Diagram::Static: return staticRatios(alpha, beta, x);
    case Diagram::Dynamic: return dynamicRatios(alpha, beta, x);
    case Diagram::VanDerWaals: return vdwRatios(alpha, beta, x);
  }
  return {};
}

Band mBand(Diagram d, double alpha, double beta) {
  // Every diagram has R1 = A1 c1(x), R2 = A2 c2(x) with A_i = R_i at x = 1. Liquid bridges:
  // c1 = x/min(x,1), c2 = 1/min(x,1), so M needs A1 < 1 and A2 < 1 and then A2 < x < 1/A1.
  // Van der Waals: c1 = phi, c2 = 1/phi, so M is A2 < phi < 1/A1 whenever A1 A2 < 1.
  const Ratios a = ratios(d, alpha, beta, 1.0);
  if (d == Diagram::VanDerWaals) return Band{a.r2, 1 / a.r1};
  if (a.r1 < 1 && a.r2 < 1) return Band{a.r2, 1 / a.r1};
  return Band{1, 0};
}

double bondNumber(double gamma, double g, double R1, double rho1, double cos1, double R2, double rho2,
                  double cos2) {
  const double Re = std::isinf(R2) ? 2 * R1 : 2 * R1 * R2 / (R1 + R2);
  const double m1 = R1 * R1 * R1 * rho1;
  const double mmin = std::isinf(R2) ? m1 : std::min(m1, R2 * R2 * R2 * rho2);
  return 3 * gamma * Re * std::min(cos1, cos2) / (2 * g * mmin);
}

double vdwBondNumber(double gamma12, double g, double R1, double rho1, double R2, double rho2) {
  const double Rs = std::isinf(R2) ? R1 : R1 * R2 / (R1 + R2);
  const double m1 = R1 * R1 * R1 * rho1;
  const double mmin = std::isinf(R2) ? m1 : std::min(m1, R2 * R2 * R2 * rho2);
  return 2 * kPi * gamma12 * Rs / (4.0 / 3.0 * kPi * g * mmin);
}

double collisionNumber(double gamma, double cos_theta, double R, double rho, double lambda2, double shear_rate) {
  return 2 * gamma * cos_theta / (rho * R * R * R * lambda2 * shear_rate * shear_rate);
}

// ---------------------------------------------------------------------------------------------

namespace {

double gravityMagnitude(const Scene& s) {
  const auto& g = s.run.gravity;
  return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

struct Ordered {
  int i1, i2;  // scene indices of the small (1) and large (2) species
  const SpeciesSpec& s1;
  const SpeciesSpec& s2;
};

Ordered order(const Scene& s) {
  const int a = s.species[0].radius <= s.species[1].radius ? 0 : 1;
  return {a, 1 - a, s.species[size_t(a)], s.species[size_t(1 - a)]};
}

Report capillaryReport(const Scene& s, const Options& opt, double g) {
  const Ordered o = order(s);
  const double gamma = s.cohesion.surface_tension;
  auto cosd = [](double deg) { return std::cos(deg * kPi / 180.0); };
  const double c1 = cosd(o.s1.contact_angle_deg), c2 = cosd(o.s2.contact_angle_deg), cw = cosd(s.wall.contact_angle_deg);
  Report r;
  r.effect = "capillary";
  r.strength_name = "lambda = cos(theta1)/cos(theta2)";
  r.small = o.i1;
  r.large = o.i2;
  r.alpha = o.s1.density / o.s2.density;
  r.beta = o.s1.radius / o.s2.radius;
  r.x = c1 / c2;
  const double R1 = o.s1.radius, R2 = o.s2.radius, p1 = o.s1.density, p2 = o.s2.density;
  auto bo = [&](bool wet, double Ra, double pa, double ca, double Rb, double pb, double cb) {
    return wet ? bondNumber(gamma, g, Ra, pa, ca, Rb, pb, cb) : 0.0;
  };
  const double b11 = bo(o.s1.wet, R1, p1, c1, R1, p1, c1);
  const double b22 = bo(o.s2.wet, R2, p2, c2, R2, p2, c2);
  const double b12 = bo(o.s1.wet && o.s2.wet, R1, p1, c1, R2, p2, c2);
  r.pairs = {{"small-small", b11}, {"large-large", b22}, {"small-large", b12},
             {"small-wall", bo(o.s1.wet && s.wall.wet, R1, p1, c1, kInf, 0, cw)},
             {"large-wall", bo(o.s2.wet && s.wall.wet, R2, p2, c2, kInf, 0, cw)}};
  if (o.s1.wet && o.s2.wet) {
    r.stat = staticRatios(r.alpha, r.beta, r.x);
    r.dyn = dynamicRatios(r.alpha, r.beta, r.x);
  } else {
    // No unlike bridge: the mixing interaction is absent, every like bridge dominates it.
    r.stat.r1 = r.dyn.r1 = b11 > 0 ? kInf : 0.0;
    r.stat.r2 = r.dyn.r2 = b22 > 0 ? kInf : 0.0;
    r.notes.push_back("one species is dry (wet = false): no small-large bridges, so any like bridge "
                      "outweighs the mixing interaction");
  }
  r.has_dynamic = true;
  if (s.wall.wet)
    r.notes.push_back("the wall is wet: the source's drum was silane-treated so that particles do not stick "
                      "to it (seed README); consider wall.wet = false");
  // Shear rate for Co: given, or the tumbler's flowing-layer estimate (flux balance u delta/2 =
  // omega R^2/2 with the layer thickness delta = R/5 and a linear profile: shear = 2 omega R^2/delta^2).
  r.lambda2 = opt.lambda2;
  if (opt.shear_rate > 0) {
    r.shear_rate = opt.shear_rate;
    r.shear_source = "given";
  } else if (s.kind == SceneKind::Tumbler && s.tumbler.rpm != 0) {
    const double w = std::abs(s.tumbler.rpm) * 2 * kPi / 60.0, R = 0.5 * s.tumbler.diameter;
    const double delta = 0.2 * R;
    r.shear_rate = 2 * w * R * R / (delta * delta);
    r.shear_source = "tumbler estimate 2 omega R^2/delta^2, delta = R/5";
  } else if (s.kind == SceneKind::ShearCell && s.shear.lid_speed > 0) {
    // Uniform shear across the bed: U / bed_height (a run measures the real, localised rate).
    r.shear_rate = s.shear.lid_speed / s.shear.bed_height;
    r.shear_source = "shear cell estimate lid_speed/bed_height";
  }
  if (r.shear_rate > 0) {
    r.co11 = o.s1.wet ? collisionNumber(gamma, c1, R1, p1, r.lambda2, r.shear_rate) : 0.0;
    r.co22 = o.s2.wet ? collisionNumber(gamma, c2, R2, p2, r.lambda2, r.shear_rate) : 0.0;
    r.weight_to_collision = 4 * g / (3 * r.lambda2 * r.shear_rate * r.shear_rate * R2);
    r.governing = r.weight_to_collision >= 1 ? Diagram::Static : Diagram::Dynamic;
  } else {
    r.notes.push_back("no shear rate (give --shear-rate): the static (Bo_g) diagram governs");
  }
  return r;
}

Report vdwReport(const Scene& s, double g) {
  const Ordered o = order(s);
  const bool jkr = adhesiveNormal(s);
  // Gamma from the JKR work of adhesion, or from the Hamaker constant: Gamma = A / (12 pi D0^2)
  // (Israelachvili), D0 = the scene's van der Waals minimum separation.
  const double d0 = s.cohesion.vdw_min_separation;
  auto G = [&](const SpeciesSpec& sp) { return jkr ? sp.surface_energy : sp.hamaker / (12 * kPi * d0 * d0); };
  const double G1 = G(o.s1), G2 = G(o.s2);
  const double Gw = jkr ? s.wall.surface_energy : s.wall.hamaker / (12 * kPi * d0 * d0);
  Report r;
  r.effect = jkr ? "adhesion (JKR surface energy)" : "van_der_waals (Hamaker)";
  r.strength_name = "phi = sqrt(Gamma11/Gamma22)";
  r.small = o.i1;
  r.large = o.i2;
  r.alpha = o.s1.density / o.s2.density;
  r.beta = o.s1.radius / o.s2.radius;
  const double R1 = o.s1.radius, R2 = o.s2.radius, p1 = o.s1.density, p2 = o.s2.density;
  // A [[pair]] table's surface_energy (JKR) or hamaker (van der Waals) replaces the pair's rule
  // sqrt(Gamma_a Gamma_b), as it does in the laws (src/model_factory.hpp).
  const int wall = int(s.species.size());
  bool overridden = false;  // a particle pair's Gamma is not the rule's
  auto pairG = [&](int a, int b, double rule) {
    for (const PairSpec& ps : s.pairs) {
      if (ps.a != std::min(a, b) || ps.b != std::max(a, b)) continue;
      const std::optional<double>& v = jkr ? ps.surface_energy : ps.hamaker;
      if (!v) continue;
      if (b != wall) overridden = true;
      return jkr ? *v : *v / (12 * kPi * d0 * d0);
    }
    return rule;
  };
  const double G11 = pairG(o.i1, o.i1, G1), G22 = pairG(o.i2, o.i2, G2), G12 = pairG(o.i1, o.i2, std::sqrt(G1 * G2));
  r.pairs = {{"small-small", vdwBondNumber(G11, g, R1, p1, R1, p1)},
             {"large-large", vdwBondNumber(G22, g, R2, p2, R2, p2)},
             {"small-large", vdwBondNumber(G12, g, R1, p1, R2, p2)},
             {"small-wall", vdwBondNumber(pairG(o.i1, wall, std::sqrt(G1 * Gw)), g, R1, p1, kInf, 0)},
             {"large-wall", vdwBondNumber(pairG(o.i2, wall, std::sqrt(G2 * Gw)), g, R2, p2, kInf, 0)}};
  if (!(G11 > 0) || !(G22 > 0) || !(G12 > 0))
    throw SceneError(s.source + ": the van der Waals Bond number needs a surface energy (or Hamaker constant) > 0 "
                     "for both species and their pair");
  r.x = std::sqrt(G11 / G22);
  r.stat = vdwRatios(r.alpha, r.beta, r.x);
  if (overridden) {  // eq. 8.25-8.26 assume Gamma_12 = sqrt(Gamma_11 Gamma_22): use the Bond numbers themselves
    r.stat.r1 = r.pairs[0].bond / r.pairs[2].bond;
    r.stat.r2 = r.pairs[1].bond / r.pairs[2].bond;
    r.notes.push_back("[[pair]] overrides Gamma of a particle pair: R1 = Bo11/Bo12 and R2 = Bo22/Bo12 from the "
                      "Bond numbers, not eq. 8.25-8.26 (which assume Gamma12 = sqrt(Gamma11 Gamma22))");
  }
  r.governing = Diagram::VanDerWaals;
  return r;
}

std::string num(double v, int prec = 3) {
  if (std::isinf(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

}  // namespace

std::vector<Report> analyse(const Scene& s, const Options& opt) {
  const bool cap = s.cohesion.capillary, vdw = s.cohesion.van_der_waals || adhesiveNormal(s);
  if (!cap && !vdw)
    throw SceneError(s.source + ": a dry scene has no Bond number: the phase prediction needs model.cohesion = "
                     "[\"capillary\"] (liquid bridges, eq. 6.1) or van der Waals cohesion (\"van_der_waals\" or "
                     "model.normal = \"thornton_ning\", eq. 8.22)");
  if (s.species.size() != 2)
    throw SceneError(s.source + ": the phase prediction is for binary mixtures; the scene has " +
                     std::to_string(s.species.size()) + " species (allowed: exactly 2)");
  const double g = gravityMagnitude(s);
  if (!(g > 0))
    throw SceneError(s.source + ": run.gravity is zero: a Bond number compares cohesion with weight, which "
                     "needs gravity");
  if (opt.shear_rate < 0 || !(opt.lambda2 > 0))
    throw SceneError("phase: --shear-rate must be >= 0 and --lambda2 > 0");
  std::vector<Report> out;
  if (cap) out.push_back(capillaryReport(s, opt, g));
  if (vdw) out.push_back(vdwReport(s, g));
  return out;
}

std::string formatReports(const std::vector<Report>& reps) {
  std::ostringstream o;
  for (const Report& r : reps) {
    o << "cohesion: " << r.effect << "   (species 1 = scene species " << r.small << ", the smaller; 2 = species "
      << r.large << ")\n";
    o << "  alpha = rho1/rho2 = " << num(r.alpha) << "   beta = R1/R2 = " << num(r.beta) << "   " << r.strength_name
      << " = " << num(r.x) << "\n";
    o << "  pair          Bond number\n";
    for (const auto& p : r.pairs) {
      char line[96];
      std::snprintf(line, sizeof line, "  %-12s  %s\n", p.name.c_str(), p.bond > 0 ? num(p.bond, 4).c_str() : "0 (no cohesion)");
      o << line;
    }
    const Diagram sd = r.has_dynamic ? Diagram::Static : Diagram::VanDerWaals;
    o << "  " << diagramName(sd) << ": R1 = " << num(r.stat.r1) << ", R2 = " << num(r.stat.r2) << "  -> phase "
      << phaseName(r.stat.phase()) << "\n";
    if (r.has_dynamic)
      o << "  " << diagramName(Diagram::Dynamic) << ": R1 = " << num(r.dyn.r1) << ", R2 = " << num(r.dyn.r2)
        << "  -> phase " << phaseName(r.dyn.phase()) << "\n";
    if (r.shear_rate > 0)
      o << "  shear rate " << num(r.shear_rate) << " 1/s (" << r.shear_source << "), lambda2 = " << num(r.lambda2)
        << ": Co11 = " << num(r.co11) << ", Co22 = " << num(r.co22)
        << ", weight/collision force (large) = " << num(r.weight_to_collision) << "\n";
    o << "  governing diagram: " << diagramName(r.governing) << "\n";
    o << "  PREDICTED PHASE: " << phaseName(r.predicted())
      << (r.predicted() == Phase::M ? " (cohesion mitigates segregation: more mixed than dry)\n"
                                    : " (cohesion enhances segregation: more segregated than dry)\n");
    for (const auto& n : r.notes) o << "  note: " << n << "\n";
  }
  return o.str();
}

std::string reportsJson(const std::vector<Report>& reps) {
  nlohmann::json a = nlohmann::json::array();
  auto fin = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json("inf"); };
  for (const Report& r : reps) {
    nlohmann::json j;
    j["effect"] = r.effect;
    j["species_small"] = r.small;
    j["species_large"] = r.large;
    j["alpha"] = r.alpha;
    j["beta"] = r.beta;
    j["strength_ratio"] = {{"name", r.strength_name}, {"value", r.x}};
    for (const auto& p : r.pairs) j["bond_number"][p.name] = p.bond;
    j[r.has_dynamic ? "static" : "van_der_waals"] = {{"R1", fin(r.stat.r1)}, {"R2", fin(r.stat.r2)},
                                                     {"phase", phaseName(r.stat.phase())}};
    if (r.has_dynamic)
      j["dynamic"] = {{"R1", fin(r.dyn.r1)}, {"R2", fin(r.dyn.r2)}, {"phase", phaseName(r.dyn.phase())}};
    if (r.shear_rate > 0)
      j["collision"] = {{"shear_rate", r.shear_rate}, {"shear_rate_source", r.shear_source}, {"lambda2", r.lambda2},
                        {"Co11", r.co11}, {"Co22", r.co22}, {"weight_to_collision_large", r.weight_to_collision}};
    j["governing_diagram"] = diagramName(r.governing);
    j["predicted_phase"] = phaseName(r.predicted());
    j["notes"] = r.notes;
    a.push_back(j);
  }
  return a.dump(2);
}

}  // namespace dem::phase

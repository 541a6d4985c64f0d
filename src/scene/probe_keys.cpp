// [probe] (kind = "probe"): its keys, defaults and ranges, and the checks that tie them to the
// species and [run]. The path and the meaning of every key are in src/scene.hpp (ProbeSpec),
// docs/probe.md and docs/scene-format.md. The checks that need the time step and the law's range
// (the path speeds against the law's resolution) are made by the driver (src/drivers/probe.hpp).
#include <algorithm>
#include <cmath>
#include <string>

#include "scene.hpp"
#include "scene/reader.hpp"
#include "scene/validate.hpp"

namespace dem::scene_detail {

const Keys kProbeKeys = {"partner",         "species",        "partner_species",         "start_gap",
                         "max_overlap",     "min_gap",        "approach_speed",          "hold_time",
                         "tangential_displacement", "tangential_speed", "retract_speed", "retract_gap",
                         "samples"};

namespace {

/// The runtime guard's overlap limit (SimulationParams::max_overlap_fraction) x the smaller radius.
constexpr double kProbeOverlapLimit = 0.3;

/// Exactly one of max_overlap (> 0 m) or min_gap (>= 0 m): where the approach turns.
void readTurningPoint(ProbeSpec& p, const Reader& r, double r_small) {
  const bool ov = r.has("max_overlap"), gap = r.has("min_gap");
  const std::string one_of = "give exactly one of probe.max_overlap (m, the approach goes into contact to this "
                             "overlap) or probe.min_gap (m, the approach stops at this surface gap)";
  if (ov && gap) r.reject("min_gap", "probe.max_overlap is given too; " + one_of);
  if (!ov && !gap)
    r.missing("max_overlap", "a number > 0 m (the deepest overlap of the path), or instead probe.min_gap "
                             "(m, >= 0: the smallest surface gap, for a path that stays out of contact)");
  if (ov) {
    p.max_overlap = r.real("max_overlap", kPositive, "m");
    p.min_gap = -1;
    const double limit = kProbeOverlapLimit * r_small;
    if (!(p.max_overlap < limit))
      r.reject("max_overlap", "must be < " + shortestDouble(kProbeOverlapLimit) + " x the smaller radius of the pair = " +
                                  shortestDouble(limit) + " m (the runtime guard's max_overlap_fraction)");
  } else {
    p.min_gap = r.real("min_gap", kNonNegative, "m");
    p.max_overlap = 0;
  }
}

}  // namespace

void validateProbe(Scene& s, const toml::table* t, const Reader& run) {
  Reader r(s.source, t, "probe");
  r.onlyKeys(kProbeKeys);
  ProbeSpec& p = s.probe;
  {
    const Keys partners = {"particle", "plane"};
    p.partner = partners[r.choice("partner", partners, 0)];
  }
  const bool plane = p.partner == "plane";
  const long long last = static_cast<long long>(s.species.size()) - 1;
  p.species = static_cast<int>(r.integer("species", 0, last, 0));
  if (plane && r.has("partner_species"))
    r.reject("partner_species", "only used when probe.partner = \"particle\" (the partner is a plane wall)");
  p.partner_species = static_cast<int>(r.integer("partner_species", 0, last, p.species));
  const double ra = s.species[std::size_t(p.species)].radius;
  const double r_small = plane ? ra : std::min(ra, s.species[std::size_t(p.partner_species)].radius);

  p.start_gap = r.real("start_gap", kNonNegative, "m", 0.0);
  readTurningPoint(p, r, r_small);
  const double turn_gap = p.min_gap >= 0 ? p.min_gap : -p.max_overlap;
  if (p.min_gap >= 0 && !(p.min_gap < p.start_gap))
    r.reject("min_gap", "must be < probe.start_gap = " + shortestDouble(p.start_gap) +
                            " m (the approach moves the surfaces closer; raise probe.start_gap)");
  p.approach_speed = r.real("approach_speed", kPositive, "m/s");
  p.hold_time = r.real("hold_time", kNonNegative, "s", 0.0);

  p.tangential_displacement = r.real("tangential_displacement", kNonNegative, "m (0 = no tangential loop)", 0.0);
  if (p.tangential_displacement > 0) {
    if (!r.has("tangential_speed"))
      r.missing("tangential_speed", "a number > 0 m/s when probe.tangential_displacement > 0 (the speed along "
                                    "the loop 0 -> +A -> -A -> +A)");
    p.tangential_speed = r.real("tangential_speed", kPositive, "m/s");
    if (!(p.tangential_displacement < r_small))
      r.reject("tangential_displacement", "must be < the smaller radius of the pair = " + shortestDouble(r_small) +
                                              " m (a contact-scale loop)");
  } else if (r.has("tangential_speed")) {
    r.reject("tangential_speed", "only used with probe.tangential_displacement > 0 (set it, or remove "
                                 "tangential_speed)");
  }

  p.retract_speed = r.real("retract_speed", kPositive, "m/s (default: probe.approach_speed)", p.approach_speed);
  p.retract_gap = r.real("retract_gap", kNonNegative, "m");
  if (!(p.retract_gap > turn_gap))
    r.reject("retract_gap", "must be > the turning point's gap = " + shortestDouble(turn_gap) +
                                " m (" + (p.min_gap >= 0 ? "probe.min_gap" : "-probe.max_overlap") +
                                "; the retraction moves the surfaces apart)");
  p.samples = static_cast<int>(r.integer("samples", 2, 10000000, p.samples));

  // The path is kinematic: gravity plays no part and is switched off.
  if (run.has("gravity"))
    run.reject("gravity", "kind = \"probe\" drives both bodies kinematically and switches gravity off; remove "
                          "run.gravity");
  s.run.gravity = {0.0, 0.0, 0.0};
}

}  // namespace dem::scene_detail

// A scene: everything a run needs, parsed from a TOML file (SI units) and validated on the host.
// Every key is documented in docs/scene-format.md. Parsing never silently defaults a required
// key; errors name the file, the key, the value and what is allowed (dem::SceneError).
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LammpsData;  // io/lammps_data.hpp

struct SpeciesSpec {
  std::string name;
  double radius = 0;          ///< [m]
  double density = 0;         ///< [kg/m^3]
  double youngs_modulus = 0;  ///< [Pa]
  double poisson_ratio = 0;   ///< [-], 0 <= nu < 0.5
  double friction = 0;        ///< particle-particle sliding friction mu [-]
  double yield_stress = 0;    ///< contact yield pressure for Thornton [Pa]; required when normal = thornton
  double fraction = 1.0;      ///< tumbler: volume fraction of the fill (fractions sum to 1)
  // Cohesion (used only when the scene enables the effect; see CohesionSpec):
  bool wet = true;                ///< capillary/lubrication: this species carries liquid
  double contact_angle_deg = 0;   ///< capillary: liquid-solid contact angle [deg], 0 <= theta < 90
  double surface_energy = 0;      ///< thornton_ning: work of adhesion Gamma [J/m^2] (> 0 when enabled)
  double hamaker = 0;             ///< van_der_waals: Hamaker constant [J] (> 0 when enabled)
  double charge = 0;              ///< coulomb: particle charge [C]
  // Rolling resistance (used only with model.rolling; pair values are the arithmetic mean):
  double rolling_friction = 0;    ///< rolling friction coefficient mu_r [-]
  double rolling_damping = 0.3;   ///< epsd: rolling damping ratio eta_r [-]
};

struct WallSpec {           ///< material of every wall (drum, planes)
  double youngs_modulus = 0;
  double poisson_ratio = 0;
  double friction = 0;
  double yield_stress = 0;  ///< 0 = wall never yields (yield is then set by the particle)
  bool wet = true;
  double contact_angle_deg = 0;
  double surface_energy = 0;
  double hamaker = 0;
  double rolling_friction = 0;
  double rolling_damping = 0.3;
};

/// [[pair]]: per-pair material overrides for two species, or a species and the wall (docs/scene-format.md).
/// Each set key replaces the combining rule of the two bodies for that pair, in both orders (a, b)
/// and (b, a); unset keys keep the rule. Keys whose effect is off are inert.
struct PairSpec {
  int a = 0, b = 0;  ///< species indices, a <= b; b == Scene::species.size() is the wall
  std::optional<double> friction;          ///< sliding friction mu (rule: the smaller of the two) [-]
  std::optional<double> yield_stress;      ///< contact yield pressure p_y (rule: the smaller positive) [Pa]
  std::optional<double> surface_energy;    ///< thornton_ning: work of adhesion Gamma (rule: sqrt(G_a G_b)) [J/m^2]
  std::optional<double> hamaker;           ///< van_der_waals: A_ab (rule: sqrt(A_a A_b)) [J]
  std::optional<double> rolling_friction;  ///< rolling mu_r (rule: the arithmetic mean) [-]
  std::optional<double> rolling_damping;   ///< epsd eta_r (rule: the arithmetic mean) [-]
};

/// Additive cohesive effects, enabled by name in model.cohesion = [...]; each has its own table.
struct CohesionSpec {
  bool capillary = false;      ///< [capillary] pendular liquid bridges (Laplace-Young tables)
  bool lubrication = false;    ///< [lubrication] viscous normal + Goldman tangential
  bool van_der_waals = false;  ///< [van_der_waals] Hamaker non-contact attraction
  bool coulomb = false;        ///< [coulomb] electrostatic forces between charged particles
  // [capillary]
  double surface_tension = 0;            ///< gamma [N/m] (required when capillary)
  double bridge_volume_fraction = 1e-3;  ///< bridge volume / volume of the larger particle
  int table_points = 64;                 ///< F(S) table resolution per species pair
  bool liquid_conserved = false;         ///< liquid = "conserved": bridges take and return film liquid
  double film_volume_fraction = 3e-3;    ///< conserved: initial film / particle volume (wet species)
  int volume_levels = 24;                ///< conserved: tables at this many bridge volumes
  double min_bridge_fraction = 0.01;     ///< conserved: smallest bridge / bridge_volume_fraction volume
  // [lubrication]
  double viscosity = 0;        ///< liquid dynamic viscosity [Pa s] (required when lubrication)
  double lub_min_gap = 1e-3;   ///< regularisation: minimum gap / R* [-]
  double lub_max_gap = 0.1;    ///< cut-off gap / R* [-]
  // [van_der_waals]
  double vdw_min_separation = 4e-10;  ///< [m]
  double vdw_cutoff = 0;              ///< cut-off gap [m] (0 = automatic: 0.1 x smallest radius)
  // [coulomb]
  double relative_permittivity = 1.0;
  double coulomb_cutoff = 0;          ///< centre distance [m] (required when coulomb)
  // [adhesion] (thornton_ning)
  double adhesion_damping = 0;        ///< contact damping coefficient [-], 0 = off
  bool any() const { return capillary || lubrication || van_der_waals || coulomb; }
};

struct RunSpec {
  double dt_fraction = 0.2;        ///< time step as a fraction of the Rayleigh step (eq. 4.3)
  double dt = 0;                   ///< absolute time step [s]; > 0 overrides dt_fraction (0 = unset)
  double max_impact_speed = 1.0;   ///< largest expected impact speed, for the collision-time check [m/s]
  double duration = 0;             ///< simulated time [s] (impact); tumbler uses revolutions
  double snapshot_interval = 0;    ///< simulated time between HDF5 snapshots [s]; 0 = start and end only
  double series_interval = 0;      ///< simulated time between time-series rows [s]
  double skin = 0.05;              ///< neighbour skin as a fraction of the smallest diameter (docs/accuracy.md)
  int reorder_every = 20;          ///< reorder particles by cell every k-th rebuild (0 = never)
  unsigned long long seed = 1;     ///< random seed (insertion)
  std::array<double, 3> gravity{0.0, -9.81, 0.0};
  bool png_each_snapshot = false;  ///< tumbler: draw a PNG at each snapshot, not only at the end
  double checkpoint_interval = 0;  ///< simulated time between checkpoints [s]; 0 = only on SIGINT/SIGTERM
  double checkpoint_wall_interval = 0;  ///< wall-clock time between checkpoints [s]; 0 = off (either cadence may fire)
};

struct TumblerSpec {
  double diameter = 0;       ///< drum inner diameter [m]
  double depth = 0;          ///< periodic depth along the drum axis (z) [m]
  double fill_fraction = 0;  ///< fraction of the drum cross-section filled by the bed (bulk) [-]
  double rpm = 0;            ///< rotation rate [rev/min]; positive = counter-clockwise about +z
  double revolutions = 0;    ///< run length [rev]
  /// "segregated" (species 0 left, 1 right), "mixed" (random mixture, species drawn per particle)
  /// or "blocks" (single-species lattice blocks of 1-4 large diameters, alternating at random)
  std::string initial = "segregated";
  int segregation_cells = 0; ///< IS grid cells across the diameter (0 = automatic, ~3 large diameters)
  bool until_stationary = false;  ///< after `revolutions`, go on until IS (Li) is stationary, up to max_revolutions
  double max_revolutions = 0;     ///< the cap of an until_stationary run [rev] (> revolutions; 0 when off)
};

struct ImpactSpec {
  std::string target = "plane";  ///< "plane" (sphere on a wall) or "sphere" (two spheres)
  double speed = 0;              ///< impact speed [m/s]
  double angle_deg = 0;          ///< incidence angle from the normal [deg], 0 <= angle < 90
  double spin = 0;               ///< initial angular velocity of the projectile [rad/s]
  int species = 0;               ///< projectile species index
  int target_species = 0;        ///< target sphere's species index (target = "sphere")
};

/// [box] (kind = "box"): particles from a data file in an orthogonal box; a non-periodic axis
/// has plane walls at lo and hi.
struct BoxSpec {
  std::array<bool, 3> periodic{false, false, false};
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};  ///< the data file's box unless overridden
  long long steps = 0;                              ///< run length [steps]
};

/// [initial]: where the particles come from (empty = the scene kind's own insertion).
struct InitialSpec {
  std::string lammps_data;  ///< absolute path of a LAMMPS atom_style sphere data file
  /// Push overlapping particles apart before step 0 (dynamics frozen; src/relax_overlaps.hpp)
  /// until the largest overlap is <= relax_target x the smaller radius of its pair.
  bool relax_overlaps = false;
  double relax_target = 0.01;        ///< (0, 0.3): stop when every overlap / smaller radius <= this
  int relax_max_iterations = 10000;  ///< refuse the scene when not converged after this many sweeps
};

/// [shear_cell] (kind = "shear_cell"): a pseudo-2-D slab of the annular shear cell of Li (2005)
/// sec. 7.3. Frame: x streamwise (periodic, length `length`), y vertical (gravity must be along
/// -y), z across the gap (plane walls at z = 0 and z = width, or periodic). A fixed rough floor
/// (beads on the plane y = 0) and a rough lid (beads under a plane) that moves streamwise at a
/// prescribed speed and is free vertically: a rigid body of mass lid_mass_per_area x L x W under
/// gravity, the extra pressure and an optional damper (src/scene/shear_cell_setup.hpp).
struct ShearCellSpec {
  double length = 0;                 ///< streamwise periodic length L [m]
  double width = 0;                  ///< gap width W along z [m]
  std::string side_walls = "planes"; ///< "planes" (frictional walls at z = 0, W: the cylinders) or "periodic"
  double bed_height = 0;             ///< height of the settled bed to fill (bulk solid fraction 0.58) [m]
  std::string initial = "layered";   ///< "layered" (larger species at the bottom, as the experiment) or "mixed"
  double lid_speed = 0;              ///< lid streamwise speed U [m/s] (set directly, or from rps)
  double rps = 0;                    ///< ring rotation rate [rev/s]; U = 2 pi mean_radius rps
  double mean_radius = 0;            ///< annulus mean radius for rps [m]
  double lid_mass_per_area = 0;      ///< lid mass / (L W) [kg/m^2] (Li's 2.0 kg ring: 149 kg/m^2 = 1.46 kPa)
  double lid_pressure = 0;           ///< extra normal pressure on the lid [Pa]
  double lid_damping = 0;            ///< damping rate gamma of the lid's vertical motion: F = -gamma M V_y [1/s]
  double load_ramp = 0;              ///< the lid load (weight + pressure) rises linearly from 0 over this time [s]
  double settle_time = 0;            ///< time under load before the lid starts moving streamwise [s]
  double speed_ramp = 0;             ///< the lid speed rises linearly from 0 to U over this time after settle_time [s]
  double approach_speed = 0.02;      ///< while settling the lid is lowered at most this fast [m/s] (0 = dropped freely)
  double mold_radius = 0;            ///< radius of the floor and lid beads [m] (0 = the largest species radius)
  double mold_coverage = 0.5;        ///< projected area fraction of floor and lid covered by beads [-]
  int profile_bins = 0;              ///< height bins of the profiles (0 = one per largest particle diameter)
  int segregation_cells = 0;         ///< IS cells along x (side view; 0 = automatic, ~3 large diameters)
  bool until_stationary = false;     ///< after run.duration of shearing, go on until IS is stationary
  double max_duration = 0;           ///< the cap of an until_stationary run: shearing time [s]
};

/// [probe] (kind = "probe"): a pair of bodies, a moving particle and a partner (a fixed particle
/// or a plane wall), driven kinematically along a prescribed path of separation (approach, hold,
/// optional tangential loop, retraction) while the contact force is recorded against gap and
/// tangential displacement (src/drivers/probe.hpp, src/analysis/probe.hpp, docs/probe.md).
/// Exactly one of max_overlap (> 0: the turning point is an overlap) or min_gap (>= 0: a gap).
struct ProbeSpec {
  std::string partner = "particle";    ///< "particle" (a fixed sphere) or "plane" (a plane wall)
  int species = 0;                     ///< species index of the moving particle
  int partner_species = 0;             ///< species index of the fixed particle (partner = "particle")
  double start_gap = 0;                ///< surface gap where the approach starts [m]
  double max_overlap = 0;              ///< turning point as an overlap [m] (0 when min_gap is given)
  double min_gap = -1;                 ///< turning point as a gap [m] (< 0 when max_overlap is given)
  double approach_speed = 0;           ///< normal speed while approaching [m/s]
  double hold_time = 0;                ///< time held at the turning point before the tangential loop [s]
  double tangential_displacement = 0;  ///< amplitude A of the loop 0 -> +A -> -A -> +A [m] (0 = none)
  double tangential_speed = 0;         ///< tangential speed along the loop [m/s] (> 0 when A > 0)
  double retract_speed = 0;            ///< normal speed while retracting [m/s] (default approach_speed)
  double retract_gap = 0;              ///< surface gap where the retraction ends [m]
  int samples = 2000;                  ///< rows written to probe.csv / the HDF5 table (every step is analysed)
};

enum class SceneKind { Impact, Tumbler, Box, ShearCell, Probe };

struct Scene {
  std::string source;   ///< file the scene came from (for messages)
  std::string text;     ///< the TOML text after overrides (stored in outputs and checkpoints)
  SceneKind kind = SceneKind::Tumbler;
  std::vector<SpeciesSpec> species;
  WallSpec wall;
  std::vector<PairSpec> pairs;         ///< [[pair]] overrides (at most one per unordered pair)
  std::string normal = "thornton";     ///< model.normal: a normal law's name (include/dem/laws/registry.hpp)
  std::string tangential = "mindlin";  ///< model.tangential: a tangential law's name
  std::string rolling = "none";        ///< model.rolling: a rolling law's name
  CohesionSpec cohesion;
  RunSpec run;
  TumblerSpec tumbler;
  ImpactSpec impact;
  BoxSpec box;
  ShearCellSpec shear;  ///< [shear_cell]
  ProbeSpec probe;      ///< [probe]
  InitialSpec initial;
  /// The particles of initial.lammps_data, read and checked while parsing (null without one).
  /// Species radius/density are then the largest radius / mean density of that type's atoms.
  std::shared_ptr<const LammpsData> data;
};

/// Parse and validate. `overrides` are "dotted.key=value" strings from `--set` applied before
/// validation (value is parsed as TOML: numbers, booleans, "strings", [arrays]).
Scene loadScene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parseScene(const std::string& toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides = {});

}  // namespace dem

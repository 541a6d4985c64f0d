// The box driver (kind = "box"): particles from a LAMMPS data file in a periodic or walled box,
// templated on the backend (the model is behind SimulationApi, src/simulation_api.hpp). Host only;
// instantiated through src/run_impl.hpp.
#pragma once
#include <cstdio>
#include <string>

#include "drivers/common.hpp"

namespace dem {

/// kind = "box": particles from a LAMMPS data file, box.steps steps, series of kinetic energy
/// and contacts, snapshots every run.snapshot_interval, checkpoints like the tumbler.
template <class Exec>
void runBox(const Scene& scene, const SceneSetup& su, const RunOptions& opt, const SimulationFactory<Exec>& make) {
  using Sim = SimulationApi<Exec>;
  const std::unique_ptr<SimulationApi<Exec>> owned = make(scene, su, int(scene.species.size()));
  SimulationApi<Exec>& sim = *owned;
  SnapshotWriter writer(opt.out_dir, scene.text, opt.force);
  HostState<Sim> hs(sim.particles());
  CsvWriter series(opt.out_dir + "/series.csv", {"time", "kinetic_energy", "contacts"});
  auto row = [&]() { series.row({sim.time(), hs.kineticEnergy(), double(sim.contactCount())}); };
  SteppingLoop<Sim> loop(sim, scene, opt, writer);  // resumes from --resume if given
  hs.pull(sim);
  row();
  writer.write(hs.snapshot(sim.time(), sim.stepCount()));
  const double dt = sim.dt();
  const long total = long(su.steps);
  const long snap_every =
      scene.run.snapshot_interval > 0 ? std::max(1L, long(std::llround(scene.run.snapshot_interval / dt))) : total;
  const long series_every = scene.run.series_interval > 0
                                ? std::max(1L, long(std::llround(scene.run.series_interval / dt)))
                                : std::max(1L, total / 100);
  Progress prog(total, opt.progress_seconds, opt.quiet);
  if (!opt.quiet)
    std::fprintf(stderr,
                 "[dem] box: %d particles from %s, periodic %c%c%c, dt = %.3g s (%.3g of Rayleigh, %.1f steps per "
                 "collision), %ld steps, %s, %s\n",
                 int(hs.n()), scene.initial.lammps_data.c_str(), scene.box.periodic[0] ? 'x' : '-',
                 scene.box.periodic[1] ? 'y' : '-', scene.box.periodic[2] ? 'z' : '-', dt, su.timestep.fraction,
                 su.timestep.steps_per_collision, total, sim.modelName().c_str(), backendName(opt.backend));
  double last_snap_time = sim.time();
  for (long s = sim.stepCount() + 1; s <= total; ++s) {
    loop.step(last_snap_time);
    const bool snap = s % snap_every == 0 || s == total;
    const bool ser = s % series_every == 0 || s == total;
    if (snap || ser) {
      hs.pull(sim);
      if (ser) row();
      if (snap) {
        writer.write(hs.snapshot(sim.time(), sim.stepCount()));
        last_snap_time = sim.time();
      }
    }
    loop.afterStep(s);
    prog.update(s, sim.time());
  }
  hs.pull(sim);
  const double wall = prog.elapsed();
  const KineticEnergy ke = hs.kinetic();
  nlohmann::json j;
  j["scene"] = scene.source;
  j["kind"] = "box";
  j["lammps_data"] = scene.initial.lammps_data;
  j["backend"] = backendName(opt.backend);
  j["threads"] = Exec().concurrency();
  j["model"] = sim.modelName();
  j["particles"] = hs.n();
  j["periodic"] = scene.box.periodic;
  j["box"] = {{"lo", {su.domain.lo[0], su.domain.lo[1], su.domain.lo[2]}},
              {"hi", {su.domain.hi[0], su.domain.hi[1], su.domain.hi[2]}}};
  j["dt"] = dt;
  j["dt_rayleigh"] = su.timestep.rayleigh;
  j["dt_fraction"] = su.timestep.fraction;
  j["steps_per_collision"] = su.timestep.steps_per_collision;
  j["steps"] = sim.stepCount();
  j["simulated_time"] = sim.time();
  j["neighbour_rebuilds"] = sim.rebuilds();
  j["final_contacts"] = sim.contactCount();
  j["final_listed_pairs"] = sim.listedPairs();
  j["final_interacting_pairs"] = sim.interactingCount();
  j["kinetic_energy"] = {{"translational", ke.translational}, {"rotational", ke.rotational}};
  j["final_kinetic_energy"] = ke.total();
  j["wall_seconds"] = wall;
  j["timing"] = timingJson(loop.timer(), hs.n(), int(Exec().concurrency()), backendName(opt.backend));
  addPhaseTimes(j["timing"], sim, loop.timer(), wall);
  hs.writeData(opt.out_dir + "/final.data", su, int(scene.species.size()), finalTitle(scene, sim.stepCount(), sim.time()));
  j["files"] = {{"snapshots", "particles.h5"}, {"paraview", "particles.xdmf"}, {"series", "series.csv"},
                {"final_data", "final.data"}};
  addLiquidJson(j, sim, su.init);
  addDecompositionJson(j, sim);
  j["accuracy"] = accuracyReport(scene, su.timestep.fraction);  // what these settings cost (issue 14)
  writeJsonAtomic(opt.out_dir + "/summary.json", j);
  if (!opt.quiet)
    std::fprintf(stderr, "[dem] box done: %ld steps in %.3g s of stepping (%.3g particle-steps/s, %.3g ns per particle-step); outputs in %s/\n",
                 loop.timer().steps(), loop.timer().seconds(), double(j["timing"]["particle_steps_per_second"]),
                 double(j["timing"]["ns_per_particle_step"]), opt.out_dir.c_str());
  loop.finished();
}

}  // namespace dem

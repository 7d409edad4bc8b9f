// summary.json of `lbdem run` (sim/run_summary.hpp).
#include "run_summary.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>

#include "lbdem/io/checkpoint.hpp"

namespace lbdem {
namespace {

/// The phases of Simulation::step(), the output writes and checks of the loop, and the rest of
/// the wall time (other_s), so that the timers add up to wall_time_s [s of wall time].
nlohmann::json timers_json(const Timers& t, const RunEnd& end) {
  const double phases = t.fluid + t.mapping + t.hydrodynamics + t.dem + t.loading + t.monitors;
  return {{"fluid_s", t.fluid},
          {"mapping_s", t.mapping},
          {"hydrodynamics_s", t.hydrodynamics},
          {"dem_s", t.dem},
          {"loading_s", t.loading},
          {"monitors_s", t.monitors},
          {"output_s", end.output_s},
          {"checks_s", end.checks_s},
          {"other_s", std::max(0.0, end.wall_time_s - phases - end.output_s - end.checks_s)}};
}

}  // namespace

nlohmann::json summary_json(const Simulation& sim, const Scene& scene, const MonitorRow& last_good,
                            const RunEnd& end) {
  nlohmann::json summary;
  summary["scene"] = scene.name;
  summary["status"] = end.status;
  if (!end.failure.empty()) summary["failure"] = end.failure;
  if (!end.signal.empty()) summary["signal"] = end.signal;
  if (end.failed) summary["last_good_output_step"] = end.last_good_step;
  summary["steps"] = sim.steps();
  summary["simulated_time_s"] = sim.time();
  // A restarted run times only its own process: wall time, timers and rates are of the steps
  // since the checkpoint.
  if (end.restarted_from_step >= 0) summary["restarted_from_step"] = end.restarted_from_step;
  if (end.checkpoint_step >= 0)
    summary["checkpoint"] = {{"file", io::kCheckpointFile}, {"step", end.checkpoint_step}};
  summary["wall_time_s"] = end.wall_time_s;
  summary["threads"] = omp_get_max_threads();
  summary["timers"] = timers_json(sim.timers(), end);
  if (sim.has_fluid()) {
    // The node updates of the fluid steps that ran over their wall time (frozen steps update
    // no node and take no fluid time).
    summary["fluid"] = {{"nx", sim.fluid()->nx()},
                        {"ny", sim.fluid()->ny()},
                        {"fluid_nodes", sim.fluid()->fluid_node_count()},
                        {"mlups", sim.fluid_node_updates() / std::max(sim.timers().fluid, 1e-12) / 1e6},
                        {"dx_m", sim.derived().units->dx()},
                        {"dt_s", sim.derived().units->dt()},
                        {"tau", sim.derived().tau}};
  }
  // Peak resident memory of the process (getrusage; Linux reports kB), against the two
  // population lattices' own size (9 directions × nx × ny values each, no halo or padding):
  // issue 10's performance target reads ≤ 1.5 × that.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  summary["memory"] = {{"peak_rss_bytes", double(usage.ru_maxrss) * 1024.0}};
  if (sim.has_fluid()) {
    const auto& p = sim.fluid()->params();
    const double value = p.precision == lbm::Precision::Float ? 4.0 : 8.0;
    const double populations = 2.0 * 9.0 * double(p.nx) * double(p.ny) * value;
    summary["memory"]["populations_bytes"] = populations;
    summary["memory"]["peak_rss_over_populations"] = double(usage.ru_maxrss) * 1024.0 / populations;
  }
  if (sim.has_dem()) {
    auto b = sim.dem()->breaks();
    const double dem_steps = double(sim.dem()->step_count() - end.dem_steps_at_start);
    summary["dem"] = {
        {"particles", sim.dem()->size()},
        {"dt_s", sim.dem()->dt()},
        {"substeps", sim.derived().dem_substeps},
        {"particle_steps_per_s", double(sim.dem()->size()) * dem_steps / std::max(sim.timers().dem, 1e-12)},
        {"inertial_number", sim.derived().inertial_number}};
    if (scene.bonds)
      summary["bonds"] = {{"remaining", sim.dem()->bond_count()},
                          {"breaks_total", b.total},
                          {"breaks_tension", b.tension},
                          {"breaks_shear", b.shear}};
  }
  // The monitors of the last good row (checked finite), not of a failed state.
  nlohmann::json final_monitors;
  for (std::size_t i = 0; i < last_good.names.size(); ++i)
    final_monitors[last_good.names[i]] =
        std::isfinite(last_good.values[i]) ? nlohmann::json(last_good.values[i]) : nlohmann::json();
  summary["final"] = final_monitors;
  return summary;
}

}  // namespace lbdem

// The simulation's part of a checkpoint (sim/simulation.hpp, io/checkpoint.hpp): its own clock
// and the steady-state measure, then each part in a fixed order, each through its own
// save/load (lattice/fluid_checkpoint.cpp, dem/dem_checkpoint.cpp,
// coupling/coupler_checkpoint.cpp, sim/loading_checkpoint.cpp), the force coefficients'
// windows last (diagnostics/force_coefficients_checkpoint.cpp). A part the scene does not have
// is absent from both sides. The wall-clock timers are not state (a restarted run's summary
// times only its own process).
#include "lbdem/core/archive.hpp"
#include "lbdem/sim/simulation.hpp"

namespace lbdem {

void Simulation::save(ArchiveWriter& w) const {
  w.value(time_);
  w.value(steps_);
  w.value(dt_);
  w.value(last_max_speed_);
  w.value(last_relative_change_);
  w.value(fluid_check_interval_);
  w.value(steps_health_.max_uu15), w.value(steps_health_.min_rho), w.value(steps_health_.finite);
  w.value(parts());
  if (fluid_) fluid_->save(w);
  if (dem_) dem_->save(w);
  if (coupler_) coupler_->save(w);
  loading_->save(w);
  w.value(coefficients_.has_value());
  if (coefficients_) coefficients_->save(w);
}

void Simulation::load(ArchiveReader& r) {
  fluid_changed();
  r.value(time_);
  r.value(steps_);
  if (r.value<double>() != dt_) throw CheckpointError("the checkpoint's time step is not the scene's");
  r.value(last_max_speed_);
  r.value(last_relative_change_);
  r.value(fluid_check_interval_);
  r.value(steps_health_.max_uu15), r.value(steps_health_.min_rho), r.value(steps_health_.finite);
  const auto parts = r.value<std::uint8_t>();
  if (parts != this->parts())
    throw CheckpointError("the checkpoint's parts (fluid, solids, coupling) are not the scene's");
  if (steps_ < 0 || fluid_check_interval_ <= 0)
    throw CheckpointError("the checkpoint's step count is corrupted");
  if (fluid_) fluid_->load(r);
  if (dem_) dem_->load(r);
  // After an excavation the checkpoint holds fewer discs than the scene made: the parts with a
  // per-disc list take the restored DEM's (the mapping's owners are the checkpoint's own).
  const bool excavated = dem_ && produced_ && produced_->produced().size() != dem_->size();
  if (coupler_) {
    int discs = 0;
    for (int b = 0; b < coupler_->bodies().size(); ++b) discs += coupler_->bodies()[b].particle >= 0;
    if (std::size_t(discs) != dem_->size()) coupler_->set_bodies(body_setup(), *dem_);
  }
  if (coupler_) coupler_->load(r, *dem_);
  loading_->load(r);
  if (excavated) {  // the latch starts again from the restored positions (as at any restart)
    produced_ = diagnostics::ProducedGrains::of(scene_);
    produced_->update(*dem_, loading_->stage());
  }
  if (r.value<bool>() != coefficients_.has_value())
    throw CheckpointError("the checkpoint's force coefficients are not the scene's");
  if (coefficients_) coefficients_->load(r);
}

}  // namespace lbdem

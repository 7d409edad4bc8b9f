// The loading programme (sim/loading_programme.hpp): stage end conditions, bond installation
// after the named stage (SPEC.md §1.3), wall motions per stage, held solids, and the reference
// geometry of the strains ε_yy = (H_ref − H)/H_ref and ε_v = (A_ref − A)/A_ref. The static
// criteria are PFC's (Itasca: K/E and the mean unbalanced / mean contact force ratio); the flux
// settling test bounds the drift left: for an exponential approach q∞(1 − e^(−t/T)), the change
// over a window W is (e^(W/T) − 1) × the distance to q∞, so with W ≥ T the distance left is at
// most 0.6 × the tolerance.
#include "lbdem/sim/loading_programme.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lbdem/core/error.hpp"

namespace lbdem {

LoadingProgramme::LoadingProgramme(const Scene& scene, dem::DemSystem* dem, const lbm::Fluid* fluid,
                                   double flux_scale)
    : stages_(scene.loading), bonds_(scene.bonds), dem_(dem), fluid_(fluid), flux_scale_(flux_scale) {
  if (dem_)
    for (std::size_t w = 0; w < dem_->wall_count(); ++w) {
      const auto& n = dem_->wall(w).normal;
      if (std::abs(n[1]) > 0.99) y_walls_.push_back(int(w));
      if (std::abs(n[0]) > 0.99) x_walls_.push_back(int(w));
    }
  if (!stages_.empty())
    begin(0, 0.0);
  else
    over_ = true;
}

std::string LoadingProgramme::stage_name() const {
  return stage_ < stages_.size() ? stages_[stage_].name : std::string("done");
}

bool LoadingProgramme::fluid_frozen() const {
  return stage_ < stages_.size() && stages_[stage_].frozen_fluid;
}

bool LoadingProgramme::solids_held() const {
  return stage_ < stages_.size() && stages_[stage_].held_solids;
}

double LoadingProgramme::mass_flux_x() const {
  if (!fluid_) return 0.0;
  return fluid_->total_momentum()[0] / (double(fluid_->nx()) * double(fluid_->ny())) * flux_scale_;
}

bool LoadingProgramme::take_remap() {
  const bool r = remap_;
  remap_ = false;
  return r;
}

std::optional<std::vector<std::uint8_t>> LoadingProgramme::take_excavation() {
  auto e = std::move(excavated_);
  excavated_.reset();
  return e;
}

void LoadingProgramme::begin(std::size_t k, double time) {
  if (k > 0 && stages_[k - 1].frozen_fluid && !stages_[k].frozen_fluid) remap_ = true;
  if (dem_ && stages_[k].excavate_center) {
    // The cavity (scene.hpp, LoadingStage::excavate_center): the generator's rule |x − c| < R.
    const auto& p = dem_->particles();
    const Vec2 c = *stages_[k].excavate_center;
    std::vector<std::uint8_t> out(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      out[i] = std::hypot(p.x[i] - c[0], p.y[i] - c[1]) < stages_[k].excavate_radius;
    dem_->remove_particles(out);
    excavated_ = std::move(out);
  }
  stage_ = k;
  stage_start_ = time;
  settled_since_ = -1;
  flux_window_.clear();
  for (const auto& [name, motion] : stages_[k].walls) {
    int w = dem_ ? dem_->wall_index(name) : -1;
    if (w < 0) throw SceneError("/loading/" + std::to_string(k) + "/walls/" + name, "no such wall");
    dem_->set_wall_motion(std::size_t(w), motion);
  }
  if (dem_) dem_->set_local_damping(stages_[k].local_damping);
  // Held: the bodies the fluid spins up around are at rest. After a held stage the first half
  // kick uses forces re-evaluated with the spun-up flow's hydrodynamic force.
  if (dem_ && stages_[k].held_solids)
    dem_->stop_motion();
  else if (dem_ && k > 0 && stages_[k - 1].held_solids)
    dem_->refresh();
  take_reference_geometry();
}

void LoadingProgramme::end(double time) {
  const auto& st = stages_[stage_];
  if (bonds_ && bonds_->install == BondScene::Install::AfterStage && bonds_->after_stage == st.name)
    dem_->install_bonds();  // gap tolerance from DemConfig::bonds (make_dem)
  if (stage_ + 1 < stages_.size()) {
    begin(stage_ + 1, time);
  } else {
    if (st.frozen_fluid) remap_ = true;
    if (dem_) dem_->set_local_damping(0.0);
    if (dem_ && st.held_solids) dem_->refresh();  // no stage after the programme: off
    stage_ = stages_.size();
    over_ = true;
  }
}

bool LoadingProgramme::end_condition_holds(double time, double dt) {
  const auto& st = stages_[stage_];
  bool done = false;
  if (st.duration && time - stage_start_ >= *st.duration - 0.5 * dt) done = true;
  if (st.axial_strain && std::abs(axial_strain()) >= *st.axial_strain) done = true;
  if (st.stress_tolerance || st.kinetic_ratio || st.unbalanced_ratio) {
    if (equilibrium_holds()) {
      if (settled_since_ < 0) settled_since_ = time;
      if (time - settled_since_ >= st.settle_time) done = true;
    } else {
      settled_since_ = -1;
    }
  }
  if (st.flux_tolerance && flux_sampled(time, dt) && flux_settled(time)) done = true;
  return done;
}

// Every criterion the stage gives: each servo wall within tolerance of its target (none: not
// settled), K/E ≤ kinetic_ratio and mean |unbalanced| ≤ unbalanced_ratio × mean |contact force|
// (an unloaded sample, E = 0 or no contact, is not static in this sense: the ratio is undefined).
bool LoadingProgramme::equilibrium_holds() const {
  const auto& st = stages_[stage_];
  if (st.stress_tolerance) {
    bool within = true;
    int servos = 0;
    for (std::size_t w = 0; w < dem_->wall_count(); ++w) {
      const auto& wall = dem_->wall(w);
      if (wall.motion.type != WallMotion::Type::Servo) continue;
      ++servos;
      within &= std::abs(wall.stress - wall.motion.target_stress) <=
                *st.stress_tolerance * wall.motion.target_stress;
    }
    if (servos == 0 || !within) return false;
  }
  if (!st.kinetic_ratio && !st.unbalanced_ratio) return true;
  const auto m = dem_->monitors();
  if (st.kinetic_ratio &&
      !(m.elastic > 0 && m.translational_kinetic + m.rotational_kinetic <= *st.kinetic_ratio * m.elastic))
    return false;
  if (st.unbalanced_ratio &&
      !(m.mean_contact_force > 0 && m.mean_unbalanced_force <= *st.unbalanced_ratio * m.mean_contact_force))
    return false;
  return true;
}

// A flux sample is due when this step's time has entered the next flux_sample_interval of the
// stage since the previous step's (stage time 0 is sampled). Derived from the time alone, so a
// restart samples where the uninterrupted run does.
bool LoadingProgramme::flux_sampled(double time, double dt) const {
  const double h = stages_[stage_].flux_sample_interval;
  const double t = time - stage_start_ + 0.5 * dt;
  return t < dt || std::floor(t / h) > std::floor((t - dt) / h);
}

// The flux has stayed within tolerance × |q(t)| of q(t) over the last flux_window (and the stage
// has run for a whole window): max over the window of |q_i − q(t)| ≤ tol |q(t)|.
bool LoadingProgramme::flux_settled(double time) {
  const auto& st = stages_[stage_];
  const double q = mass_flux_x();
  flux_window_.emplace_back(time, q);
  while (flux_window_.front().first < time - st.flux_window) flux_window_.pop_front();
  if (time - stage_start_ < st.flux_window || !(std::abs(q) > 0)) return false;
  double worst = 0;
  for (const auto& [t, qi] : flux_window_) worst = std::max(worst, std::abs(qi - q));
  return worst <= *st.flux_tolerance * std::abs(q);
}

void LoadingProgramme::advance(double time, std::int64_t step, double dt) {
  if (over_ || !dem_) return;
  const auto& st = stages_[stage_];
  const bool done = end_condition_holds(time, dt);
  if (!done && st.max_duration > 0 && time - stage_start_ > st.max_duration)
    throw NumericalError(
        step, "loading stage \"" + st.name + "\"",
        "end condition not reached within max_duration = " + std::to_string(st.max_duration) + " s");
  if (done) end(time);
}

std::optional<double> LoadingProgramme::wall_span(const std::vector<int>& walls, int axis) const {
  if (!dem_ || walls.size() < 2) return std::nullopt;
  double lo = INFINITY, hi = -INFINITY;
  for (int w : walls) {
    lo = std::min(lo, dem_->wall(std::size_t(w)).point[axis]);
    hi = std::max(hi, dem_->wall(std::size_t(w)).point[axis]);
  }
  return hi - lo;
}

double LoadingProgramme::mean_wall_stress(const std::vector<int>& walls) const {
  if (!dem_ || walls.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (int w : walls) s += dem_->wall(std::size_t(w)).stress;
  return s / double(walls.size());
}

void LoadingProgramme::take_reference_geometry() {
  if (reference_height_ || !dem_ || stage_ >= stages_.size()) return;
  bool drives = false;
  for (int w : y_walls_) drives |= dem_->wall(std::size_t(w)).motion.type == WallMotion::Type::Velocity;
  if (!drives) return;
  reference_height_ = wall_span(y_walls_, 1);
  reference_width_ = wall_span(x_walls_, 0);
}

double LoadingProgramme::axial_strain() const {
  const auto height = wall_span(y_walls_, 1);
  if (!reference_height_ || !height) return 0.0;
  return (*reference_height_ - *height) / *reference_height_;
}

double LoadingProgramme::volumetric_strain() const {
  const auto height = wall_span(y_walls_, 1), width = wall_span(x_walls_, 0);
  if (!reference_height_ || !reference_width_ || !height || !width) return 0.0;
  const double a0 = *reference_height_ * *reference_width_;
  return (a0 - *width * *height) / a0;
}

}  // namespace lbdem

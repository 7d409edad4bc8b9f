#pragma once
// SI <-> lattice unit conversion. One object owns every conversion; it is built once at scene
// load and the solver works in lattice units (δx = δt = 1, ρ0 = 1) from then on (SPEC.md §1.1).
//
// The D2Q9 lattice is two-dimensional: its "mass" is mass per unit depth. Quantities that carry
// depth (masses of discs, total forces, torques) are scaled by the out-of-plane thickness t of
// the 2D discs (PFC2D convention, t = 1 m in the paper; SPEC.md §2). Stresses are force per
// (length × t), i.e. the same as the lattice pressure.
namespace lbdem {

class Units {
 public:
  /// dx [m] lattice spacing, dt [s] time step, rho0 [kg/m^3] reference density (lattice ρ = 1),
  /// thickness [m] out-of-plane depth of the 2D problem.
  Units(double dx, double dt, double rho0, double thickness = 1.0)
      : dx_(dx), dt_(dt), rho0_(rho0), thickness_(thickness) {}

  /// Time step from the relaxation time, eq. (2): ν = (τ − ½) c² δt / 3 with c = δx/δt,
  /// hence δt = (τ − ½) δx² / (3ν).
  static double dt_from_tau(double tau, double dx, double nu) { return (tau - 0.5) * dx * dx / (3.0 * nu); }
  /// Lattice spacing from τ and δt, eq. (2) solved for δx: δx = sqrt(3 ν δt / (τ − ½)).
  static double dx_from_tau(double tau, double dt, double nu);
  /// Relaxation time from ν, δx, δt, eq. (2).
  static double tau_from(double nu, double dx, double dt) { return 0.5 + 3.0 * nu * dt / (dx * dx); }

  double dx() const { return dx_; }
  double dt() const { return dt_; }
  double rho0() const { return rho0_; }
  double thickness() const { return thickness_; }

  // Scales of one lattice unit in SI.
  double length_scale() const { return dx_; }
  double time_scale() const { return dt_; }
  double velocity_scale() const { return dx_ / dt_; }
  double acceleration_scale() const { return dx_ / (dt_ * dt_); }
  double viscosity_scale() const { return dx_ * dx_ / dt_; }
  double density_scale() const { return rho0_; }
  /// Pressure and 2D stress [Pa] = [N/m^2]: ρ0 δx² / δt².
  double pressure_scale() const { return rho0_ * dx_ * dx_ / (dt_ * dt_); }
  /// Force per unit depth [N/m]: ρ0 δx³ / δt².
  double force_per_depth_scale() const { return rho0_ * dx_ * dx_ * dx_ / (dt_ * dt_); }
  /// Total force on a disc of thickness t [N].
  double force_scale() const { return force_per_depth_scale() * thickness_; }
  /// Torque [N m].
  double torque_scale() const { return force_scale() * dx_; }
  /// Mass of the 2D body with thickness t [kg]: ρ0 δx² t.
  double mass_scale() const { return rho0_ * dx_ * dx_ * thickness_; }
  /// Pressure gradient [Pa/m].
  double pressure_gradient_scale() const { return pressure_scale() / dx_; }

  double length_to_lattice(double si) const { return si / length_scale(); }
  double length_to_si(double lu) const { return lu * length_scale(); }
  double time_to_lattice(double si) const { return si / time_scale(); }
  double time_to_si(double lu) const { return lu * time_scale(); }
  double velocity_to_lattice(double si) const { return si / velocity_scale(); }
  double velocity_to_si(double lu) const { return lu * velocity_scale(); }
  double acceleration_to_lattice(double si) const { return si / acceleration_scale(); }
  double acceleration_to_si(double lu) const { return lu * acceleration_scale(); }
  double viscosity_to_lattice(double si) const { return si / viscosity_scale(); }
  double viscosity_to_si(double lu) const { return lu * viscosity_scale(); }
  double density_to_lattice(double si) const { return si / density_scale(); }
  double density_to_si(double lu) const { return lu * density_scale(); }
  double pressure_to_lattice(double si) const { return si / pressure_scale(); }
  double pressure_to_si(double lu) const { return lu * pressure_scale(); }
  double force_per_depth_to_lattice(double si) const { return si / force_per_depth_scale(); }
  double force_per_depth_to_si(double lu) const { return lu * force_per_depth_scale(); }
  double force_to_lattice(double si) const { return si / force_scale(); }
  double force_to_si(double lu) const { return lu * force_scale(); }
  double torque_to_lattice(double si) const { return si / torque_scale(); }
  double torque_to_si(double lu) const { return lu * torque_scale(); }
  double mass_to_lattice(double si) const { return si / mass_scale(); }
  double mass_to_si(double lu) const { return lu * mass_scale(); }
  double pressure_gradient_to_lattice(double si) const { return si / pressure_gradient_scale(); }
  double pressure_gradient_to_si(double lu) const { return lu * pressure_gradient_scale(); }

  /// Lattice speed of sound c_s = 1/√3 (D2Q9), in SI.
  double sound_speed_si() const;

 private:
  double dx_, dt_, rho0_, thickness_;
};

}  // namespace lbdem

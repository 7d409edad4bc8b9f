// Derived parameters and stability rules (SPEC.md §2 "Units and the paper's numbers", §6).
#include "lbdem/scene/derived.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/memory.hpp"
#include "lbdem/coupling/stability_map.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/dem/species_mixing.hpp"
#include "lbdem/lattice/params.hpp"
#include "lbdem/lattice/stability_map.hpp"
#include "lbdem/scene/enum_names.hpp"
#include "lbdem/scene/make_dem.hpp"
#include "lbdem/scene/velocity_estimates.hpp"
#include "lbdem/scene/periodicity.hpp"

namespace lbdem {
namespace {
/// A derived sub-step count above kMaxSubsteps (scene.hpp) is kept at the bound, marked, and
/// refused by check_stability; converting it to int unchecked overflowed (fuzz finding, session
/// 7: dx = 8 m made the LBM step 1e7 s against a contact of milliseconds, 1e12 sub-steps; a
/// ladd_shell disc barely denser than the fluid, whose contacts last almost no time, gets there
/// too).
int substeps_of(double wanted, DerivedParameters& d) {
  if (!(wanted <= kMaxSubsteps)) {  // NaN too
    d.substeps_needed = wanted;
    return kMaxSubsteps;
  }
  return std::max(1, int(std::lround(wanted)));
}


/// τ − ½ must be at least this: below it the lattice viscosity is too small to be stable at
/// any Mach number the measured map covers (its lowest τ is 0.501).
constexpr double kTauMargin = 1e-3;

}  // namespace

namespace {

/// The stability map's largest Mach number at τ for this fluid (lattice/stability_map.hpp), or
/// NaN where the map does not cover it: τ outside its range, or MRT with rates other than the
/// defaults the map was measured with.
double map_max_mach(const FluidScene& f, double tau) {
  const lbm::FluidParams defaults;
  if (f.collision == CollisionOperator::MRT &&
      (f.mrt_bulk_rate != defaults.mrt_bulk_rate || f.mrt_epsilon_rate != defaults.mrt_epsilon_rate))
    return std::numeric_limits<double>::quiet_NaN();
  return lbm::max_stable_mach(f.collision, tau);
}
/// The coupling's measured stability map (coupling/stability_map.hpp) for each disc material of
/// a coupled scene: (message, refused). Refused: its ρs/ρf and τ lie in a cell where the
/// settling disc was unstable in every measured run, and its smallest disc is resolved no finer
/// than the map's discs (kMapCellsPerDiameter); a cell with some unstable runs, or a finer disc
/// (the map does not know that resolution: measured, the Uhlmann DKT at d = 32 δx runs where
/// the map's d = 10 δx disc failed), is a note.
std::vector<std::pair<std::string, bool>> coupling_map_findings(const Scene& sc, double tau, double dx) {
  std::vector<std::pair<std::string, bool>> out;
  if (!sc.fluid || !sc.solids || sc.solids->particles.empty()) return out;
  const coupling::CouplingParams cp = sc.coupling.value_or(coupling::CouplingParams{});
  std::vector<std::string> seen;
  for (const auto& p : sc.solids->particles) {
    if (std::find(seen.begin(), seen.end(), p.material) != seen.end()) continue;
    seen.push_back(p.material);
    double cells = INFINITY;  // the material's smallest disc, in lattice cells per diameter
    for (const auto& q : sc.solids->particles)
      if (q.material == p.material) cells = std::min(cells, 2.0 * q.radius / dx);
    const double ratio = sc.solids->materials.at(p.material).density / sc.fluid->density;
    const auto cell = coupling::coupling_map_cell(cp.scheme, cp.force_averaging, ratio, tau);
    if (!cell.measured || cell.unstable == 0) continue;
    std::ostringstream m;
    m.precision(4);
    auto range = [&](double lo, double hi) {
      if (lo == hi) m << "= " << lo;
      else m << "in [" << lo << ", " << hi << "]";
    };
    m << "the coupling's measured stability map (reference-data/coupling_stability/map_" << enum_name(cp.scheme)
      << ".csv, force_averaging " << cp.force_averaging << "): a settling disc at rho_s/rho_f ";
    range(cell.ratio_low, cell.ratio_high);
    m << " and tau ";
    range(cell.tau_low, cell.tau_high);
    m << " was unstable in " << cell.unstable << " of " << cell.corners << " measured runs (material '"
      << p.material << "', rho_s/rho_f = " << ratio << ", tau = " << tau << ")";
    const bool coarse = cells <= coupling::kMapCellsPerDiameter * (1.0 + 1e-9);
    const bool refused = cell.unstable == cell.corners && coarse && cp.check_stability_map;
    if (refused) m << ": outside the map; raise tau, use force_averaging 2, or another scheme";
    else if (!coarse)
      m << "; the map's disc is " << coupling::kMapCellsPerDiameter << " cells across, this one " << cells
        << " (finer: a warning, not a refusal)";
    out.emplace_back(m.str(), refused);
  }
  return out;
}
}  // namespace

DerivedParameters derive(const Scene& sc) {
  DerivedParameters d;
  if (sc.fluid) {
    const auto& f = *sc.fluid;
    // Exactly two of (dx | cells_x), tau, dt are given (loader); eq. (2) gives the third.
    double dx = 0, dt = 0, tau = 0;
    if (f.dx || f.cells_x) {
      dx = f.dx ? *f.dx : sc.domain.size[0] / double(*f.cells_x);
      if (f.tau) {
        tau = *f.tau;
        dt = Units::dt_from_tau(tau, dx, f.viscosity);
      } else {
        dt = *f.dt;
        tau = Units::tau_from(f.viscosity, dx, dt);
      }
    } else {
      tau = *f.tau;
      dt = *f.dt;
      dx = Units::dx_from_tau(tau, dt, f.viscosity);
    }
    d.units.emplace(dx, dt, f.density, sc.domain.thickness);
    d.tau = tau;
    d.nu_lattice = (tau - 0.5) / 3.0;
    d.nx = int(std::lround(sc.domain.size[0] / dx));
    d.ny = int(std::lround(sc.domain.size[1] / dx));
    d.expected_max_velocity = estimate_max_velocity(sc, d.notes, d.unbounded_forcing);
    // Settling discs move the fluid with them: their terminal velocity counts on top of the
    // flow's own estimate. A scene's own expected_max_velocity is its author's total and is kept;
    // a note says when the settling estimate exceeds it.
    d.settling_velocity = estimate_settling_velocity(sc, d.notes);
    if (f.expected_max_velocity <= 0)
      d.expected_max_velocity += d.settling_velocity;
    else if (d.settling_velocity > f.expected_max_velocity)
      d.notes.push_back("the settling velocity estimate exceeds the scene's expected_max_velocity");
    d.mach = d.units->velocity_to_lattice(d.expected_max_velocity) * std::sqrt(3.0);
    d.fluid = fluid_params(f, *d.units, tau, d.nx, d.ny);
    for (const auto& [message, refused] : coupling_map_findings(sc, tau, dx))
      (refused ? d.coupling_map_refusal : d.notes.emplace_back()) = message;  // check_stability refuses
    const int bytes = f.precision == Precision::Double ? 8 : 4;
    // Two population buffers, the flags, the solid velocities, and while a VTI is written its
    // fields and their ASCII text (about 150 B a node, io/output.cpp).
    const double vtk = sc.output.write_fluid ? 150.0 : 0.0;
    d.memory_bytes += double(d.nx + 2) * (d.ny + 2) * (2.0 * 9 * bytes + 1 + 16 + vtk);
  }
  if (sc.solids) {
    const auto& s = *sc.solids;
    d.particle_count = s.particles.size();
    double min_crit = INFINITY, min_tc = INFINITY, dmax = 0, min_kept = INFINITY;
    const double rho_interior = dem::interior_fluid_density(sc);
    for (const auto& p : s.particles) {
      const auto& m = s.materials.at(p.material);
      // Ladd's shell: the reduced mass m − ρf V is what the DEM integrates.
      const double mass = std::max(0.0, dem::dem_disc_mass(m, p.radius, sc.domain.thickness, rho_interior));
      min_kept = std::min(min_kept, mass / dem::disc_mass(m.density, p.radius, sc.domain.thickness));
      min_crit = std::min(min_crit, std::sqrt(mass / m.kn));  // paper §4.2: √(m/Kn)
      // Disc–wall: the two kn in series (species_mixing.hpp); an overflowing mix has no step.
      for (const auto& w : s.walls) {
        const double kn = dem::series_mean(m.kn, s.materials.at(w.material).kn);
        min_crit = std::isfinite(kn) && kn > 0 ? std::min(min_crit, std::sqrt(mass / kn)) : 0.0;
      }
      min_tc = std::min(min_tc, std::numbers::pi * std::sqrt(0.5 * mass / m.kn));  // π√(m*/kn), m* = m/2
      dmax = std::max(dmax, 2.0 * p.radius);
    }
    if (!s.particles.empty()) {
      d.dem_critical_dt = min_crit;
      d.contact_duration = min_tc;
    }
    if (rho_interior > 0 && min_kept < 0.5 && min_kept > 0) {
      // coupling/ladd_shell/scheme.hpp: the interior fluid answers the disc's acceleration one
      // step late; measured, ρs/ρf = 2 settles like the non-shell scheme, 1.01 fails at step 3.
      std::ostringstream m;
      m.precision(3);
      m << enum_name(sc.coupling->scheme) << ": the lightest disc keeps " << min_kept
        << " of its mass after the interior fluid's (rho_s/rho_f below 2): the interior fluid then outweighs "
           "it and the explicit coupling may blow up (ladd_shell, measured: 1.01 fails at step 3)";
      d.notes.push_back(m.str());
    }
    if (d.units) d.grain_diameter_cells = dmax / d.units->dx();
    if (s.dt) {
      d.dem_dt = *s.dt;
      d.dem_substeps = d.units ? substeps_of(d.units->dt() / *s.dt, d) : 1;
    } else if (s.substeps && d.units) {
      d.dem_substeps = *s.substeps;
      d.dem_dt = d.units->dt() / *s.substeps;
    } else if (d.units) {
      // Resolve the contact with at least 50 steps (SPEC.md §2).
      double target = d.contact_duration > 0 ? d.contact_duration / 50.0 : d.units->dt();
      d.dem_substeps = substeps_of(std::ceil(d.units->dt() / target), d);
      d.dem_dt = d.units->dt() / d.dem_substeps;
      d.notes.push_back("DEM sub-steps chosen to resolve the contact duration with >= 50 steps");
    }
    if (d.dem_dt > 0 && d.contact_duration > 0) d.steps_per_contact = d.contact_duration / d.dem_dt;
    d.memory_bytes += double(s.particles.size()) * (16 * 8 + 6 * 48);
    // Inertial number I = γ̇ d / √(p/ρs) of the fastest strain-controlled stage (SPEC.md §2).
    double height = sc.domain.size[1];
    double pressure = 0, rate = 0;
    for (const auto& w : s.walls)
      if (w.motion.type == WallMotion::Type::Servo) pressure = std::max(pressure, w.motion.target_stress);
    auto visit = [&](const WallMotion& m) {
      if (m.type == WallMotion::Type::Velocity) rate = std::max(rate, 2.0 * std::abs(m.velocity) / height);
      if (m.type == WallMotion::Type::Servo) pressure = std::max(pressure, m.target_stress);
    };
    for (const auto& w : s.walls) visit(w.motion);
    for (const auto& st : sc.loading)
      for (const auto& [name, m] : st.walls) visit(m);
    if (rate > 0 && pressure > 0 && !s.particles.empty()) {
      const auto& m = s.materials.at(s.particles.front().material);
      d.inertial_number = rate * dmax / std::sqrt(pressure / m.density);
    }
    d.overlap = estimate_overlap(s, sc.domain, d.settling_velocity);  // scene/overlaps.hpp
    d.overlap_bound = overlap_bound(s, d.overlap);
    if (s.max_overlap_ratio && d.overlap.ratio > *s.max_overlap_ratio)
      d.notes.push_back(
          "the expected overlap exceeds the scene's max_overlap_ratio: the run may stop with exit 3");
  }
  return d;
}


void check_stability(const Scene& sc, const DerivedParameters& d) {
  // The state must fit in what the process may allocate, with a quarter and 256 MiB left for
  // the threads' stacks and arenas, the lists and the outputs (issue 12: cells_x = 32000 needed
  // 138 GiB on a 23 GiB machine and passed; under a 4 GiB address-space limit the run died of
  // bad_alloc, exit 1).
  const double usable = 0.75 * usable_memory_bytes() - 256.0 * (1 << 20);
  if (d.memory_bytes > usable) {
    std::ostringstream m;
    m.precision(3);
    m << "the state needs about " << d.memory_bytes / double(1 << 30) << " GiB, more than the "
      << std::max(0.0, usable) / double(1 << 30)
      << " GiB this process can use (3/4 of the physical memory or of the address-space limit)";
    throw SceneError(sc.fluid ? (sc.fluid->cells_x ? "/fluid/cells_x" : "/fluid/dx") : "/solids", m.str());
  }
  if (sc.fluid) {
    const std::string tau_path = sc.fluid->tau ? "/fluid/tau" : "/fluid/dt";
    if (d.tau - 0.5 < kTauMargin) {
      std::ostringstream m;
      m << "tau = " << d.tau << " is too close to 0.5 (tau - 0.5 must be >= " << kTauMargin
        << ": the lattice viscosity vanishes and BGK/TRT become unstable)";
      throw SceneError(tau_path, m.str());
    }
    if (d.nx < 3 || d.ny < 3) throw SceneError("/fluid/dx", "the lattice has fewer than 3 cells across");
    if (d.unbounded_forcing && !(sc.fluid->expected_max_velocity > 0))
      throw SceneError(
          "/fluid/expected_max_velocity",
          "required with a body force or pressure gradient that has no wall across it: nothing "
          "but the scene's solids bounds that flow, so the Mach check needs its author's estimate");
    // psm's plain reference path (collision/psm/partially_saturated.hpp) is written for BGK and TRT.
    if (sc.fluid->collision == CollisionOperator::MRT && sc.coupling && sc.solids && !sc.solids->particles.empty() &&
        sc.coupling->scheme == coupling::Scheme::PartiallySaturated)
      throw SceneError("/fluid/collision/operator",
                       "\"mrt\" is not built for the coupling scheme \"psm\" (use \"bgk\" or \"trt\")");
    // The schemes that integrate each disc with m − ρf V (coupling::subtracts_interior_fluid:
    // Ladd's shell, psm with its interior fluid subtracted).
    if (const double rho_f = dem::interior_fluid_density(sc); rho_f > 0)
      for (const auto& p : sc.solids->particles) {  // the materials of discs (walls have no interior)
        const std::string& name = p.material;
        const auto& m = sc.solids->materials.at(name);
        const double ratio = m.hydraulic_radius_ratio;
        if (m.density > rho_f * ratio * ratio) continue;
        std::ostringstream msg;
        msg << "the coupling scheme \"" << enum_name(sc.coupling->scheme)
            << "\" keeps the fluid inside each disc and integrates the disc "
               "with its mass less that fluid's, m - rho_f pi r_h^2 t, so it needs rho_s > rho_f (r_h/r)^2 = "
            << rho_f * ratio * ratio
            << " kg/m^3 (use \"bounce_back_non_shell\", or \"psm\" with psm_interior_fluid \"carried\", for "
               "lighter discs)";
        throw SceneError("/solids/materials/" + name + "/density", msg.str());
      }
    if (!d.coupling_map_refusal.empty()) throw SceneError(tau_path, d.coupling_map_refusal);
    // An on-node Zou–He side on x and another on y would leave the shared corner node undefined.
    auto zou_he = [&](int side) {
      const auto t = sc.fluid->boundaries[side].type;
      return t == FluidBoundary::Type::Velocity || t == FluidBoundary::Type::Pressure;
    };
    if ((zou_he(kXMin) || zou_he(kXMax)) && (zou_he(kYMin) || zou_he(kYMax)))
      throw SceneError("/fluid/boundaries",
                       "Zou-He velocity/pressure sides on both an x side and a y side are not "
                       "supported (the corner node would be undefined)");
    // The measured stability map (verification/lbm_stability): the largest lid Mach number a
    // lid-driven cavity survives at this τ. Outside its τ range the map says nothing (note).
    const double map_mach = map_max_mach(*sc.fluid, d.tau);
    if (std::isfinite(map_mach) && d.mach > map_mach) {
      std::ostringstream m;
      m.precision(3);
      m << "expected Mach number " << d.mach << " is outside the measured stability map: at tau = " << d.tau
        << " the largest stable Mach number measured for this collision operator is " << map_mach
        << " (reference-data/lbm_stability)";
      throw SceneError(tau_path, m.str());
    }
    if (d.mach > sc.fluid->mach_limit) {
      std::ostringstream m;
      m.precision(3);
      m << "expected Mach number " << d.mach << " exceeds the limit " << sc.fluid->mach_limit
        << " (u_max = " << d.expected_max_velocity << " m/s, c_s = " << d.units->sound_speed_si()
        << " m/s): refine dt or lower the forcing";
      throw SceneError("/fluid/expected_max_velocity", m.str());
    }
  }
  if (sc.solids) {
    const auto& s = *sc.solids;
    if (d.substeps_needed > 0 || std::isnan(d.substeps_needed)) {
      std::ostringstream m;
      m.precision(3);
      m << "the DEM would need " << d.substeps_needed << " sub-steps per LBM step, more than " << kMaxSubsteps
        << (s.dt ? " (the LBM step over solids.dt)"
                 : " to resolve the shortest contact (pi sqrt(m*/kn)) with 50 steps: soften kn or give solids.dt");
      throw SceneError(s.dt ? "/solids/dt" : "/solids/substeps", m.str());
    }
    if (d.dem_dt > 0 && !s.particles.empty() && !(d.dem_dt <= d.dem_critical_dt)) {
      std::ostringstream m;
      m.precision(3);
      m << "DEM time step " << d.dem_dt << " s is above the critical step sqrt(m/kn) = " << d.dem_critical_dt
        << " s (disc-disc and disc-wall contacts; a wall's kn mixes with the disc's in series)";
      throw SceneError(s.dt ? "/solids/dt" : "/solids/substeps", m.str());
    }
    check_overlaps(s, d.overlap);  // scene/overlaps.hpp
    // The one place of this cross-field rule (bad-scenes 31); the per-field material ranges are
    // the loader's (read_material), see make_dem.cpp.
    for (const auto& [name, mat] : s.materials)
      if (mat.friction > 0 && mat.ks <= 0)
        throw SceneError("/solids/materials/" + name + "/ks", "friction needs a tangential stiffness ks > 0");
  }
  check_periodicity(sc, d);  // scene/periodicity.hpp
}

std::string format_derived(const Scene& sc, const DerivedParameters& d) {
  std::ostringstream o;
  o.precision(4);
  auto row = [&](const std::string& name, const std::string& value, const std::string& unit = "") {
    o << "  " << name;
    for (size_t i = name.size(); i < 34; ++i) o << ' ';
    o << value << (unit.empty() ? "" : " " + unit) << "\n";
  };
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
  };
  o << "scene \"" << sc.name << "\"" << (sc.description.empty() ? "" : ": " + sc.description) << "\n";
  row("domain", num(sc.domain.size[0]) + " x " + num(sc.domain.size[1]), "m");
  row("out-of-plane thickness t", num(sc.domain.thickness), "m");
  if (d.units) {
    o << "fluid (LBM D2Q9)\n";
    row("lattice spacing dx", num(d.units->dx()), "m");
    row("time step dt", num(d.units->dt()), "s");
    row("relaxation time tau", num(d.tau));
    row("lattice viscosity (tau-1/2)/3", num(d.nu_lattice));
    row("lattice size", std::to_string(d.nx) + " x " + std::to_string(d.ny),
        std::string("(").append(num(double(d.nx) * d.ny / 1e6)).append(" M nodes)"));
    row("expected max velocity", num(d.expected_max_velocity), "m/s");
    if (d.settling_velocity > 0) row("settling velocity estimate", num(d.settling_velocity), "m/s");
    row("expected Mach number", num(d.mach),
        std::string("(limit ").append(num(sc.fluid->mach_limit)).append(")"));
    row("body force (lattice)", num(d.fluid->body_force[0]) + ", " + num(d.fluid->body_force[1]));
    const double map_mach = map_max_mach(*sc.fluid, d.tau);
    row("stability map: max stable Mach",
        std::isfinite(map_mach) ? num(map_mach)
        : sc.fluid->collision == CollisionOperator::MRT && std::isfinite(lbm::max_stable_mach(CollisionOperator::MRT, d.tau))
            ? std::string("not measured for these MRT rates (the map's are the defaults)")
            : std::string("tau outside the map"));
    if (d.grain_diameter_cells > 0) row("grain diameter", num(d.grain_diameter_cells), "lattice units");
  }
  if (sc.solids) {
    o << "solids (DEM discs)\n";
    row("particles", std::to_string(d.particle_count));
    row("walls", std::to_string(sc.solids->walls.size()));
    if (d.dem_critical_dt > 0) row("DEM critical step sqrt(m/kn)", num(d.dem_critical_dt), "s");
    if (d.contact_duration > 0) row("contact duration pi sqrt(m*/kn)", num(d.contact_duration), "s");
    if (d.dem_dt > 0) row("DEM time step", num(d.dem_dt), "s");
    if (d.steps_per_contact > 0) row("DEM steps per contact", num(d.steps_per_contact));
    if (d.units) row("DEM sub-steps per LBM step", std::to_string(d.dem_substeps));
    if (d.overlap.ratio > 0)
      row("expected largest overlap / r", num(d.overlap.ratio),
          "(impact at " + num(d.overlap.impact_velocity) + " m/s; run stops at " + num(d.overlap_bound) +
              ")");
    if (d.inertial_number > 0)
      row("inertial number of loading", num(d.inertial_number), "(quasi-static < 1e-3)");
  }
  if (sc.bonds) {
    o << "bonds (contact bond)\n";
    row("normal strength Rn", num(sc.bonds->normal_strength), "N");
    row("shear strength Rt", num(sc.bonds->shear_strength), "N");
  }
  row("memory estimate", num(d.memory_bytes / (1024.0 * 1024.0)), "MiB");
  for (const auto& n : d.notes) o << "  note: " << n << "\n";
  return o.str();
}

}  // namespace lbdem

#pragma once
// Scene format v1: the in-memory form of a scene file (JSON, SI units). Every field here is in
// SI; conversion to lattice units happens once, in lbdem::Units (built by derive()).
// The JSON reference with one example per feature is scenes/README.md.
//
// Sections are optional where a scene may not need them: a scene without "fluid" allocates no
// lattice, a scene without "solids" runs no contact search, no "bonds" means no bond pass.
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lbdem/bond/bond_law.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/coupling/params.hpp"
#include "lbdem/dem/wall_motion.hpp"
#include "lbdem/lattice/params.hpp"

namespace lbdem {

inline constexpr int kSchemaVersion = 1;

// ---------------------------------------------------------------- fluid (SPEC.md §1.1)
// The enums belong to the fluid module (lattice/params.hpp); the scene names them.
using lbm::CollisionOperator;
using lbm::Precision;

/// Boundary condition on one side of the box.
struct FluidBoundary {
  using Type = lbm::BoundaryType;
  Type type = Type::Periodic;
  Vec2 velocity{0.0, 0.0};  // [m/s] wall velocity (bounce_back, eq. 16) or inflow (Zou–He velocity)
  double pressure = 0.0;    // [Pa] gauge pressure p − p0 (Zou–He pressure), p0 = ρ0 c_s²
  lbm::VelocityProfile profile = lbm::VelocityProfile::Uniform;  // Zou–He velocity: along the side
  double ramp_time = 0.0;  // [s] Zou–He velocity: smooth start over this time; 0 = at once
};

struct FluidScene {
  double density = 1000.0;  // [kg/m^3] reference density ρ0
  double viscosity = 1e-6;  // [m^2/s] kinematic viscosity ν
  // Resolution: exactly one of dx [m] / cells_x (cells across the domain in x) ...
  std::optional<double> dx;
  std::optional<int> cells_x;
  // ... and exactly one of tau / dt [s]; eq. (2) gives the other.
  std::optional<double> tau;
  std::optional<double> dt;
  CollisionOperator collision = CollisionOperator::BGK;
  double trt_magic = 3.0 / 16.0;  // Λ = (τ⁺ − ½)(τ⁻ − ½)
  double mrt_bulk_rate = 1.64;     // MRT s_e
  double mrt_epsilon_rate = 1.54;  // MRT s_ε
  Precision precision = Precision::Double;
  Vec2 body_acceleration{0.0, 0.0};           // [m/s^2] body force per unit mass (Guo forcing)
  Vec2 pressure_gradient{0.0, 0.0};           // [Pa/m] dp/dx applied as an equivalent body force −∇p/ρ0
  std::array<FluidBoundary, 4> boundaries{};  // x_min, x_max, y_min, y_max
  Vec2 initial_velocity{0.0, 0.0};            // [m/s]
  /// Expected maximum velocity [m/s] for the Mach check; 0 = estimate from forcing/boundaries.
  double expected_max_velocity = 0.0;
  double mach_limit = 0.1;
};

/// The fluid's own body acceleration a_f = a − ∇p/ρ0 [m/s²] (SPEC.md §1.1): the body force per
/// unit mass the lattice applies (Guo forcing), a pressure drop imposed as a body force included.
inline Vec2 fluid_acceleration(const FluidScene& f) {
  return {f.body_acceleration[0] - f.pressure_gradient[0] / f.density,
          f.body_acceleration[1] - f.pressure_gradient[1] / f.density};
}

// ---------------------------------------------------------------- solids (SPEC.md §1.2)
struct Material {
  std::string name;
  double density = 2650.0;  // [kg/m^3] ρs; disc mass m = ρs π r² t
  double kn = 0.0;          // [N/m] normal stiffness, eq. (9)
  double ks = 0.0;          // [N/m] tangential stiffness, eq. (10)
  double friction = 0.0;    // μ, eq. (11)
  // Normal damping: either cn [N s/m] directly or a damping ratio ζ (Cn = 2ζ√(m* kn)).
  std::optional<double> cn;
  std::optional<double> damping_ratio;
  // Tangential damping: cs [N s/m] directly or a ratio ζs (Cs = 2ζs√(m* ks)); default 0.
  std::optional<double> cs;
  std::optional<double> shear_damping_ratio;
  double hydraulic_radius_ratio = 1.0;  // r_hydraulic / r_mechanical (paper §4.2: 0.85)
};

struct Particle {
  std::string material;
  Vec2 position{0.0, 0.0};        // [m]
  double radius = 0.0;            // [m]
  Vec2 velocity{0.0, 0.0};        // [m/s]
  double angular_velocity = 0.0;  // [rad/s]
  bool fixed = false;
};

/// Generators expand into particles at load time (the resolved scene lists the discs).
struct Generator {
  enum class Type { Single, Pair, Hexagonal };
  Type type = Type::Single;
  std::string material;
  double radius = 0.0;
  // single / pair
  Vec2 position{0.0, 0.0};
  Vec2 second_position{0.0, 0.0};
  Vec2 velocity{0.0, 0.0};
  // hexagonal: `columns` discs per row, `rows` rows, lowest-left disc centre at origin + r.
  Vec2 origin{0.0, 0.0};
  int columns = 0;
  int rows = 0;
  double spacing = 0.0;     // centre distance; 0 = 2r (touching)
  bool equal_rows = false;  // odd rows hold `columns` discs too (else columns − 1)
  // optional circular cavity: discs whose centre lies within cavity_radius + r... are removed
  std::optional<Vec2> cavity_center;
  double cavity_radius = 0.0;
  // The discs it made: particles[first_particle, first_particle + particle_count).
  std::size_t first_particle = 0;
  std::size_t particle_count = 0;
  // ensembles: radii shrunk to r (1 − j u), u from the scene's seed (lbdem/scene/perturbation.hpp)
  double radius_jitter = 0.0;
};

using dem::WallMotion;  // the DEM module owns it (dem/wall_motion.hpp)

struct Wall {
  std::string name;
  Vec2 point{0.0, 0.0};   // [m] a point on the plane
  Vec2 normal{0.0, 1.0};  // unit normal pointing into the granular sample
  std::string material;
  WallMotion motion;
  bool fluid_boundary = true;  // moving walls are bodies for the fluid too (SPEC.md §1.4)
};

/// The most DEM sub-steps per LBM step a scene may give (the loader's range of solids.substeps)
/// or need (scene/derived.cpp refuses a derived count above it).
inline constexpr int kMaxSubsteps = 100000;

struct SolidsScene {
  std::map<std::string, Material> materials;
  std::vector<Particle> particles;    // explicit list
  std::vector<Generator> generators;  // expanded into `particles` by the loader (after the list)
  std::vector<Wall> walls;
  Vec2 gravity{0.0, 0.0};  // [m/s^2]
  // DEM step: exactly one of dt [s] or substeps per LBM step (coupled scenes); DEM-only
  // scenes need dt.
  std::optional<double> dt;
  std::optional<int> substeps;  // 1 … kMaxSubsteps
  double neighbour_skin = 0.0;  // [m] Verlet skin; 0 = 0.1 × smallest radius
  /// Numerical failure when an overlap exceeds ratio × the smaller radius; absent = from the
  /// expected-overlap estimate, at least 0.2 (scene/overlaps.hpp).
  std::optional<double> max_overlap_ratio;
  /// Short-range repulsion for DKT (Glowinski/Wan–Turek, SPEC.md §4), 0 = off.
  double repulsion_range = 0.0;      // ρ [m]
  double repulsion_stiffness = 0.0;  // 1/ε [N/m³]: F = (1/ε) (X_i − X_j) gap² (dem_system.hpp)
  /// 2D lubrication correction below a cut-off gap (dem/near_contact.hpp, issue 9 item 2), 0 = off.
  double lubrication_viscosity = 0.0;  // dynamic μ [Pa s]
  double lubrication_cutoff = 0.0;     // h_c [m]
  double lubrication_min_gap = 0.0;    // h_min [m]
};

// ---------------------------------------------------------------- bonds (SPEC.md §1.3)
struct BondScene {
  double normal_strength = 0.0;  // Rn [N], eq. (14)
  double shear_strength = 0.0;   // Rt [N], eq. (15)
  double gap_tolerance = 0.0;    // [m] install where overlap ≥ −gap_tolerance
  // "paper_eq15" (eq. 15 as written) or "pfc" (Ts = Rt whatever Fn): lbdem/bond/bond_law.hpp
  bond::ShearEnvelope shear_envelope = bond::ShearEnvelope::PaperEq15;
  enum class Install { AtStart, AfterStage };
  Install install = Install::AtStart;  // the one default (scenes/README.md, `bonds`)
  std::string after_stage;             // loading stage after which bonds are installed (AfterStage)
};

// ---------------------------------------------------------------- coupling (SPEC.md §1.4)
// The coupling module owns its parameters (coupling/params.hpp); they are dimensionless, so the
// scene section is the struct itself.
using CouplingScheme = coupling::Scheme;
using CouplingScene = coupling::CouplingParams;

// ---------------------------------------------------------------- loading programme
/// One stage: walls get the given motions until an end condition holds.
struct LoadingStage {
  std::string name;
  std::map<std::string, WallMotion> walls;  // by wall name; walls not named keep their motion
  std::optional<double> duration;           // [s]
  std::optional<double> axial_strain;       // end when |ε_yy| ≥ value
  std::optional<double> stress_tolerance;   // end when every servo wall is within tol × target ...
  double settle_time = 0.0;                 // ... for at least this long [s]
  double max_duration = 0.0;                // [s] fail (exit 3) if not ended by then; 0 = none
  /// Coupled scenes: "frozen" holds the fluid at its state and runs the DEM alone during the
  /// stage (sample preparation; the discs feel buoyancy only), "coupled" (default) steps both.
  bool frozen_fluid = false;
  /// Local non-viscous damping α ∈ [0, 1) of the discs during this stage (Cundall 1987, PFC;
  /// DemConfig::local_damping), for sample preparation; 0 = off. Reset to 0 when the stage ends.
  double local_damping = 0.0;
  /// The PFC static criteria (Itasca PFC; issue 10): kinetic / elastic energy of the discs at or
  /// below `kinetic_ratio`, mean |unbalanced force| of a free disc / mean |contact force| at or
  /// below `unbalanced_ratio`. With `stress_tolerance` they form the equilibrium condition: every
  /// one given must hold, continuously for `settle_time`.
  std::optional<double> kinetic_ratio;
  std::optional<double> unbalanced_ratio;
  /// "solids": "held": the DEM does not step (discs and walls at rest where the previous stage
  /// left them) while the fluid runs coupled to the fixed bodies (the flow spin-up).
  bool held_solids = false;
  /// End when the superficial mass flux Σρu_x / (nx ny) has stayed within flux_tolerance × its
  /// current value over the last flux_window seconds (the settled flow of a spin-up).
  std::optional<double> flux_tolerance;
  double flux_window = 0.0;  // [s]
  /// The flux is sampled every flux_sample_interval seconds of the stage (0: flux_window / 200,
  /// so the end is decided to 0.5 % of the window), not every step: a sample is a pass over
  /// the lattice, 30 % of a held step at the paper's resolution (findings.md session 13).
  double flux_sample_interval = 0.0;  // [s]
  /// "excavate": at the start of the stage every disc whose centre lies inside the circle
  /// |x − c| < R is deleted with its contacts and bonds (the cavity cut into the consolidated,
  /// bonded sample: issue 10; sim/loading_programme.hpp).
  std::optional<Vec2> excavate_center;  // [m]
  double excavate_radius = 0.0;         // [m]
};

// ---------------------------------------------------------------- monitors, outputs, stop
struct OutputScene {
  double monitor_interval = 0.0;   // [s] CSV row interval; 0 = every step
  double vtk_interval = 0.0;       // [s] 0 = only the final state
  bool write_fluid = true;         // VTI of ρ, u (if fluid)
  bool write_particles = true;     // VTP of discs (if solids)
  bool write_bonds = true;         // VTP of bonds (if bonds)
  double progress_interval = 1.0;  // [s of wall time] between progress lines on a terminal
  // Drag/lift coefficients of the tracked discs (diagnostics/force_coefficients.hpp), from
  // `output.force_coefficients`; 0 = off.
  double force_reference_velocity = 0.0;  // U [m/s]
  double force_reference_length = 0.0;    // L [m]
  double force_window = 0.0;              // [s] trailing window of the mean and the noise
};

struct StopScene {
  std::optional<double> time;                       // [s] simulated
  std::optional<std::int64_t> steps;                // LBM steps (or DEM steps for DEM-only scenes)
  std::optional<double> axial_strain;               // |ε_yy|
  bool end_of_loading = false;                      // stop when the last loading stage ends
  std::optional<double> steady_velocity_tolerance;  // fluid: relative change of max |u| per step
};

struct Domain {
  Domain() = default;
  Domain(Vec2 box_size, double depth = 1.0) : size(box_size), thickness(depth) {}  // the box alone
  Vec2 size{0.0, 0.0};     // [m] the box [0, Lx] × [0, Ly]
  double thickness = 1.0;  // [m] out-of-plane depth t (PFC2D convention; SPEC.md §2)
  // Whether the DEM is periodic along x / y; absent = the rule of scene/periodicity.hpp (the
  // fluid's periodic axes that no DEM wall faces along).
  std::optional<bool> periodic_x, periodic_y;
};

struct Scene {
  int schema_version = kSchemaVersion;
  std::string name = "scene";
  std::string description;
  std::uint64_t seed = 0;
  Domain domain;
  std::optional<FluidScene> fluid;
  std::optional<SolidsScene> solids;
  std::optional<BondScene> bonds;
  std::optional<CouplingScene> coupling;
  std::vector<LoadingStage> loading;
  OutputScene output;
  StopScene stop;
  /// The input after --set overrides (what the user wrote).
  nlohmann::json input;
};

/// Loads and validates a scene file; throws SceneError (exit 2) naming the JSON path and rule.
/// `overrides` are "json/path=value" strings (--set), applied before validation.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_json(const nlohmann::json& j, const std::vector<std::string>& overrides = {});
/// The resolved scene: every field with its default filled in, generators expanded into
/// particles. load_scene_json(resolved_scene_json(s)) reproduces s.
nlohmann::json resolved_scene_json(const Scene& scene);
/// Parses JSON text; malformed JSON is a SceneError at "/" with the parser's position, a
/// duplicate key or an overflowing number one at its JSON path (scene/load_steps.hpp).
nlohmann::json parse_scene_text(const std::string& text);
/// Where particle i comes from, for messages: "/solids/particles/i" for a listed disc,
/// "/solids/generators/g (disc k)" for the k-th disc of generator g.
std::string particle_path(const SolidsScene& s, std::size_t i);

}  // namespace lbdem

#pragma once
// lbdem::lbm::Fluid — the D2Q9 lattice Boltzmann fluid (SPEC.md §1.1), in lattice units.
//
// What a step does (Fluid::step):
//   1. boundary links: periodic halo copies, then halfway bounce-back with the moving-wall term
//      (eq. 16, boundary/bounce_back.hpp) for every link from a fluid node into a solid node
//      (domain walls are a solid halo, boundary/halo.hpp; bodies are solid nodes inside the
//      domain). The bounced population is written into the solid node's slot that the fluid
//      node pulls from, so the kernel needs no branch;
//   2. the fused pull stream–collide kernel over the runs of fluid nodes of each row (solid
//      nodes are skipped, SPEC.md §5), templated on collision operator and precision
//      (lattice/engine.hpp);
//   3. Zou–He nodes (on-node velocity/pressure sides, boundary/boundary.hpp) go through the
//      same node routine with the unknown populations rebuilt between streaming and collision.
// The stored state is post-collision, f̃(t). Density and velocity at time t follow from it with
// the Guo identities (collision/collision.hpp): ρ = Σ f̃, ρu = Σ f̃ e − F/2, equal to
// ρu = Σ f e + F/2 of the pre-collision populations.
//
// Precision is a run-time choice behind this non-template facade: a std::variant over the
// double and float engines is chosen once at construction; the inner loops have no virtual
// calls. Not thread-safe: call from one thread (the kernels are OpenMP-parallel inside).
//
// Solid nodes, for the coupling (SPEC.md §1.4): set_solid() marks a node inside the domain as
// solid with a velocity. The fluid recomputes its boundary-link list (lattice/geometry.hpp) and
// its fluid runs lazily before the next step. boundary_links() hands out the list, each link
// tagged domain wall or solid, with its stored velocity; set_link_exchange() is the batch form
// through which a coupling gives u_w per link and gets f̃_α(x_f, t) and the bounced f_ᾱ(x_f, t+1)
// of every link back, the two terms of the momentum exchange (eq. 17).
// A node that stops being solid keeps stale populations: refill it (e.g. Aidun's rule,
// eqs. 20–23) with set_equilibrium() before the next step.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "lbdem/boundary/bounce_back.hpp"
#include "lbdem/lattice/geometry.hpp"
#include "lbdem/lattice/params.hpp"
#include "lbdem/lattice/step_health.hpp"

namespace lbdem {
class ArchiveWriter;
class ArchiveReader;
}  // namespace lbdem

namespace lbdem::lbm {

// FluidParams (what the fluid is built from, lattice units) is in lattice/params.hpp; derive()
// (scene/derived.hpp) makes it from a scene.

struct FluidState;
struct PartialSaturation;

class Fluid {
 public:
  using LinkExchange = lbm::LinkExchange;

  /// Throws std::invalid_argument for sizes < 1, τ ≤ ½, Λ ≤ 0, unpaired periodic sides,
  /// two adjacent Zou–He sides (the corner would be undefined) and MRT (not implemented).
  explicit Fluid(const FluidParams& params);
  ~Fluid();
  Fluid(Fluid&&) noexcept;
  Fluid& operator=(Fluid&&) noexcept;

  const FluidParams& params() const { return params_; }
  int nx() const { return params_.nx; }
  int ny() const { return params_.ny; }
  /// Steps taken since construction.
  std::int64_t steps() const { return steps_; }

  /// One time step with the fast kernel.
  void step();
  /// One time step with the plain reference path (a serial loop over all nodes with a flag
  /// test, and every solid link through the general eq. (16) rule), for testing the fast path
  /// (fused runs, resting-link copies, OpenMP, non-temporal stores) against it.
  void step_reference();

  // -------------------------------------------------------------- fields (time t = steps())
  /// Density ρ (eq. 6) at a node; NaN at solid nodes.
  double density(int x, int y) const;
  /// Velocity u = (Σ f e + F/2)/ρ (Guo); the solid velocity at solid nodes.
  Vec velocity(int x, int y) const;
  /// Whole fields, row-major (index x + nx·y), resized as needed.
  void fields(std::vector<double>& rho, std::vector<double>& ux, std::vector<double>& uy) const;
  /// Row y of the same fields, nx values each (ρ NaN and the solid velocity at solid nodes).
  void fields_row(int y, double* rho, double* ux, double* uy) const;
  /// Stored post-collision population f̃_i (full value, not the deviation).
  double population(int x, int y, int i) const;
  void set_population(int x, int y, int i, double f);
  /// Sets the node to the state of density ρ and velocity u (post-collision storage form).
  void set_equilibrium(int x, int y, double rho, Vec u);

  // -------------------------------------------------------------- diagnostics
  // (diagnostics/fluid_diagnostics.cpp)
  /// Σ ρ over fluid nodes (eq. 6), summed in double in a fixed order.
  double total_mass() const;
  /// Σ ρu over fluid nodes, with ρu = Σ f e + F/2.
  Vec total_momentum() const;
  double max_speed() const;
  /// max |u| / c_s, c_s = 1/√3.
  double max_mach() const;
  std::size_t fluid_node_count() const;
  /// What a monitor row reads of the fluid, in one pass over the fluid nodes: mass, momentum
  /// and largest speed, bitwise those of total_mass(), total_momentum() and max_speed() (each
  /// accumulator adds in their order), and whether every node has a finite, positive density
  /// and a finite velocity (false: check_health names the node).
  struct Moments {
    double mass = 0;
    Vec momentum{0.0, 0.0};
    double max_speed = 0;
    bool finite = true;
  };
  Moments moments() const;
  /// Throws lbdem::NumericalError(step, "node (x, y)", "density = nan") at the first fluid node
  /// (row-major order) whose density is non-finite or ≤ 0, whose velocity is non-finite, or
  /// whose Mach number exceeds mach_limit.
  void check_health(std::int64_t step, double mach_limit = std::numeric_limits<double>::infinity()) const;
  /// The last step's health reduction, folded by the kernels over the nodes they collided
  /// (lattice/step_health.hpp); the default (healthy) before the first step and after load().
  StepHealth step_health() const;
  /// The check of every step (SPEC.md §6): nothing but a test of step_health() unless it says
  /// a node may be out of bound; then the full check_health(step, mach_limit), which throws
  /// naming the node and the quantity (or finds the state within bounds after all).
  void check_step_health(std::int64_t step, double mach_limit) const;

  // -------------------------------------------------------------- geometry (coupling)
  void set_solid(int x, int y, bool solid, Vec velocity = {0.0, 0.0});
  bool is_solid(int x, int y) const;
  /// false: the runs and links are rebuilt from the whole lattice after every change of a flag
  /// (the reference); true (default): only around the nodes that changed (geometry_update.cpp).
  void set_incremental_geometry(bool on);
  void set_solid_velocity(int x, int y, Vec velocity);
  /// Zones (Ladd's shell, coupling/ladd_shell/): the node's zone, 0 for the open fluid or the
  /// body whose interior fluid it is. A link between fluid nodes of different zones is a
  /// LinkTarget::Shell boundary link: both nodes keep streaming and colliding, and eq. (16)
  /// bounces each side's population back on it (through the link exchange, which the step
  /// then requires). Zones are off until the first non-zero one is set.
  void set_zone(int x, int y, std::int32_t zone);
  std::int32_t zone(int x, int y) const;
  /// Bodies straddle the periodic sides of these axes (the coupling of a periodic DEM): a
  /// solid node at one edge bounds the fluid at the other (Geometry::bodies_across). Throws
  /// std::invalid_argument for an axis that is not periodic.
  void set_periodic_bodies(std::array<bool, 2> axes);
  /// The current boundary links into solid nodes inside the domain (and their images across
  /// periodic sides) and across shells, the domain walls' not included (rebuilt if the geometry
  /// changed), in row-major order of the fluid node.
  const std::vector<BoundaryLink>& boundary_links();
  /// The geometry's version: changes with every rebuild of the lists (a flag or a zone changed)
  /// and every solid velocity set, so that what a caller derived per link of boundary_links()
  /// stays valid while it is unchanged (read it after boundary_links()).
  std::uint64_t geometry_version() const;
  /// The fluid nodes (fluid and Zou–He) of the current geometry (rebuilt if it changed).
  std::int64_t fluid_nodes();
  /// The links of fluid row y in boundary_links(): [rows[y], rows[y + 1]) (read it after
  /// boundary_links()).
  const std::vector<int>& boundary_link_rows() const;
  /// The velocity stored for the solid node of link l (set_solid, set_solid_velocity; a domain
  /// wall's side velocity; zero across a shell).
  Vec link_velocity(const BoundaryLink& l) const;
  /// The links into the domain's bounce-back sides (LinkTarget::DomainWall), in the same order.
  /// The step bounces them back as the plain fluid does, outside the link exchange.
  const std::vector<BoundaryLink>& wall_links();
  /// f̃_α(x_f, t) and the bounced f_ᾱ(x_f, t+1) (full values, eq. 16 with each side's velocity)
  /// of every wall link, from the current state: what the next step will bounce back there
  /// (the domain walls' momentum exchange, read before the step). `out.velocity` gets the
  /// links' velocities.
  void wall_link_populations(LinkExchange& out);
  /// The batch link exchange (boundary/bounce_back.hpp): before a step, velocity[k] is u_w of
  /// link k of boundary_links() (call it after the last set_solid, so that the list is
  /// current); the step writes f̃_α(x_f, t) and the bounced f_ᾱ(x_f, t+1) of every link (full
  /// values) into f_out[k], f_back[k]. nullptr turns it off. Throws std::logic_error from step()
  /// when velocity does not match the link list.
  void set_link_exchange(LinkExchange* exchange);
  /// The partially saturated nodes of the coupling (collision/psm/partially_saturated.hpp):
  /// before a step the listed fluid nodes, their solid fraction ε and body velocity u_s; the
  /// step collides them with Noble & Torczynski's rule (the fast path wraps the fluid's
  /// operator, step_reference() the plain formula) and writes B Σ Ω^s e per node. nullptr
  /// (default) turns it off: the plain fluid step. Throws std::logic_error from step() when a
  /// listed node is not a fluid node.
  void set_partial_saturation(PartialSaturation* partial);

  /// Checkpoint (io/checkpoint.hpp; lattice/fluid_checkpoint.cpp): every buffer of the state —
  /// both lattices, the geometry with its runs and links, the step counts. load() needs a fluid
  /// built from the same parameters.
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

 private:
  FluidParams params_;
  std::int64_t steps_ = 0;
  std::unique_ptr<FluidState> impl_;
};

}  // namespace lbdem::lbm

#pragma once
// lbdem::coupling::Coupler — fluid–solid coupling between the lattice Boltzmann fluid (lattice
// units) and the DEM (SI), SPEC.md §1.4, paper §2.3. What every scheme shares is here and in
// bodies.hpp (the body list), mapping.hpp (solid nodes, Aidun's cover/uncover impulses,
// eqs. 20–23, and the refill) and background_pressure.hpp; what a scheme does is its struct in
// coupling/<scheme>/ (coupling/README.md, schemes.hpp), chosen once at construction.
//
// One coupled step (paper Fig. 1), driven by Simulation:
//   map(dem)     bodies → solid nodes and their events (mapping.hpp); then u_w per boundary link
//                of the fluid (lattice/geometry.hpp): for a body u_w = U + ω × (x_w − R) at the
//                link midpoint x_w = x_f + ½e_α (SPEC.md §1.4), for a domain wall the velocity
//                the fluid's link list carries (the halo rule is the fluid's, boundary/halo.hpp);
//   fluid step   eq. (16) on every link through the fluid's batch link exchange
//                (lbm::LinkExchange: u_w in, f̃_α(x_f, t) and f_ᾱ(x_f, t+1) of every link out);
//   apply(dem)   the scheme's momentum exchange δF per link (eq. 17, or Wen's) summed per body
//                into force (eq. 18) and torque (x_w − R) × δF (eq. 19), plus the impulses and
//                the background-pressure force, in SI (force per depth × thickness t, SPEC.md
//                §2), into the DEM's external force, held fixed over the DEM sub-steps.
//
// Force averaging (coupling.force_averaging = 2). Near τ = ½ the non-equilibrium part of the
// populations changes sign every step (BGK: f_neq → (1 − 1/τ) f_neq, −0.96 at τ = 0.51), and so
// does the momentum exchange. Fed back through the moving-wall term, that period-2 mode grows:
// measured in scenes/dkt_uhlmann2005 (τ = 0.51, d = 32 δx), the lateral force and the torque
// alternate sign every step and grow ≈ 4 % per step until the run stops at step 350 (Mach
// above the bound), with BGK or TRT, with or without Aidun's impulses. The mean of two
// successive steps has zero gain at the period-2 frequency and a half-step lag elsewhere; with
// it the run is stable and reaches Uhlmann's (2005) trailing u_max. On by default since the
// stability map measured it (params.hpp); the paper's single-step force is force_averaging = 1
// (at the paper's τ = 1 the mode is damped at once, and the two agree).
//
// Domain-wall links (the box's own bounce-back sides) are the fluid's: they are not in the link
// exchange, so a coupled step costs what the bodies' links cost. With track_boundary_force
// their momentum exchange is summed into boundary_force(), so that the total momentum balance
// can be checked (the tests do; it costs a pass over the wall links per step).
//
// A scheme with needs_solid_fraction (psm, coupling/psm/scheme.hpp): the mapping makes solid
// nodes of the walls only; map() then writes the discs' solid fraction and u_s per node into
// the fluid's partially saturated list (solid_fraction.hpp), the fluid step returns B Σ Ω^s e
// per node, and collect sums the scheme's node_force per owning disc in node order (after the
// wall links), with the torque about R at the node. The background load is the buoyancy alone
// (the pressure-gradient part is in node_force).
#include <array>
#include <cstdint>
#include <vector>

#include "lbdem/coupling/background_pressure.hpp"
#include "lbdem/coupling/bodies.hpp"
#include "lbdem/coupling/lacking_links.hpp"
#include "lbdem/coupling/mapping.hpp"
#include "lbdem/coupling/params.hpp"
#include "lbdem/coupling/solid_fraction.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/units/units.hpp"

namespace lbdem::coupling {

class Coupler {
 public:
  /// `fluid` must outlive the coupler; it gets the link exchange installed. Throws SceneError
  /// for schemes that are not registered (coupling/schemes.hpp).
  Coupler(const CouplingParams& params, const BodySetup& bodies, const BackgroundPressure& background,
          const Units& units, lbm::Fluid& fluid, const dem::DemSystem& dem);
  ~Coupler();
  Coupler(const Coupler&) = delete;
  Coupler& operator=(const Coupler&) = delete;

  /// The first map (and the first after a frozen stage): solid nodes of the current state,
  /// uncovered nodes refilled, no impulses, no force history; with Ladd's shell the discs'
  /// interior fluid set to their rigid-body motion.
  void initialise(const dem::DemSystem& dem);
  /// Bodies at their current DEM state → solid nodes, link velocities, Aidun impulses.
  /// `step` names the step in error messages.
  void map(const dem::DemSystem& dem, std::int64_t step);
  /// After the fluid step: the momentum exchange per body, then force and torque (SI) of each
  /// particle into the DEM (the mean of the last two steps' with force_averaging = 2).
  void apply(dem::DemSystem& dem);
  /// While the fluid is frozen (a loading stage with "fluid": "frozen"): buoyancy −ρ0 V g only.
  void apply_buoyancy(dem::DemSystem& dem) const;
  /// Before the first step: the background-pressure force only (no exchange yet), so that the
  /// DEM's first half kick does not run on gravity alone.
  void apply_background(dem::DemSystem& dem) const;

  /// Discs removed from the DEM (an excavation: `removed` holds one flag per disc before the
  /// removal, `bodies` the setup of the discs left): their nodes become fluid at rest
  /// (Mapping::release), the body list is the DEM's again, the per-body loads start empty, and
  /// the bodies are mapped afresh (initialise: no impulses, no force history).
  void remove_bodies(const std::vector<std::uint8_t>& removed, const BodySetup& bodies,
                     const dem::DemSystem& dem);
  /// The body list of `bodies` over the DEM's discs, per-body loads cleared, the mapping kept
  /// (a restart after an excavation, before load()).
  void set_bodies(const BodySetup& bodies, const dem::DemSystem& dem);
  /// Nodes made fluid by the last remove_bodies().
  std::int64_t released_last_removal() const { return mapping_.released(); }

  /// Checkpoint (io/checkpoint.hpp; coupling/coupler_checkpoint.cpp): the force-averaging
  /// history, the loads of the last step, the link exchange and the mapping. load() takes the
  /// DEM already restored (the body list is taken from it again).
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r, const dem::DemSystem& dem);

  /// The plain reference path: every map marks all bodies, the fluid rebuilds its runs and
  /// links from the whole lattice, the link exchange takes the batch form, and collect sums the
  /// links in one serial pass (the incremental map, the fused exchange and the collect by kept
  /// owners are tested against it).
  void use_reference_mapping();

  // ---- introspection (tests, monitors), lattice units. Per body: discs first (body i is
  // particle i), then the DEM walls that bound the fluid (bodies.hpp).
  const Bodies& bodies() const { return bodies_; }
  /// Momentum exchange (eqs. 17–19 or Wen; for psm the wall links and the node forces) of the
  /// last fluid step, per body.
  const std::vector<Load>& link_loads() const { return link_loads_; }
  /// Aidun impulses (eqs. 20–23) of the last map, per body.
  const std::vector<Load>& impulse_loads() const { return impulse_loads_; }
  /// Background-pressure force ρ0 V (a_f − g) per particle (constant).
  const std::vector<Load>& background_loads() const { return background_loads_; }
  /// The load on the links body b lacks in the last fluid step, in the scheme's LackingModel
  /// (lacking_links.hpp), added to its load by apply(); zero for a wall and for a disc that touches no solid.
  Load lacking_link_load(int b) const { return lacking_.load(bodies_, b, lacking_model_); }
  /// Momentum exchange of the last fluid step on the domain's own bounce-back sides; throws
  /// std::logic_error unless track_boundary_force(true) was called before the step.
  Vec boundary_force() const;
  /// Sum the domain walls' momentum exchange every step (off by default: nothing in a run
  /// reads it). Call it after initialise() and before the steps.
  void track_boundary_force(bool on);
  /// The body owning node (x, y) after the last map (a solid node's, or with Ladd's shell an
  /// interior node's), or -1 (the open fluid; psm's discs own no node, see partial_saturation).
  std::int32_t node_owner(int x, int y) const { return mapping_.owner(x, y); }
  std::int64_t covered_last_map() const { return mapping_.covered(); }
  /// The nodes whose owner the last map changed (covered, uncovered, handed over): none means
  /// that map wrote no population.
  std::size_t changed_last_map() const { return mapping_.changed_nodes().size(); }
  std::int64_t uncovered_last_map() const { return mapping_.uncovered(); }
  std::int64_t uncovered_far_last_map() const { return mapping_.uncovered_far(); }
  /// psm: the partially saturated nodes of the last map and step (empty for other schemes),
  /// and the owning body of each.
  const lbm::PartialSaturation& partial_saturation() const { return partial_; }
  const std::vector<std::int32_t>& partial_owners() const { return solid_fraction_.owners(); }

 private:
  void start(const dem::DemSystem& dem);  // initialise() without the interior fluid's reset
  template <class S>
  void collect();
  // collect's paths (coupler_links.cpp), the same adds in the same order: one serial pass
  // looking each link's owner up (the reference), and the runs map() kept (link_owner_,
  // run_start_), summed by the fused step (fused_row) or by collect_by_owner. The order: per
  // run (consecutive links of one body in one row), the run's terms summed from zero in link
  // order, and the runs' sums added to their body's load in link order.
  template <class S>
  void collect_serial(const std::vector<lbm::BoundaryLink>& links);
  template <class S>
  void collect_by_owner(const std::vector<lbm::BoundaryLink>& links);
  template <class S>
  void collect_walls();                                             // boundary_force_ from wall_exchange_
  int owner_of(const lbm::BoundaryLink& l) const;                   // the body owning a Solid link's node
  std::array<int, 2> solid_node(const lbm::BoundaryLink& l) const;  // its node, periodic image inside
  /// Per link of the current list: its body or kNoBody. map() derives it in its parallel loop,
  /// load() for the restored list (derive_link_owners), both through link_owner.
  static constexpr std::int32_t kNoBody = -1;
  std::int32_t link_owner(const lbm::BoundaryLink& l) const;
  void derive_link_owners();
  void derive_runs(const std::vector<lbm::BoundaryLink>& links);           // the runs from link_owner_
  void derive_owners_by_row(const std::vector<lbm::BoundaryLink>& links);  // the rows that changed
  void choose_scheme();     // collect_ and the fused rows of params_.scheme
  void set_fused(bool on);  // the fused link exchange (coupler_links.cpp) or the batch form
  void map_links();         // map()'s link part: owners and runs, u_w in the batch form
  void ready_fused();       // the run sums and lacking parts the fused step writes
  /// The fused exchange of fluid row y (LinkExchange::row; context: the coupler).
  template <class S, class T>
  static void fused_row(void* context, lbm::Populations<T>& p, const lbm::Geometry& geo, int y);
  std::vector<std::int32_t> link_owner_;
  // The owners hold for the links of this geometry version (Fluid::geometry_version): while
  // it is unchanged, no node changed side or owner (a hand-over sets a solid velocity), and
  // map() derives only the links' velocities again.
  static constexpr std::uint64_t kNoVersion = ~std::uint64_t(0);
  std::uint64_t owners_version_ = kNoVersion;
  std::vector<std::int32_t> run_start_;  // the runs' first links, then links.size()
  std::vector<std::int32_t> run_body_;   // each run's body (kNoBody: links of no body)
  std::vector<std::int32_t> row_run_;    // the runs of fluid row y: row_run_[y] .. row_run_[y + 1]
  std::vector<int> link_rows_;           // the fluid's link rows the owners were derived for
  std::vector<std::int32_t> old_owner_;  // derive_owners_by_row's last owners
  std::vector<std::uint8_t> row_dirty_;  // the rows whose owners and runs are derived again
  std::vector<std::int32_t> old_run_start_, old_run_body_, old_row_run_;  // derive_runs' last runs
  std::vector<Load> run_sum_;     // each run's sum (fused_row or collect_by_owner)
  bool lacking_counted_ = false;  // lacking_ holds the fused exchange's counts of the last step
  bool lacking_kept_ = false;     // ... and the coming step keeps them (map_links)
  bool serial_collect_ = false;

  lbm::Fluid& fluid_;
  lbm::LinkExchange exchange_;
  lbm::LinkExchange wall_exchange_;  // the wall links' populations (track_boundary_force)
  bool track_boundary_force_ = false;
  Units units_;
  CouplingParams params_;
  BackgroundPressure background_;
  void (Coupler::*collect_)() = nullptr;  // collect<S> of the chosen scheme
  bool have_last_ = false;
  Bodies bodies_;
  Mapping mapping_;
  bool partially_saturated_ = false;  // the scheme needs the solid fraction
  bool interior_fluid_ = false;       // the scheme keeps the discs' interior fluid (Ladd)
  SolidFraction solid_fraction_;
  lbm::PartialSaturation partial_;
  LackingLinks lacking_;                             // per-disc link sums of the last collect
  std::vector<LackingLinks> lacking_parts_;          // collect_by_owner's per-thread counts
  LackingModel lacking_model_ = LackingModel::Rest;  // the scheme's (lacking_links.hpp)
  std::vector<Load> link_loads_, impulse_loads_, background_loads_, last_loads_, buoyancy_loads_;
  Vec boundary_force_{0.0, 0.0};
};

}  // namespace lbdem::coupling

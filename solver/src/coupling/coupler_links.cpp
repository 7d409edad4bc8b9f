// The coupler's link side (coupling/coupler.hpp): each link's body, the runs of one body's
// links, eq. (16) with u_w of the body and the momentum exchange of the chosen scheme, and
// the sums per body (eqs. 17–19).
//
// Two ways through the links, bit for bit the same sums:
//  - fused (default, the schemes on solid nodes): the fluid step calls fused_row for each row
//    (boundary/bounce_back.hpp, LinkExchange::row), which takes u_w from the body, bounces the
//    link back, and sums the run's δF and torque as it goes. No per-link array is written or
//    read: on the sand scene at the paper's resolution (248k links) the three arrays of the
//    batch form cost more memory traffic than the links themselves.
//  - batch (Ladd's shell, whose links are exchanged before the kernel; psm; the reference
//    path): map() writes u_w per link, the step f̃_α and f_ᾱ per link, collect sums them.
#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "lbdem/core/error.hpp"
#include "lbdem/coupling/coupler.hpp"
#include "lbdem/coupling/schemes.hpp"
#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::coupling {

namespace {
// x_w, the link's midpoint, where u_w is taken and δF acts.
Vec link_point(const lbm::BoundaryLink& l) {
  return Vec{l.x + 0.5 * lbm::d2q9::ex[l.direction], l.y + 0.5 * lbm::d2q9::ey[l.direction]};
}
}  // namespace

void Coupler::choose_scheme() {
  const bool registered = Schemes::with(params_.scheme, [&](auto scheme) {
    using S = decltype(scheme);
    partially_saturated_ = S::needs_solid_fraction;
    interior_fluid_ = S::keeps_interior_fluid;
    lacking_model_ = S::lacking_model;
    collect_ = &Coupler::collect<S>;
    exchange_.row_double = &Coupler::fused_row<S, double>;
    exchange_.row_float = &Coupler::fused_row<S, float>;
  });
  if (!registered)
    throw SceneError("/coupling/scheme", "the coupling scheme is not registered in this build (available: " +
                                             Schemes::names() + ")");
}

void Coupler::set_fused(bool on) {
  exchange_.context = on ? this : nullptr;
}

void Coupler::use_reference_mapping() {
  mapping_.set_incremental(false);
  fluid_.set_incremental_geometry(false);
  serial_collect_ = true;
  set_fused(false);
  map_links();  // the batch form's u_w for the coming step (the last map was fused)
}

std::array<int, 2> Coupler::solid_node(const lbm::BoundaryLink& l) const {
  // A link across a periodic side points at the halo; its solid node is the image inside.
  int x = l.solid_x(), y = l.solid_y();
  if (x < 0) x += fluid_.nx();
  if (x >= fluid_.nx()) x -= fluid_.nx();
  if (y < 0) y += fluid_.ny();
  if (y >= fluid_.ny()) y -= fluid_.ny();
  return {x, y};
}

int Coupler::owner_of(const lbm::BoundaryLink& l) const {
  const auto [x, y] = solid_node(l);
  return mapping_.owner(x, y);
}

std::int32_t Coupler::link_owner(const lbm::BoundaryLink& l) const {
  if (l.target == lbm::LinkTarget::Shell) {
    // The body whose surface the population meets first: the one it starts inside (an inner
    // link), else the one it enters (an outer link).
    const std::int32_t inside = mapping_.owner(l.x, l.y);
    if (inside != Mapping::kNone) return inside;
  }
  return std::max(kNoBody, std::int32_t(owner_of(l)));
}

void Coupler::map_links() {
  // Each body link of the current geometry (boundary_links() rebuilds it after the events):
  // its owner and runs, and in the batch form its u_w for eq. (16) in the coming step. The
  // domain walls' links are not in the list: the fluid bounces them back itself.
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  const std::uint64_t version = fluid_.geometry_version();
  // The owners of an unchanged geometry are the last map's (a creeping packing: the sand
  // scene's grains change 0.8 nodes per step, bench_coupling).
  const bool owners_known = owners_version_ == version && link_owner_.size() == links.size();
  const bool batch = !exchange_.fused();
  if (batch) exchange_.velocity.resize(links.size());
  const auto n = static_cast<std::ptrdiff_t>(links.size());
  // The lacking-link counts depend on the links, their owners and the discs' anchors only: while
  // none changed, the fused exchange keeps the last step's (the sand scene: most steps).
  lacking_kept_ = !batch && owners_known && lacking_counted_ && lacking_.anchors_hold(bodies_);
  if (!owners_known) {
    derive_owners_by_row(links);
    derive_runs(links);
    owners_version_ = version;
  }
  if (batch) {
    // Run by run, the body's state in registers; links of no body get u_w = 0 (the fluid's
    // solids inside the domain are the mapping's, so there are none).
    const auto runs = static_cast<std::ptrdiff_t>(run_body_.size());
#pragma omp parallel for schedule(static) if (n > 16384)
    for (std::ptrdiff_t r = 0; r < runs; ++r) {
      const std::int32_t b = run_body_[std::size_t(r)];
      const Bodies::Body o = b == kNoBody ? Bodies::Body{} : bodies_[b];
      for (std::int32_t k = run_start_[std::size_t(r)]; k < run_start_[std::size_t(r) + 1]; ++k) {
        const Vec x = link_point(links[std::size_t(k)]);
        exchange_.velocity[std::size_t(k)] = b == kNoBody ? Vec{0.0, 0.0} : bodies_.velocity(o, x[0], x[1]);
      }
    }
  } else {
    ready_fused();
  }
}

void Coupler::derive_owners_by_row(const std::vector<lbm::BoundaryLink>& links) {
  // A link's owner is its solid node's (its fluid node's across a shell), so it can have
  // changed only in the rows of the nodes whose owner the last map changed and the rows on
  // either side (across a periodic side too: marking a row too many is harmless). There the
  // geometry derived the links again; every other row holds the links it held, in the same
  // order, and keeps their owners (the sand scene: a handful of rows of 1396 a step).
  const std::vector<int>& rows = fluid_.boundary_link_rows();
  const int ny = fluid_.ny(), nx = fluid_.nx();
  const bool by_rows = owners_version_ != kNoVersion && link_rows_.size() == rows.size();
  row_dirty_.assign(std::size_t(ny), std::uint8_t(!by_rows));
  if (by_rows)
    for (const std::uint32_t node : mapping_.changed_nodes()) {
      const int y = int(node / std::uint32_t(nx));
      for (int d = -1; d <= 1; ++d) row_dirty_[std::size_t((y + d + ny) % ny)] = 1;
    }
  old_owner_.swap(link_owner_);
  link_owner_.resize(links.size());
  // The owner map is read 32 links ahead: without it the read of the owner missed the cache,
  // 61 % of the loop's samples (sand scene).
  constexpr int kAhead = 32;
#pragma omp parallel for schedule(dynamic, 16) if (links.size() > 16384)
  for (int y = 0; y < ny; ++y) {
    const int a = rows[std::size_t(y)], e = rows[std::size_t(y) + 1];
    if (!row_dirty_[std::size_t(y)] && e - a == link_rows_[std::size_t(y) + 1] - link_rows_[std::size_t(y)]) {
      std::copy_n(old_owner_.begin() + link_rows_[std::size_t(y)], e - a, link_owner_.begin() + a);
      continue;
    }
    row_dirty_[std::size_t(y)] = 1;  // derived again, runs too (derive_runs)
    for (int k = a; k < e; ++k) {
      if (k + kAhead < e) {
        const auto [x, y_s] = solid_node(links[std::size_t(k + kAhead)]);
        mapping_.prefetch_owner(x, y_s);
      }
      link_owner_[std::size_t(k)] = link_owner(links[std::size_t(k)]);
    }
  }
  link_rows_ = rows;
}

void Coupler::derive_link_owners() {
  // map()'s derivation with nothing known: every row derived again, the lacking links counted.
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  owners_version_ = kNoVersion;
  lacking_kept_ = false;
  derive_owners_by_row(links);
  derive_runs(links);
  owners_version_ = fluid_.geometry_version();
  if (exchange_.fused()) ready_fused();
}

void Coupler::derive_runs(const std::vector<lbm::BoundaryLink>& links) {
  // The runs partition the list: a run starts at a row's first link and wherever the owner (or
  // kNoBody) changes within the row, so that each run lies in one row (the fused exchange sums
  // a run on the thread that updates its row). row_run_[y] is the first run of row y. The rows
  // derive_owners_by_row left alone (row_dirty_ clear) keep their runs, moved with the row's
  // first link; the others are derived again (serially: a handful of rows a step).
  const std::vector<int>& rows = fluid_.boundary_link_rows();
  const int ny = fluid_.ny();
  old_run_start_.swap(run_start_);
  old_run_body_.swap(run_body_);
  old_row_run_.swap(row_run_);
  const bool keep = old_row_run_.size() == std::size_t(ny) + 1;
  run_start_.clear();
  run_body_.clear();
  row_run_.resize(std::size_t(ny) + 1);
  for (int y = 0; y < ny; ++y) {
    row_run_[std::size_t(y)] = std::int32_t(run_body_.size());
    const int a = rows[std::size_t(y)], e = rows[std::size_t(y) + 1];
    if (keep && !row_dirty_[std::size_t(y)]) {
      const std::int32_t r0 = old_row_run_[std::size_t(y)], r1 = old_row_run_[std::size_t(y) + 1];
      const std::int32_t shift = r1 > r0 ? a - old_run_start_[std::size_t(r0)] : 0;
      for (std::int32_t r = r0; r < r1; ++r) {
        run_start_.push_back(old_run_start_[std::size_t(r)] + shift);
        run_body_.push_back(old_run_body_[std::size_t(r)]);
      }
      continue;
    }
    for (int k = a; k < e; ++k)
      if (k == a || link_owner_[std::size_t(k)] != link_owner_[std::size_t(k) - 1]) {
        run_start_.push_back(k);
        run_body_.push_back(link_owner_[std::size_t(k)]);
      }
  }
  row_run_[std::size_t(ny)] = std::int32_t(run_body_.size());
  run_start_.push_back(std::int32_t(links.size()));
}

void Coupler::ready_fused() {
  // What the fused rows write in the coming step: one sum per run, the lacking-link counts one
  // part per thread of the kernel's team. All parts reset here: a team smaller than the maximum
  // leaves parts unused, and those must merge as zeros, not as an earlier step's counts.
  run_sum_.resize(run_body_.size());
  if (lacking_kept_) return;
  lacking_parts_.resize(std::size_t(omp_get_max_threads()));
  for (LackingLinks& part : lacking_parts_) part.reset(bodies_);
}

template <class S, class T>
void Coupler::fused_row(void* context, lbm::Populations<T>& p, const lbm::Geometry& geo, int y) {
  // exchange_links_of_row's eq. (16), with u_w taken from the body here, then collect's terms:
  // the same values in the same order, so the sums are collect_serial's bit for bit.
  Coupler& c = *static_cast<Coupler*>(context);
  const bool local = !c.exchange_.reference_density;
  LackingLinks& lacking = c.lacking_parts_[std::size_t(omp_get_thread_num())];
  std::size_t last = ~std::size_t(0);
  T drho = T(0);
  for (std::int32_t r = c.row_run_[std::size_t(y)]; r < c.row_run_[std::size_t(y) + 1]; ++r) {
    const std::int32_t b = c.run_body_[std::size_t(r)];
    const Bodies::Body o = b == kNoBody ? Bodies::Body{} : c.bodies_[b];
    Load sum{};
    for (std::int32_t k = c.run_start_[std::size_t(r)]; k < c.run_start_[std::size_t(r) + 1]; ++k) {
      const lbm::BoundaryLink& l = geo.links[std::size_t(k)];
      const Vec x = link_point(l);
      const Vec d = c.bodies_.offset(o, x[0], x[1]);  // x_w − R: u_w's and the torque's arm
      const Vec u_w = b == kNoBody ? Vec{0.0, 0.0} : Bodies::velocity_at(o, d);
      const int a = l.direction;
      const auto [f_out, f_back] = lbm::bounce_row_link(
          p, l, lbm::d2q9::ex[a] * u_w[0] + lbm::d2q9::ey[a] * u_w[1], local, last, drho);
      if (b == kNoBody) continue;
      const Vec f = S::link_force(a, u_w, double(f_out) + lbm::d2q9::w[a], double(f_back) + lbm::d2q9::w[a]);
      if (!c.lacking_kept_) lacking.add(c.bodies_, b, l);  // integer link counts (lacking_links.hpp)
      add_load(sum, Bodies::term_at(d, f[0], f[1]));
    }
    c.run_sum_[std::size_t(r)] = sum;
  }
}

template <class S>
void Coupler::collect_serial(const std::vector<lbm::BoundaryLink>& links) {
  // The reference: each link's owner looked up again, the order of derive_runs' runs.
  std::fill(link_loads_.begin(), link_loads_.end(), Load{});
  Load sum{};
  int run = kNoBody, row = -1;  // the body and row of the run `sum` holds
  for (std::size_t k = 0; k < links.size(); ++k) {
    const lbm::BoundaryLink& l = links[k];
    const Vec f = S::link_force(l.direction, exchange_.velocity[k], exchange_.f_out[k], exchange_.f_back[k]);
    const int b = link_owner(l);
    if (b != run || l.y != row) {
      if (run >= 0) add_load(link_loads_[std::size_t(run)], sum);
      run = b, row = l.y;
      sum = Load{};
    }
    if (b < 0) continue;
    lacking_.add(bodies_, b, l);
    const Vec x = link_point(l);
    bodies_.add(sum, b, f[0], f[1], x[0], x[1]);
  }
  if (run >= 0) add_load(link_loads_[std::size_t(run)], sum);
}

template <class S>
void Coupler::collect_by_owner(const std::vector<lbm::BoundaryLink>& links) {
  // The batch form over the owners and runs map() found: the runs are independent, each summed
  // by one thread in registers; the lacking-link counts (integers, order-free) one part per
  // thread, merged.
  const auto runs = static_cast<std::ptrdiff_t>(run_body_.size());
  run_sum_.resize(run_body_.size());
  const bool parallel = links.size() > 16384;
  lacking_parts_.resize(std::size_t(parallel ? omp_get_max_threads() : 1));
  for (LackingLinks& part : lacking_parts_) part.reset(bodies_);  // see ready_fused
#pragma omp parallel if (parallel)
  {
    LackingLinks& mine = lacking_parts_[std::size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::ptrdiff_t r = 0; r < runs; ++r) {
      const std::int32_t b = run_body_[std::size_t(r)];
      if (b == kNoBody) continue;
      const Bodies::Body o = bodies_[b];
      Load sum{};
      for (std::int32_t k = run_start_[std::size_t(r)]; k < run_start_[std::size_t(r) + 1]; ++k) {
        const lbm::BoundaryLink& l = links[std::size_t(k)];
        const Vec f = S::link_force(l.direction, exchange_.velocity[std::size_t(k)],
                                    exchange_.f_out[std::size_t(k)], exchange_.f_back[std::size_t(k)]);
        // A shell's inner and outer links cancel in pairs in the counts; where two discs'
        // interiors touch, each lacks the outer links there.
        mine.add(bodies_, b, l);
        const Vec x = link_point(l);
        bodies_.add(sum, o, f[0], f[1], x[0], x[1]);
      }
      run_sum_[std::size_t(r)] = sum;
    }
  }
}

template <class S>
void Coupler::collect_walls() {
  // The domain walls' momentum exchange in their link order, from the populations map() read
  // before the step (Fluid::wall_link_populations: what the step bounced back there).
  Vec wall{0.0, 0.0};
  const std::vector<lbm::BoundaryLink>& links = fluid_.wall_links();
  if (wall_exchange_.f_out.size() != links.size())
    throw std::logic_error("Coupler::collect: the wall links changed since map()");
  for (std::size_t k = 0; k < links.size(); ++k) {
    const Vec f = S::link_force(links[k].direction, wall_exchange_.velocity[k], wall_exchange_.f_out[k],
                                wall_exchange_.f_back[k]);
    wall[0] += f[0];
    wall[1] += f[1];
  }
  boundary_force_ = wall;
}

template <class S>
void Coupler::collect() {
  // The scheme's δF per link, summed per body (deterministic; the order of derive_runs);
  // eqs. (18)–(19) with the torque of δF about R applied at the link midpoint x_w.
  // link_owner_ belongs to the current list: map() derives it with every list it makes, and
  // load() with the restored one (derive_link_owners).
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  if (link_owner_.size() != links.size() || run_start_.empty() ||
      std::size_t(run_start_.back()) != links.size())
    throw std::logic_error("Coupler::collect: the link owners were not derived for the current link list");
  // Every path counts the lacking links (lacking_links.hpp); the fused one keeps them while they
  // hold (map_links).
  const bool fused = exchange_.fused();  // never with serial_collect_ (use_reference_mapping)
  if (!(fused && lacking_kept_)) lacking_.reset(bodies_);
  lacking_counted_ = fused;
  if (serial_collect_) {
    collect_serial<S>(links);
  } else {
    // The runs' sums (the fused step's or collect_by_owner's), per body in link order.
    if (!fused) collect_by_owner<S>(links);
    if (!(fused && lacking_kept_))
      for (const LackingLinks& part : lacking_parts_) lacking_.merge(part);
    std::fill(link_loads_.begin(), link_loads_.end(), Load{});
    for (std::size_t r = 0; r < run_body_.size(); ++r)
      if (run_body_[r] != kNoBody) add_load(link_loads_[std::size_t(run_body_[r])], run_sum_[r]);
  }
  if (track_boundary_force_) collect_walls<S>();
  if constexpr (S::needs_solid_fraction) {
    // The node forces per owning disc in node order (deterministic), torque about R at the
    // node (coupling/psm/scheme.hpp).
    const double tau = fluid_.params().tau;
    const Vec& body_force = fluid_.params().body_force;
    const auto nx = std::uint32_t(fluid_.nx());
    const std::vector<std::int32_t>& owners = solid_fraction_.owners();
    for (std::size_t k = 0; k < partial_.node.size(); ++k) {
      const double b = lbm::psm_weight(partial_.solid_fraction[k], tau, partial_.linear_weighting);
      const Vec f = S::node_force(partial_.momentum[k], b, body_force);
      const std::uint32_t n = partial_.node[k];
      bodies_.add(link_loads_[std::size_t(owners[k])], owners[k], f[0], f[1], int(n % nx), int(n / nx));
    }
  }
}

}  // namespace lbdem::coupling

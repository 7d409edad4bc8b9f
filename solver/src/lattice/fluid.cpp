// The Fluid facade (lattice/fluid.hpp): checks of the parameters, the step, node access and the
// geometry calls of the coupling. The engine is lattice/engine.hpp, the monitors
// diagnostics/fluid_diagnostics.cpp.
#include "lbdem/lattice/fluid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lbdem/lattice/engine.hpp"

namespace lbdem::lbm {
namespace {

void validate(const FluidParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("lbm::Fluid: " + what); };
  if (p.nx < 1 || p.ny < 1) fail("lattice size must be at least 1 x 1");
  if (!(p.tau > 0.5) || !std::isfinite(p.tau)) fail("tau must be finite and > 1/2 (eq. 2: nu > 0)");
  if (p.collision != CollisionOperator::BGK && !(p.trt_magic > 0.0))
    fail("TRT/MRT magic parameter must be > 0");
  if (p.collision == CollisionOperator::MRT && !(p.mrt_bulk_rate > 0.0 && p.mrt_bulk_rate < 2.0 &&
                                                 p.mrt_epsilon_rate > 0.0 && p.mrt_epsilon_rate < 2.0))
    fail("MRT bulk and epsilon rates must lie in (0, 2)");
  if (!(p.initial_density > 0.0)) fail("initial density must be > 0");
  const auto& b = p.boundaries;
  if ((b[kXMin].type == BoundaryType::Periodic) != (b[kXMax].type == BoundaryType::Periodic))
    fail("x_min and x_max must both be periodic or neither");
  if ((b[kYMin].type == BoundaryType::Periodic) != (b[kYMax].type == BoundaryType::Periodic))
    fail("y_min and y_max must both be periodic or neither");
  const bool zx = is_zou_he(b[kXMin].type) || is_zou_he(b[kXMax].type);
  const bool zy = is_zou_he(b[kYMin].type) || is_zou_he(b[kYMax].type);
  if (zx && zy) fail("Zou-He boundaries on an x side and a y side meet at a corner, which is undefined");
  for (int s = 0; s < 4; ++s)
    if (b[s].type == BoundaryType::Pressure && !(b[s].density > 0.0))
      fail(std::string("pressure boundary ") + side_name(s) + " needs a density > 0");
  if (zx && p.nx < 2) fail("Zou-He sides in x need nx >= 2");
  if (zy && p.ny < 2) fail("Zou-He sides in y need ny >= 2");
}

void check_inside(const FluidParams& p, int x, int y) {
  if (x < 0 || y < 0 || x >= p.nx || y >= p.ny)
    throw std::out_of_range("lbm::Fluid: node (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside the lattice");
}

}  // namespace

Fluid::Fluid(const FluidParams& params) : params_(params) {
  validate(params_);
  impl_ = std::make_unique<FluidState>(params_);
}
Fluid::~Fluid() = default;
Fluid::Fluid(Fluid&&) noexcept = default;
Fluid& Fluid::operator=(Fluid&&) noexcept = default;

void Fluid::step() {
  impl_->visit([&](auto& e) { e.template step<false>(impl_->geo, impl_->link_exchange, impl_->partial); });
  ++steps_;
}

void Fluid::step_reference() {
  impl_->visit([&](auto& e) { e.template step<true>(impl_->geo, impl_->link_exchange, impl_->partial); });
  ++steps_;
}

double Fluid::density(int x, int y) const {
  check_inside(params_, x, y);
  if (is_solid(x, y)) return std::numeric_limits<double>::quiet_NaN();
  return impl_->visit([&](const auto& e) { return e.macro(x, y).rho; });
}

Vec Fluid::velocity(int x, int y) const {
  check_inside(params_, x, y);
  if (is_solid(x, y)) return impl_->geo.solid_velocity[impl_->geo.id(x, y)];
  return impl_->visit([&](const auto& e) {
    const auto m = e.macro(x, y);
    return Vec{m.ux, m.uy};
  });
}

void Fluid::fields(std::vector<double>& rho, std::vector<double>& ux, std::vector<double>& uy) const {
  const int nx = params_.nx, ny = params_.ny;
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  rho.resize(n);
  ux.resize(n);
  uy.resize(n);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y) {
    const std::size_t k = static_cast<std::size_t>(nx) * y;
    fields_row(y, rho.data() + k, ux.data() + k, uy.data() + k);
  }
}

void Fluid::fields_row(int y, double* rho, double* ux, double* uy) const {
  const Geometry& geo = impl_->geo;
  impl_->visit([&](const auto& e) {
    for (int x = 0; x < params_.nx; ++x) {
      if (geo.flag(x, y) == kSolid) {
        rho[x] = std::numeric_limits<double>::quiet_NaN();
        ux[x] = geo.solid_velocity[geo.id(x, y)][0];
        uy[x] = geo.solid_velocity[geo.id(x, y)][1];
      } else {
        const auto m = e.macro(x, y);
        rho[x] = m.rho;
        ux[x] = m.ux;
        uy[x] = m.uy;
      }
    }
  });
}

double Fluid::population(int x, int y, int i) const {
  check_inside(params_, x, y);
  return impl_->visit([&](const auto& e) { return e.population(x, y, i); });
}
void Fluid::set_population(int x, int y, int i, double f) {
  check_inside(params_, x, y);
  impl_->visit([&](auto& e) { e.set_population(x, y, i, f); });
}
void Fluid::set_equilibrium(int x, int y, double rho, Vec u) {
  check_inside(params_, x, y);
  impl_->visit([&](auto& e) { e.set_equilibrium(x, y, rho, u); });
}

void Fluid::set_solid(int x, int y, bool solid, Vec velocity) {
  check_inside(params_, x, y);
  Geometry& geo = impl_->geo;
  if (geo.flag(x, y) == kZouHe)
    throw std::invalid_argument("lbm::Fluid: a Zou-He boundary node cannot be made solid");
  geo.set_flag(x, y, solid ? kSolid : kFluid);
  geo.solid_velocity[geo.id(x, y)] = solid ? velocity : Vec{0.0, 0.0};
  ++geo.version;  // the split of links into resting and moving ones may have changed
}

void Fluid::set_incremental_geometry(bool on) {
  impl_->geo.incremental = on;
}

void Fluid::set_periodic_bodies(std::array<bool, 2> axes) {
  const auto& b = params_.boundaries;
  if ((axes[0] && b[kXMin].type != BoundaryType::Periodic) ||
      (axes[1] && b[kYMin].type != BoundaryType::Periodic))
    throw std::invalid_argument("lbm::Fluid: bodies across a side that is not periodic");
  Geometry& geo = impl_->geo;
  if (geo.bodies_across == axes) return;
  geo.bodies_across = axes;
  geo.whole = true;  // the links across the sides are new: a full rebuild
  geo.dirty = true;
}

bool Fluid::is_solid(int x, int y) const {
  check_inside(params_, x, y);
  return impl_->geo.flag(x, y) == kSolid;
}

void Fluid::set_solid_velocity(int x, int y, Vec velocity) {
  check_inside(params_, x, y);
  impl_->geo.solid_velocity[impl_->geo.id(x, y)] = velocity;
  ++impl_->geo.version;
}

void Fluid::set_zone(int x, int y, std::int32_t zone) {
  check_inside(params_, x, y);
  impl_->geo.set_zone(x, y, zone);
}

std::int32_t Fluid::zone(int x, int y) const {
  check_inside(params_, x, y);
  const Geometry& geo = impl_->geo;
  return geo.zone.empty() ? 0 : geo.zone[geo.id(x, y)];
}

const std::vector<BoundaryLink>& Fluid::boundary_links() {
  return impl_->geo.current_links(params_);
}

std::uint64_t Fluid::geometry_version() const {
  return impl_->geo.version;
}

std::int64_t Fluid::fluid_nodes() {
  impl_->geo.current_links(params_);
  return std::int64_t(impl_->geo.fluid_nodes);
}

const std::vector<int>& Fluid::boundary_link_rows() const {
  return impl_->geo.row_links;
}

Vec Fluid::link_velocity(const BoundaryLink& l) const {
  return impl_->geo.link_velocity(l);
}

const std::vector<BoundaryLink>& Fluid::wall_links() {
  return impl_->geo.current_wall_links(params_);
}

void Fluid::wall_link_populations(LinkExchange& out) {
  const std::vector<BoundaryLink>& links = wall_links();
  out.velocity.resize(links.size());
  out.f_out.resize(links.size());
  out.f_back.resize(links.size());
  impl_->visit([&](const auto& e) {
    for (std::size_t k = 0; k < links.size(); ++k) {
      const BoundaryLink& l = links[k];
      const Vec u = impl_->geo.link_velocity(l);
      const auto [f_out, f_back] = e.bounced_pair(l, u);
      out.velocity[k] = u;
      out.f_out[k] = double(f_out) + d2q9::w[l.direction];
      out.f_back[k] = double(f_back) + d2q9::w[l.direction];
    }
  });
}

void Fluid::set_link_exchange(LinkExchange* exchange) {
  impl_->link_exchange = exchange;
}

void Fluid::set_partial_saturation(PartialSaturation* partial) {
  impl_->partial = partial;
}

}  // namespace lbdem::lbm

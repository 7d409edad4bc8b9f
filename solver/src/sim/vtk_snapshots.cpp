// VTK snapshots of a Simulation (sim/vtk_snapshots.hpp).
#include "lbdem/sim/vtk_snapshots.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "lbdem/core/archive.hpp"
#include "lbdem/coupling/coupler.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/lattice/fluid.hpp"

namespace lbdem {
namespace fs = std::filesystem;

void VtkWriter::write(const Simulation& sim, const std::string& tag) {
  if (!enabled_) return;
  char name[64];
  std::snprintf(name, sizeof name, "%s%08lld", tag.c_str(), static_cast<long long>(sim.steps()));
  if (sim.has_fluid() && scene_.output.write_fluid) {
    const auto& f = *sim.fluid();
    const auto& u = *sim.derived().units;
    std::vector<double> rho, ux, uy;
    f.fields(rho, ux, uy);
    io::LatticeField density{"density_kg_m3", 1, {}}, pressure{"pressure_gauge_Pa", 1, {}},
        velocity{"velocity_m_s", 2, {}};
    density.values.resize(rho.size());
    pressure.values.resize(rho.size());
    velocity.values.resize(2 * rho.size());
    for (std::size_t i = 0; i < rho.size(); ++i) {
      // Nodes inside a body have no macroscopic state (their populations are not fluid): the
      // rest state (ρ0, zero gauge pressure and velocity), never NaN. The fluid nodes were
      // checked finite before this write.
      if (!std::isfinite(rho[i] + ux[i] + uy[i])) rho[i] = 1.0, ux[i] = uy[i] = 0.0;
      density.values[i] = float(u.density_to_si(rho[i]));
      pressure.values[i] = float(u.pressure_to_si((rho[i] - 1.0) / 3.0));  // eq. (8), gauge
      velocity.values[2 * i] = float(u.velocity_to_si(ux[i]));
      velocity.values[2 * i + 1] = float(u.velocity_to_si(uy[i]));
    }
    std::vector<io::LatticeField> fields{density, pressure, velocity};
    if (const auto* c = sim.coupler()) {
      // Where the bodies are: the owning body per node (-1: open fluid), so that ParaView
      // shows the discs whether their nodes are solid (bounce-back) or keep their interior
      // fluid (ladd_shell, whose fluid fields run through the discs); with psm the solid
      // fraction ε of the partially saturated nodes as well.
      io::LatticeField body{"body", 1, std::vector<float>(rho.size())};
      for (int y = 0; y < f.ny(); ++y)
        for (int x = 0; x < f.nx(); ++x)
          body.values[std::size_t(x) + std::size_t(f.nx()) * std::size_t(y)] = float(c->node_owner(x, y));
      fields.push_back(std::move(body));
      const auto& partial = c->partial_saturation();
      if (!partial.node.empty()) {
        io::LatticeField eps{"solid_fraction", 1, std::vector<float>(rho.size(), 0.0f)};
        for (std::size_t k = 0; k < partial.node.size(); ++k) eps.values[partial.node[k]] = float(partial.solid_fraction[k]);
        fields.push_back(std::move(eps));
      }
    }
    const std::string file = std::string("fluid_") + name + ".vti";
    io::write_vti(dir_ + "/" + file, f.nx(), f.ny(), u.dx(), fields);
    fluid_pvd_.add(sim.time(), file);
  }
  if (sim.has_dem() && scene_.output.write_particles) {
    const auto& d = *sim.dem();
    const auto& p = d.particles();
    std::vector<double> xy(2 * p.size());
    io::PointField radius{"radius_m", 1, p.radius}, vel{"velocity_m_s", 2, {}},
        omega{"angular_velocity", 1, p.omega}, force{"force_N", 2, {}}, breaks{"broken_bonds", 1, {}};
    vel.values.resize(2 * p.size());
    force.values.resize(2 * p.size());
    breaks.values.assign(p.size(), 0.0);
    const auto& bpp = d.breaks_per_particle();
    for (std::size_t i = 0; i < p.size(); ++i) {
      xy[2 * i] = p.x[i];
      xy[2 * i + 1] = p.y[i];
      vel.values[2 * i] = p.vx[i];
      vel.values[2 * i + 1] = p.vy[i];
      force.values[2 * i] = p.fx[i];
      force.values[2 * i + 1] = p.fy[i];
      if (i < bpp.size()) breaks.values[i] = bpp[i];
    }
    const std::string file = std::string("particles_") + name + ".vtp";
    std::vector<io::PointField> fields{radius, vel, omega, force, breaks};
    if (sim.coupled()) {
      // The hydrodynamic force and torque handed to the DEM (coupling/coupler.hpp).
      io::PointField hydro{"hydrodynamic_force_N", 2, {}},
          hydro_torque{"hydrodynamic_torque_N_m", 1, p.external_torque};
      hydro.values.resize(2 * p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        hydro.values[2 * i] = p.external_fx[i];
        hydro.values[2 * i + 1] = p.external_fy[i];
      }
      fields.push_back(std::move(hydro));
      fields.push_back(std::move(hydro_torque));
    }
    io::write_vtp_points(dir_ + "/" + file, xy, fields);
    particles_pvd_.add(sim.time(), file);
    if (scene_.bonds && scene_.output.write_bonds) {
      std::vector<std::pair<int, int>> lines;
      io::PointField bonded{"bonded", 1, {}}, normal_force{"normal_force_N", 1, {}};
      d.for_each_contact([&](const dem::ContactView& c) {
        lines.emplace_back(c.i, c.j);
        bonded.values.push_back(c.state->bonded ? 1.0 : 0.0);
        normal_force.values.push_back(c.normal_force);
      });
      const std::string bfile = std::string("bonds_") + name + ".vtp";
      io::write_vtp_lines(dir_ + "/" + bfile, xy, lines, {bonded, normal_force});
      bonds_pvd_.add(sim.time(), bfile);
    }
  }
}

namespace {
void save_entries(ArchiveWriter& w, const io::PvdIndex::Entries& entries) {
  w.value(std::uint64_t(entries.size()));
  for (const auto& [t, f] : entries) w.value(t), w.string(f);
}
io::PvdIndex::Entries load_entries(ArchiveReader& r) {
  io::PvdIndex::Entries entries;
  const auto n = r.value<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    const double t = r.value<double>();
    std::string f = r.string();
    if (f.find('/') != std::string::npos || f.empty() || f[0] == '.')
      throw CheckpointError("the checkpoint's snapshot list names a file outside the output folder");
    entries.emplace_back(t, std::move(f));
  }
  return entries;
}
}  // namespace

void VtkWriter::save(ArchiveWriter& w) const {
  save_entries(w, fluid_pvd_.entries());
  save_entries(w, particles_pvd_.entries());
  save_entries(w, bonds_pvd_.entries());
}

void VtkWriter::load(ArchiveReader& r) {
  auto fluid = load_entries(r), particles = load_entries(r), bonds = load_entries(r);
  std::set<std::string> listed;
  for (const auto* e : {&fluid, &particles, &bonds})
    for (const auto& entry : *e) listed.insert(entry.second);
  // Snapshots of a run killed after its checkpoint: the restart writes them again.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    const bool snapshot =
        (ext == ".vti" || ext == ".vtp") &&
        (name.rfind("fluid_", 0) == 0 || name.rfind("particles_", 0) == 0 || name.rfind("bonds_", 0) == 0);
    if (snapshot && !listed.count(name)) fs::remove(entry.path(), ec);
  }
  fluid_pvd_.restore(std::move(fluid));
  particles_pvd_.restore(std::move(particles));
  bonds_pvd_.restore(std::move(bonds));
}

}  // namespace lbdem

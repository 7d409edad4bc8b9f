// VTK snapshots of a Simulation (sim/vtk_snapshots.hpp).
#include "lbdem/sim/vtk_snapshots.hpp"

#include <algorithm>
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
    const int nx = f.nx();
    // Streamed a row at a time (io::LatticeRowField): the snapshot holds one row of the fields,
    // not the lattice's (at the paper's resolution the whole-field form took the peak memory
    // from 1.49x to 2.51x the populations, measured; findings.md session 14). Each field takes its
    // rows' macroscopic values afresh, three passes over the populations in all: output is rare,
    // and a kept copy would be the lattice-sized buffer this avoids.
    std::vector<double> rho(static_cast<std::size_t>(nx)), ux(rho), uy(rho);
    auto macros = [&](int y) {
      f.fields_row(y, rho.data(), ux.data(), uy.data());
      // Nodes inside a body have no macroscopic state (their populations are not fluid): the
      // rest state (ρ0, zero gauge pressure and velocity), never NaN. The fluid nodes were
      // checked finite before this write.
      for (int x = 0; x < nx; ++x)
        if (!std::isfinite(rho[x] + ux[x] + uy[x])) rho[x] = 1.0, ux[x] = uy[x] = 0.0;
    };
    std::vector<io::LatticeRowField> fields{
        {"density_kg_m3", 1,
         [&](int y, float* out) {
           macros(y);
           for (int x = 0; x < nx; ++x) out[x] = float(u.density_to_si(rho[x]));
         }},
        {"pressure_gauge_Pa", 1,
         [&](int y, float* out) {
           macros(y);
           for (int x = 0; x < nx; ++x) out[x] = float(u.pressure_to_si((rho[x] - 1.0) / 3.0));  // eq. (8), gauge
         }},
        {"velocity_m_s", 2, [&](int y, float* out) {
           macros(y);
           for (int x = 0; x < nx; ++x) {
             out[2 * x] = float(u.velocity_to_si(ux[x]));
             out[2 * x + 1] = float(u.velocity_to_si(uy[x]));
           }
         }}};
    std::vector<float> solid_fraction;
    if (const auto* c = sim.coupler()) {
      // Where the bodies are: the owning body per node (-1: open fluid), so that ParaView
      // shows the discs whether their nodes are solid (bounce-back) or keep their interior
      // fluid (ladd_shell, whose fluid fields run through the discs); with psm the solid
      // fraction ε of the partially saturated nodes as well.
      fields.push_back({"body", 1, [c, nx](int y, float* out) {
                          for (int x = 0; x < nx; ++x) out[x] = float(c->node_owner(x, y));
                        }});
      const auto& partial = c->partial_saturation();
      if (!partial.node.empty()) {
        solid_fraction.assign(std::size_t(nx) * std::size_t(f.ny()), 0.0f);
        for (std::size_t k = 0; k < partial.node.size(); ++k)
          solid_fraction[partial.node[k]] = float(partial.solid_fraction[k]);
        fields.push_back({"solid_fraction", 1, [&solid_fraction, nx](int y, float* out) {
                            std::copy_n(solid_fraction.begin() + std::ptrdiff_t(nx) * y, nx, out);
                          }});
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

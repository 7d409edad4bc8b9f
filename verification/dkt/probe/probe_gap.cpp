// Diagnostic (issue 9, verification 3): steps a DKT scene and, every step once t > T0, prints the
// fluid node of largest Mach number with its neighbourhood: distance to each disc's surface,
// solid neighbours and their owner, ρ, u, when it last became fluid, and the last map's events.
// Usage: probe_gap T0 scene.json [path=value ...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"

int main(int argc, char** argv) {
  const double t0 = std::stod(argv[1]);
  std::vector<std::string> sets;
  for (int i = 3; i < argc; ++i) sets.push_back(argv[i]);
  const auto scene = lbdem::load_scene_file(argv[2], sets);
  lbdem::Simulation sim(scene);
  auto& f = *sim.fluid();
  const int nx = f.nx(), ny = f.ny();
  std::vector<long> became_fluid(std::size_t(nx) * ny, -1);
  std::vector<char> solid(std::size_t(nx) * ny, 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) solid[std::size_t(x + nx * y)] = f.is_solid(x, y);
  std::vector<double> rho, ux, uy;
  const double cs = 1.0 / std::sqrt(3.0);
  try {
    while (!sim.finished()) {
      sim.step();
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const char s = f.is_solid(x, y);
          auto& o = solid[std::size_t(x + nx * y)];
          if (o && !s) became_fluid[std::size_t(x + nx * y)] = sim.steps();
          o = s;
        }
      if (sim.time() < t0) continue;
      const auto& B = sim.coupler()->bodies();
      f.fields(rho, ux, uy);
      double best = 0;
      int bx = 0, by = 0;
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const std::size_t n = std::size_t(x + nx * y);
          if (solid[n]) continue;
          const double m = std::hypot(ux[n], uy[n]) / cs;
          if (m > best) best = m, bx = x, by = y;
        }
      const auto &a = B[0], &b = B[1];
      const double gap = std::hypot(a.cx - b.cx, a.cy - b.cy) - a.radius - b.radius;
      const std::size_t n = std::size_t(bx + nx * by);
      std::string nb;
      int solid_n = 0;
      for (int i = 1; i < 9; ++i) {
        const int xx = bx + lbdem::lbm::d2q9::ex[i], yy = by + lbdem::lbm::d2q9::ey[i];
        char c = '.';
        if (solid[std::size_t(xx + nx * yy)]) {
          ++solid_n;
          c = B.distance_outside(0, xx, yy) <= 0 ? 'A' : (B.distance_outside(1, xx, yy) <= 0 ? 'B' : 'W');
        }
        nb += c;
      }
      const auto* c = sim.coupler();
      if (const char* w = std::getenv("WATCH")) {  // x0,x1,y0,y1,from_step: a map of the window
        int x0, x1, y0, y1;
        long from;
        if (std::sscanf(w, "%d,%d,%d,%d,%ld", &x0, &x1, &y0, &y1, &from) == 5 && sim.steps() >= from) {
          std::printf("step %ld window rows y=%d..%d (top first), x=%d..%d: owner rho ux uy age\n",
                      (long)sim.steps(), y1, y0, x0, x1);
          for (int y = y1; y >= y0; --y) {
            std::printf("y=%3d ", y);
            for (int x = x0; x <= x1; ++x) {
              const std::size_t m = std::size_t(x + nx * y);
              if (solid[m])
                std::printf(" [%c                      ]", B.distance_outside(0, x, y) <= 0 ? 'A' : 'B');
              else
                std::printf(" %.3f %+.3f %+.3f %3ld", rho[m], ux[m], uy[m],
                            std::min(999L, long(sim.steps()) - became_fluid[m]));
            }
            std::printf("\n");
          }
        }
      }
      auto count = [&](int body) {
        int k = 0;
        for (int y = 0; y < ny; ++y)
          for (int x = 0; x < nx; ++x)
            if (solid[std::size_t(x + nx * y)] && B.distance_outside(body, x, y) <= 0 &&
                (body == 0 || B.distance_outside(0, x, y) > 0))
              ++k;
        return k;
      };
      std::printf(
          "%ld t=%.5f gap=%.3f va=(%.4f,%.4f) vb=(%.4f,%.4f) Ma=%.4f at (%d,%d) dA=%.2f dB=%.2f rho=%.4f "
          "u=(%.4f,%.4f) nb=%s(%d) fluid_since=%ld cov=%ld unc=%ld far=%ld | linkA=(%.3f,%.3f) "
          "impA=(%.3f,%.3f) linkB=(%.3f,%.3f) impB=(%.3f,%.3f) nA=%d nB=%d lackA=(%.3f,%.3f) "
          "lackB=(%.3f,%.3f)\n",
          (long)sim.steps(), sim.time(), gap, a.ux, a.uy, b.ux, b.uy, best, bx, by,
          B.distance_outside(0, bx, by), B.distance_outside(1, bx, by), rho[n], ux[n], uy[n], nb.c_str(),
          solid_n, became_fluid[n], (long)c->covered_last_map(), (long)c->uncovered_last_map(),
          (long)c->uncovered_far_last_map(), c->link_loads()[0].fx, c->link_loads()[0].fy,
          c->impulse_loads()[0].fx, c->impulse_loads()[0].fy, c->link_loads()[1].fx, c->link_loads()[1].fy,
          c->impulse_loads()[1].fx, c->impulse_loads()[1].fy, count(0), count(1), c->lacking_link_load(0).fx,
          c->lacking_link_load(0).fy, c->lacking_link_load(1).fx, c->lacking_link_load(1).fy);
    }
  } catch (const lbdem::NumericalError& e) {
    std::printf("FAILED: %s\n", e.what());
  }
}

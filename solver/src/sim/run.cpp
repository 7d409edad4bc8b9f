// `lbdem run`: the time loop with outputs. Data go to files in the output folder; progress goes
// to stderr only when it is a terminal. With --checkpoint-interval, on SIGINT/SIGTERM and at the
// end of a run with checkpoints, the whole state goes to DIR/checkpoint.bin (io/checkpoint.hpp);
// --restart DIR continues from it: monitors.csv is cut back to the rows it had at the
// checkpoint and continued, the PVD lists are restored and the snapshots they do not list
// removed, summary.json is written anew at the end (with "restarted_from_step").
#include "lbdem/sim/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "lbdem/core/archive.hpp"
#include "lbdem/core/error.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/io/checkpoint.hpp"
#include "lbdem/io/output.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/sim/interrupt.hpp"
#include "lbdem/sim/simulation.hpp"
#include "lbdem/sim/vtk_snapshots.hpp"
#include "run_summary.hpp"

namespace lbdem {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s / 3600), int(std::fmod(s, 3600) / 60));
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(std::fmod(s, 60)));
  else
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  return buf;
}

/// What the loop keeps between steps besides the Simulation and the VTK lists; in a checkpoint
/// after the Simulation's own state.
struct RunBook {
  double next_monitor = 0, next_vtk = INFINITY;
  std::vector<std::uint8_t> undefined;  // monitor columns non-finite at step 0 (empty cells)
  MonitorRow last_good;                 // the last row that was checked and written
  std::int64_t last_good_step = 0;
  std::uintmax_t monitor_bytes = 0;  // monitors.csv up to its last whole row

  void save(ArchiveWriter& w) const {
    w.value(next_monitor), w.value(next_vtk), w.vector(undefined), w.value(last_good_step);
    w.value(monitor_bytes), w.vector(last_good.values), w.value(std::uint64_t(last_good.names.size()));
    for (const auto& n : last_good.names) w.string(n);
  }
  void load(ArchiveReader& r, const MonitorRow& first) {
    r.value(next_monitor), r.value(next_vtk),
        r.vector_of_size(undefined, first.names.size(), "monitor columns");
    r.value(last_good_step), r.value(monitor_bytes),
        r.vector_of_size(last_good.values, first.names.size(), "row");
    last_good.names.resize(
        std::size_t(r.value<std::uint64_t>() == first.names.size() ? first.names.size() : 0));
    for (auto& n : last_good.names) n = r.string();
    if (last_good.names != first.names)
      throw CheckpointError("the checkpoint's monitor columns are not the scene's");
  }
};

/// Runs `fn` and adds its wall time to `acc`.
template <class Fn>
void timed(double& acc, Fn&& fn) {
  const auto t0 = Clock::now();
  fn();
  acc += std::chrono::duration<double>(Clock::now() - t0).count();
}

/// What is checked before anything is written (SPEC.md §6: no non-finite or out-of-bound value
/// reaches an output file): the whole lattice (finite, positive density; Mach within twice the
/// scene's limit, as Simulation::health_phase) and every value of the monitor row about to be
/// written but those `undefined` in this scene (non-finite at step 0, e.g. a box stress with no
/// box: written as empty cells). The particles are checked every step (check_every_step, and the
/// DEM's own flags).
void check_before_write(const Simulation& sim, const Scene& scene, const MonitorRow& row,
                        const std::vector<std::uint8_t>& undefined) {
  // The row's own fluid pass (Simulation::monitor_row) flags the state; the full check then
  // names the node and throws.
  if (sim.has_fluid() && row.fluid_flagged) sim.fluid()->check_health(sim.steps(), sim.mach_bound());
  for (std::size_t i = 0; i < row.values.size(); ++i)
    if (!undefined[i] && !std::isfinite(row.values[i])) {
      std::ostringstream q;
      q << row.names[i] << " = " << row.values[i];
      throw NumericalError(sim.steps(), "monitors", q.str());
    }
}

/// Every step, cheap (O(particles), no lattice pass): the time advances (a δt that underflows to
/// 0 would run forever at t = 0), every particle state is finite, and no disc centre has left
/// the box [0, Lx] × [0, Ly]. On a periodic DEM axis the DEM wraps every centre into [0, L)
/// after each drift (dem/periodic_box.hpp), so the test holds there too; on a closed axis a disc
/// outside has gone through a wall or was thrown out, and must not vanish silently (the fluid
/// would stop seeing it and its force would read 0).
void check_every_step(const Simulation& sim, const Scene& scene, double previous_time) {
  if (!(sim.time() > previous_time) || !std::isfinite(sim.time())) {
    std::ostringstream q;
    q << "time = " << sim.time() << " s does not advance (dt = " << sim.dt() << " s)";
    throw NumericalError(sim.steps(), "the time step", q.str());
  }
  if (!sim.has_dem()) return;
  const auto& p = sim.dem()->particles();
  const double lx = scene.domain.size[0], ly = scene.domain.size[1];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool finite = std::isfinite(p.vx[i] + p.vy[i] + p.omega[i]);
    if (finite && p.x[i] >= 0.0 && p.x[i] <= lx && p.y[i] >= 0.0 && p.y[i] <= ly) continue;
    std::ostringstream place, q;
    place << "particle " << i;
    q.precision(6);
    if (!finite)
      q << "non-finite state: v = (" << p.vx[i] << ", " << p.vy[i] << ") m/s, omega = " << p.omega[i]
        << " rad/s";
    else
      q << "centre (" << p.x[i] << ", " << p.y[i] << ") m outside the domain [0, " << lx << "] x [0, " << ly
        << "] m";
    throw NumericalError(sim.steps(), place.str(), q.str());
  }
}

/// Refuses an output folder that holds anything, unless `overwrite` (then emptied first): the
/// VTK series of two runs must never mix.
void prepare_output_dir(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw io::IoError("the output folder " + dir + " is a file");
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!overwrite)
      throw io::IoError("the output folder " + dir +
                        " exists and is not empty (pass --overwrite to empty it)");
    for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path(), ec);
    if (ec) throw io::IoError("cannot empty the output folder " + dir + ": " + ec.message());
  }
  fs::create_directories(dir, ec);
  if (ec) throw io::IoError("cannot create the output folder " + dir + ": " + ec.message());
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const bool restart = !options.restart_dir.empty();
  const std::string dir = restart                      ? options.restart_dir
                          : options.output_dir.empty() ? "out/" + scene.name
                                                       : options.output_dir;
  Simulation sim(scene);  // validates and refuses unstable scenes before anything is written
  // Per-step mass figures have a meaning only in per-step rows (monitors every step).
  sim.keep_mass_ledger(scene.output.monitor_interval <= 0);
  RunEnd end;  // output_s: wall time of every write below but the summary's own
  const auto output_t0 = Clock::now();
  auto first = sim.monitor_row();
  RunBook book;
  io::CsvSeries monitors;
  VtkWriter vtk(dir, scene, !options.no_vtk);
  // The steps of the last row and snapshot this process wrote: the final write skips what the
  // last step already wrote (a run whose last step was due a row or a snapshot would otherwise
  // list the final state twice in monitors.csv and the PVD files).
  std::int64_t row_step = -1, vtk_step = -1;
  if (restart) {
    // Everything is read and checked before a file of the folder changes (exit 2 otherwise).
    const io::Checkpoint c = io::read_checkpoint(dir + "/" + io::kCheckpointFile);
    io::check_compatible(c.header, scene);
    ArchiveReader r(c.payload.data(), c.payload.size());
    sim.load(r);
    book.load(r, first);
    vtk.load(r);
    if (!r.at_end()) throw CheckpointError("the checkpoint " + dir + "/checkpoint.bin has trailing data");
    monitors = io::CsvSeries(dir + "/monitors.csv", first.names, book.monitor_bytes);
    end.restarted_from_step = end.checkpoint_step = sim.steps();
    end.dem_steps_at_start = sim.has_dem() ? sim.dem()->step_count() : 0;
    io::write_json_atomically(dir + "/scene.resolved.json",
                              resolved_scene_json(scene));  // its stop may differ
  } else {
    prepare_output_dir(dir, options.overwrite);
    io::write_json_atomically(dir + "/scene.resolved.json", resolved_scene_json(scene));
    book.undefined.resize(first.values.size());
    for (std::size_t i = 0; i < first.values.size(); ++i) book.undefined[i] = !std::isfinite(first.values[i]);
    try {  // the lattice at step 0 (a δt underflowing to 0 gives NaN there)
      if (sim.has_fluid()) sim.fluid()->check_health(0, sim.mach_bound());
    } catch (const NumericalError& e) {
      io::write_json_atomically(
          dir + "/summary.json",
          {{"scene", scene.name}, {"status", "numerical_failure"}, {"failure", e.what()}, {"steps", 0}});
      std::cerr << "lbdem: " << e.what() << " (nothing but the resolved scene was written)\n";
      return kExitNumerical;
    }
    monitors = io::CsvSeries(dir + "/monitors.csv", first.names);
    monitors.row(first.values);
    sim.row_written();
    vtk.write(sim, "");
    row_step = vtk_step = 0;
    book.last_good = first;
    book.next_monitor = scene.output.monitor_interval;
    book.next_vtk = scene.output.vtk_interval > 0 ? scene.output.vtk_interval : INFINITY;
  }
  end.output_s += std::chrono::duration<double>(Clock::now() - output_t0).count();
  install_interrupt_handlers();

  const bool progress = !options.no_progress && ::isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_progress = t0;
  const double interval = options.checkpoint_interval;
  // The first multiple of the interval after the current time (a restart continues the grid).
  double next_checkpoint =
      interval > 0 ? interval * (std::floor(sim.time() / interval + 1e-9) + 1.0) : INFINITY;
  const std::int64_t expected = sim.expected_steps();
  int code = kExitOk;
  // The row written (or, when only VTK is due, checked) this step; every write follows a check.
  auto checked_write = [&](bool row_due, bool vtk_due) {
    MonitorRow row = sim.monitor_row();
    check_before_write(sim, scene, row, book.undefined);
    if (row_due) monitors.row(row.values), row_step = sim.steps(), sim.row_written();
    if (vtk_due) vtk.write(sim, ""), vtk_step = sim.steps();
    book.last_good = std::move(row);
    book.last_good_step = sim.steps();
  };
  auto checkpoint = [&] {
    ArchiveWriter w;
    sim.save(w);
    book.monitor_bytes = monitors.whole_bytes();
    book.save(w);
    vtk.save(w);
    io::write_checkpoint(dir + "/" + io::kCheckpointFile,
                         io::checkpoint_header(scene, sim.steps(), sim.time()), w.data());
    end.checkpoint_step = sim.steps();
  };
  int signal = 0;
  try {
    while (!sim.finished()) {
      const double previous_time = sim.time();
      sim.step();
      timed(end.checks_s, [&] { check_every_step(sim, scene, previous_time); });
      const double eps = 0.5 * sim.dt();
      const bool row_due = sim.time() >= book.next_monitor - eps;
      const bool vtk_due = sim.time() >= book.next_vtk - eps;
      if (row_due || vtk_due) timed(end.output_s, [&] { checked_write(row_due, vtk_due); });
      if (row_due) {
        book.next_monitor += scene.output.monitor_interval;
        if (scene.output.monitor_interval <= 0) book.next_monitor = sim.time();
      }
      if (vtk_due) book.next_vtk += scene.output.vtk_interval;
      if (sim.time() >= next_checkpoint - eps) {
        timed(end.output_s, checkpoint);
        next_checkpoint += interval;
      }
      if ((signal = interrupt_signal()) != 0) break;  // the step is whole: checkpoint below
      if (progress) {
        auto now = Clock::now();
        if (std::chrono::duration<double>(now - last_progress).count() >= scene.output.progress_interval) {
          last_progress = now;
          const double wall = std::chrono::duration<double>(now - t0).count();
          const double done = double(sim.steps() - std::max<std::int64_t>(end.restarted_from_step, 0));
          const double mlups = sim.fluid_node_updates() / wall / 1e6;  // fluid steps that ran
          std::string eta =
              expected > 0 ? format_duration(wall * double(expected - sim.steps()) / done) : std::string("?");
          const std::string rate =
              sim.has_fluid() ? "  " + std::to_string(int(mlups)) + " MLUPS" : std::string();
          const std::string stage = scene.loading.empty() ? std::string() : "  stage " + sim.stage_name();
          std::fprintf(stderr, "\rstep %lld  t = %.6g s%s%s  ETA %s   ", static_cast<long long>(sim.steps()),
                       sim.time(), rate.c_str(), stage.c_str(), eta.c_str());
          std::fflush(stderr);
        }
      }
    }
    if (signal != 0) {
      // Interrupted: the state after the last whole step, no extra row or snapshot (a restart
      // continues the series as the uninterrupted run writes it).
      timed(end.output_s, checkpoint);
      end.status = "interrupted";
      end.signal = signal_name(signal);
      code = 128 + signal;
    } else {
      // The end state of a run with checkpoints, before the final write below: a restart with a
      // later stop continues as if this run had not stopped.
      if (interval > 0) timed(end.output_s, checkpoint);
      // The final state, checked like every other write.
      const bool row_due = row_step != sim.steps(), vtk_due = vtk_step != sim.steps();
      if (row_due || vtk_due) timed(end.output_s, [&] { checked_write(row_due, vtk_due); });
    }
  } catch (const NumericalError& e) {
    end.status = "numerical_failure";
    end.failure = e.what();
    code = kExitNumerical;
  } catch (const io::IoError& e) {
    end.status = "io_failure";
    end.failure = e.what();
    code = kExitFailure;
  }
  if (progress) std::fprintf(stderr, "\n");
  end.wall_time_s = std::chrono::duration<double>(Clock::now() - output_t0).count();
  // On a failure nothing of the failed state is written: the outputs end with the last state
  // that passed check_before_write (step last_good_step), each file whole.
  end.failed = code == kExitNumerical || code == kExitFailure;
  end.last_good_step = book.last_good_step;
  try {
    io::write_json_atomically(dir + "/summary.json", summary_json(sim, scene, book.last_good, end));
  } catch (const io::IoError& e) {
    if (code == kExitOk) end.failure = e.what();
    std::cerr << "lbdem: I/O failure: " << e.what() << "\n";
    code = code == kExitOk ? kExitFailure : code;
  }
  if (code == kExitNumerical)
    std::cerr << "lbdem: " << end.failure << " (last good state: step " << book.last_good_step << " in "
              << dir << ")\n";
  else if (code == kExitFailure && end.status == "io_failure")
    std::cerr << "lbdem: I/O failure: " << end.failure << "\n";
  else if (signal != 0)
    std::cerr << "lbdem: " << end.signal << ": stopped after step " << sim.steps() << ", checkpoint in "
              << dir << "/" << io::kCheckpointFile << " (continue with --restart " << dir << ")\n";
  return code;
}

}  // namespace lbdem

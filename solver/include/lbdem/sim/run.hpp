#pragma once
// `lbdem run`: builds the Simulation for a scene, steps it to its stop condition, and writes the
// outputs (resolved scene, monitors CSV, summary JSON, VTK) into the output folder.
#include <string>

#include "lbdem/scene/scene.hpp"

namespace lbdem {

struct RunOptions {
  std::string output_dir;  // default out/<scene name>
  int threads = 0;         // 0 = OpenMP default
  bool no_progress = false;
  bool no_vtk = false;
};

/// Runs the scene; returns the exit code. Throws SceneError / NumericalError (after writing the
/// last good state) for the CLI to map onto exit codes 2 / 3.
int run_scene(const Scene& scene, const RunOptions& options);

}  // namespace lbdem

#include "lbdem/sim/run.hpp"

#include "lbdem/core/error.hpp"

namespace lbdem {

int run_scene(const Scene& scene, const RunOptions& options) {
  (void)options;
  throw SceneError("/", "lbdem run is not available yet for scene \"" + scene.name + "\"");
}

}  // namespace lbdem

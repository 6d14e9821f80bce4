// The runner of each scene kind (runners.hpp): what `silo run` does with one scene, in the
// `silo` process itself or in a rank of an MPI farm (ensemble.cpp).
#include "design.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"

namespace silo::cli {

int run_scene_of_its_kind(const Scene& scene, const RunContext& ctx) {
  if (scene.kind() == "analytic") return run_analytic_scene(scene, ctx);
  if (scene.kind() == "dem") return run_dem_scene(scene, ctx);
  if (scene.kind() == "fem") return run_fem_scene(scene, ctx);
  if (scene.kind() == "calibration") return run_calibration_scene(scene, ctx);
  if (scene.kind() == "pipeline") {
    if (ctx.check_only) return 0;
    throw InputError(scene.origin() + ": a pipeline runs with `silo pipeline FILE`, not `silo run`");
  }
  if (scene.kind() == "design") {
    if (!ctx.check_only) throw InputError(scene.origin() + ": a design runs with `silo design FILE`, not `silo run`");
    check_design_scene(scene);
    return 0;
  }
  throw InputError(scene.origin() + ": no runner for scene kind '" + scene.kind() + "'");
}

}  // namespace silo::cli

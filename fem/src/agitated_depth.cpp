#include "silo/fem/agitated_depth.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "silo/core/error.hpp"
#include "silo/fem/fill_figures.hpp"
#include "silo/fem/mesh.hpp"

namespace silo::fem {

FillOptions fill_test_column_options(const FillOptions& silo, const FillTestColumn& test) {
  if (!(test.width > 0.0) || !(test.height > 0.0))
    throw InputError(
        fmt::format("fill test column: width {} m and height {} m (allowed: > 0)", test.width, test.height));
  FillOptions c = silo;
  const double layer = silo_top(silo.mesh, 0.0) / silo.layers;
  const int rows_per_layer = std::max(1, silo.mesh.ny / silo.layers);
  c.method = FillMethod::kLayers;
  c.layers = std::max(2, static_cast<int>(std::lround(test.height / layer)));
  c.mesh.ny = c.layers * rows_per_layer;
  c.mesh.nx = std::max(4, static_cast<int>(std::lround(silo.mesh.nx * test.width / silo.mesh.width)));
  if (!c.mesh.half && c.mesh.nx % 2 != 0) ++c.mesh.nx;
  c.mesh.width = test.width;
  c.mesh.section = Section::kPlaneStrain;  // the lab's fill test is a plane column of discs
  c.mesh.mean_fill_height = test.height;
  c.mesh.hopper = false;
  c.mesh.outlet_offset = 0.0;  // a closed column: it has no outlet
  c.mesh.repose = 0.0;
  c.mesh.outlet_column = false;
  c.wall_agitated_depth = 0.0;
  c.agitated_depth_from_fill_test.reset();
  return c;
}

AgitatedDepthFit identify_agitated_depth(const FillOptions& silo, const FillTestColumn& test, double tolerance,
                                         std::ostream* log) {
  FillOptions column = fill_test_column_options(silo, test);
  AgitatedDepthFit fit;
  auto friction_at = [&](double depth) {
    column.wall_agitated_depth = depth;
    const FillResult r = run_fill(column, nullptr);
    if (!r.converged)
      throw RunError(
          fmt::format("the FEM of the fill test's column ({} x {} m) at agitated depth {:.3g} m did not "
                      "converge: {}",
                      test.width, test.height, depth, r.message));
    const double f = fill_wall_figures(r, column.mesh).wall_friction_mobilised.value_or(0.0);
    fit.trial_depths.push_back(depth);
    fit.trial_frictions.push_back(f);
    if (log) *log << fmt::format("  agitated depth {:.3f} m: the column develops wall friction {:.4f}\n", depth, f);
    return f;
  };
  if (log)
    *log << fmt::format(
        "fem: agitated depth from the fill test ({:.3g} m wide, {:.3g} m high, wall friction {:.4f}), "
        "{} layers of the FEM column\n",
        test.width, test.height, test.wall_friction, column.layers);
  // f decreases with depth: f(0) fully frictional, f(H) = 0 (no wall holds friction).
  double a = 0.0, fa = friction_at(a) - test.wall_friction;
  if (fa <= 0.0) {
    fit.depth = 0.0;
    fit.friction = fa + test.wall_friction;
    fit.within = fa > -tolerance;
    return fit;
  }
  double b = test.height, fb = -test.wall_friction;  // f(H) = 0: every wall node is within H of the surface
  if (fb >= 0.0) {
    fit.depth = b;
    fit.friction = 0.0;
    fit.within = fb < tolerance;
    return fit;
  }
  // A wall node's friction switches on when a layer is added, so the friction is a staircase in
  // the depth with one step per layer: a bracket narrower than half a layer cannot improve.
  const double depth_tol = 0.5 * test.height / column.layers;
  int side = 0;
  double c = a, fc = fa;
  for (int it = 0; it < 30 && b - a > depth_tol; ++it) {
    c = (a * fb - b * fa) / (fb - fa);
    fc = friction_at(c) - test.wall_friction;
    if (std::abs(fc) <= tolerance) break;
    if (fc > 0.0) {  // root above c
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
  }
  // The trial nearest the target (the last one need not be, on a staircase).
  std::size_t best = 0;
  for (std::size_t k = 1; k < fit.trial_depths.size(); ++k)
    if (std::abs(fit.trial_frictions[k] - test.wall_friction) <
        std::abs(fit.trial_frictions[best] - test.wall_friction))
      best = k;
  fit.depth = fit.trial_depths[best];
  fit.friction = fit.trial_frictions[best];
  return fit;
}

}  // namespace silo::fem

#pragma once
/// Decoupled inverse calibration: the targets split into blocks, each searched over its own
/// micro parameters with a forward model that runs only the tests its targets need (block
/// Gauss-Seidel). For the DEM virtual lab: (friction, rolling_resistance) -> (phi_i, phi_r) on
/// biaxial + heap, then wall_friction -> phi_w on the wall shear alone; the first block does
/// not depend on wall_friction at all (VirtualLab::parameters_used), so one sweep is exact.
///
/// Each block is a calibrate_nlopt run (Latin hypercube + local NLopt search, its stopping
/// rules, inverse_calibration.hpp) from a shared budget of new forward runs, with the other
/// parameters held at their current values (a parameter not searched yet: its `initial`, or
/// the midpoint of its range). After a sweep every block's targets are evaluated at the final
/// point (cache hits when the later blocks' parameters do not enter the earlier blocks'
/// models); if a target reached by its block's search is lost there, the sweep is repeated
/// (without global stage, from the current point), up to max_sweeps.
#include <string>
#include <vector>

#include "silo/calibration/inverse_calibration.hpp"

namespace silo::calibration {

struct SearchBlock {
  std::vector<std::string> parameters;  ///< names among the options' parameters, searched here
  std::vector<std::string> targets;     ///< outputs among the options' targets, reached here
  ForwardModel* model = nullptr;        ///< measures the targets; the options' parameter names
};

/// Throws InputError for a block naming an unknown parameter or target, a target in no block
/// or in two, a free parameter in two blocks, a block without free parameter or target, or a
/// null model. The report's history holds every block's points (stage "block k global/local").
CalibrationReport calibrate_decoupled(const std::vector<SearchBlock>& blocks, EvaluationCache& cache,
                                      const InverseCalibrationOptions& options, int max_sweeps = 2);

}  // namespace silo::calibration

#pragma once
/// The interface between the inverse calibration and whatever predicts macroscopic values from
/// micro (particle) parameters: macro = f(micro, seed). The DEM virtual lab implements it (one
/// call runs the virtual tests of one specimen); synthetic models implement it for the tests.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace silo::calibration {

/// A micro parameter searched within bounds. lower == upper fixes it.
struct MicroParameter {
  std::string name;    ///< e.g. "friction", "rolling_resistance", "wall_friction", "stiffness"
  double lower = 0.0;  ///< bound, in the parameter's unit
  double upper = 1.0;  ///< bound, >= lower
  /// Start of the local search when there is no global stage (global_points = 0); NaN: the
  /// midpoint. With a global stage the local search starts at its best point.
  double initial = std::numeric_limits<double>::quiet_NaN();
  bool log_scale = false;  ///< search in log space (stiffness spans decades); needs lower > 0
  std::string unit;        ///< "" dimensionless, "N/m/m", ...
};

/// A macroscopic value to reach.
struct MacroTarget {
  std::string output;      ///< name among ForwardModel::output_names(), e.g. "phi_i"
  double value = 0.0;      ///< target, in the output's unit (Table 1: phi_i = 35 deg)
  double scale = 1.0;      ///< residual = (predicted - value) / scale; e.g. 1 deg, 0.02 for K
  double tolerance = 0.0;  ///< reached when |predicted - value| + se_multiple se <= tolerance (Table 1: 1 deg, 0.02)
  /// Multiple of the standard error of the seed mean added to the miss before it is compared
  /// with the tolerance (target_verdict.hpp); typical 2, 0 = the plain |mean - value| rule.
  /// With student_t it is the normal-equivalent level: the multiple applied is the Student t
  /// quantile of the same one-sided probability Phi(se_multiple) at seeds - 1 degrees of freedom.
  double se_multiple = 2.0;
  /// The standard error is estimated from the same seeds, so its interval is Student's t, not the
  /// normal one (Student 1908): at 7 seeds z = 2 becomes 2.52. Scenes set it (targets.interval,
  /// default "student_t"); false keeps the plain z multiple.
  bool student_t = false;
};

class ForwardModel {
 public:
  virtual ~ForwardModel() = default;
  /// Everything that changes the outputs besides the parameters and the seed (model name,
  /// version, specimen size, contact law, ...): part of the cache key.
  virtual std::string identity() const = 0;
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual std::vector<std::string> output_names() const = 0;
  /// One run: the outputs, in the order of output_names(), for `micro` (in the order of
  /// parameter_names()) and one random seed. Throws RunError if the run fails.
  virtual std::vector<double> evaluate(const std::vector<double>& micro, std::uint64_t seed) = 0;
  /// Runs one point for several seeds, outputs per seed in the order of `seeds`. A model may run
  /// them concurrently (the DEM virtual lab does); the results must equal evaluate() per seed.
  virtual std::vector<std::vector<double>> evaluate_seeds(const std::vector<double>& micro,
                                                          const std::vector<std::uint64_t>& seeds) {
    std::vector<std::vector<double>> out;
    out.reserve(seeds.size());
    for (auto s : seeds) out.push_back(evaluate(micro, s));
    return out;
  }
  /// The parameters as the evaluation cache keys them. A model whose outputs do not depend on
  /// some parameters returns them replaced by 0, so that points differing only there share one
  /// cache entry (the decoupled search relies on it). Default: all parameters matter.
  virtual std::vector<double> cache_parameters(const std::vector<double>& micro) const { return micro; }
};

}  // namespace silo::calibration

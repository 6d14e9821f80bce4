#pragma once
/// Cheap forward models with known answers, to test the calibration pipeline before any DEM run
/// (calibration is tested on a known answer first: docs/calibration.md). Not physics.
#include <cstdint>
#include <string>
#include <vector>

#include "silo/calibration/forward_model.hpp"

namespace silo::calibration {

/// Seeded standard normal draw, a pure function of (parameters, seed, stream): the same inputs
/// give the same number on every platform (SplitMix64 hashing, Box-Muller).
double synthetic_normal(const std::vector<double>& parameters, std::uint64_t seed, std::uint64_t stream);

/// outputs = A x + b (+ noise_sd[i] * N(0, 1) per run): the identity problem.
class LinearSyntheticModel : public ForwardModel {
 public:
  /// `a` is outputs x parameters, row-major. Throws InputError for inconsistent sizes.
  LinearSyntheticModel(std::vector<std::string> parameter_names, std::vector<std::string> output_names,
                       std::vector<double> a, std::vector<double> b, std::vector<double> noise_sd = {});
  std::string identity() const override;
  std::vector<std::string> parameter_names() const override { return parameters_; }
  std::vector<std::string> output_names() const override { return outputs_; }
  std::vector<double> evaluate(const std::vector<double>& micro, std::uint64_t seed) override;
  int calls() const { return calls_; }  ///< evaluate() calls so far (cache tests count them)

 private:
  std::vector<std::string> parameters_, outputs_;
  std::vector<double> a_, b_, noise_sd_;
  int calls_ = 0;
};

/// A smooth made-up surrogate shaped like the trends of 2D disc DEM (docs/models.md, [M]):
/// parameters in the DEM virtual lab's order (friction mu, wall_friction mu_w,
/// rolling_resistance mu_r, stiffness: ignored, fix it), outputs
///   sin(phi_i) = s0 + (s_sat(mu_r) - s0) (1 - exp(-mu/0.2)),  s0 = sin 6 deg,
///   s_sat(mu_r) = sin 24 deg + (sin 42 deg - sin 24 deg)(1 - exp(-mu_r/0.08)),
///   phi_w = atan(0.9 mu_w) (deg),  k0 = 1.05 (1 - sin(phi_i)),  phi_r = phi_i - 2 deg,
/// each plus seeded normal noise (sd 0.5 deg, 0.3 deg, 0.01, 0.8 deg by default). Discs without
/// rolling resistance saturate near 24 deg, so phi_i = 35 deg is unreachable with mu_r = 0.
class DiscSurrogateModel : public ForwardModel {
 public:
  explicit DiscSurrogateModel(double noise_scale = 1.0);
  std::string identity() const override;
  std::vector<std::string> parameter_names() const override;
  std::vector<std::string> output_names() const override;
  std::vector<double> evaluate(const std::vector<double>& micro, std::uint64_t seed) override;
  /// The noise-free outputs.
  static std::vector<double> exact(const std::vector<double>& micro);
  int calls() const { return calls_; }

 private:
  double noise_scale_;
  int calls_ = 0;
};

}  // namespace silo::calibration

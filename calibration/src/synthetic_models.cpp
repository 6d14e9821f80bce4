// Synthetic forward models for tests and benchmarks. SplitMix64 is Steele, Lea & Flood (2014),
// "Fast splittable pseudorandom number generators", OOPSLA; Box-Muller is Box & Muller (1958),
// Ann. Math. Stat. 29:610-611.
#include "silo/calibration/synthetic_models.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "silo/core/units.hpp"

namespace silo::calibration {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

double synthetic_normal(const std::vector<double>& p, std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t h = splitmix64(seed ^ splitmix64(stream + 0x1234567ull));
  for (double v : p) h = splitmix64(h ^ std::bit_cast<std::uint64_t>(v));
  const std::uint64_t h2 = splitmix64(h);
  return box_muller(open_unit_interval(h), unit_interval(h2));
}

LinearSyntheticModel::LinearSyntheticModel(std::vector<std::string> parameter_names,
                                           std::vector<std::string> output_names, std::vector<double> a,
                                           std::vector<double> b, std::vector<double> noise_sd)
    : parameters_(std::move(parameter_names)),
      outputs_(std::move(output_names)),
      a_(std::move(a)),
      b_(std::move(b)),
      noise_sd_(std::move(noise_sd)) {
  if (a_.size() != parameters_.size() * outputs_.size() || b_.size() != outputs_.size() ||
      (!noise_sd_.empty() && noise_sd_.size() != outputs_.size()))
    throw InputError(fmt::format(
        "linear synthetic model: A has {} entries, b {}, noise_sd {} (allowed: {} x {}, {}, {} or 0)", a_.size(),
        b_.size(), noise_sd_.size(), outputs_.size(), parameters_.size(), outputs_.size(), outputs_.size()));
  if (noise_sd_.empty()) noise_sd_.assign(outputs_.size(), 0.0);
}

std::string LinearSyntheticModel::identity() const {
  std::string s = "linear-synthetic/1 A=";
  for (double v : a_) s += fmt::format("{},", v);
  s += " b=";
  for (double v : b_) s += fmt::format("{},", v);
  s += " sd=";
  for (double v : noise_sd_) s += fmt::format("{},", v);
  return s;
}

std::vector<double> LinearSyntheticModel::evaluate(const std::vector<double>& x, std::uint64_t seed) {
  ++calls_;
  const std::size_t d = parameters_.size();
  std::vector<double> y(outputs_.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    double s = b_[i];
    for (std::size_t j = 0; j < d; ++j) s += a_[i * d + j] * x[j];
    if (noise_sd_[i] > 0.0) s += noise_sd_[i] * synthetic_normal(x, seed, i);
    y[i] = s;
  }
  return y;
}

DiscSurrogateModel::DiscSurrogateModel(double noise_scale) : noise_scale_(noise_scale) {
  if (!(noise_scale >= 0.0))
    throw InputError(fmt::format("disc surrogate: noise_scale = {} (allowed: >= 0)", noise_scale));
}

std::string DiscSurrogateModel::identity() const { return fmt::format("disc-surrogate/1 noise={}", noise_scale_); }

std::vector<std::string> DiscSurrogateModel::parameter_names() const {
  return {"friction", "wall_friction", "rolling_resistance", "stiffness"};
}

std::vector<std::string> DiscSurrogateModel::output_names() const { return {"phi_i", "phi_w", "k0", "phi_r"}; }

std::vector<double> DiscSurrogateModel::exact(const std::vector<double>& x) {
  const double mu = x.at(0), mu_w = x.at(1), mu_r = x.at(2);
  const double s0 = std::sin(6.0 * kDeg);
  const double s_sat =
      std::sin(24.0 * kDeg) + (std::sin(42.0 * kDeg) - std::sin(24.0 * kDeg)) * (1.0 - std::exp(-mu_r / 0.08));
  const double s = s0 + (s_sat - s0) * (1.0 - std::exp(-mu / 0.2));
  const double phi = std::asin(s) / kDeg;
  return {phi, std::atan(0.9 * mu_w) / kDeg, 1.05 * (1.0 - s), phi - 2.0};
}

std::vector<double> DiscSurrogateModel::evaluate(const std::vector<double>& x, std::uint64_t seed) {
  ++calls_;
  auto y = exact(x);
  const double sd[] = {0.5, 0.3, 0.01, 0.8};
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += noise_scale_ * sd[i] * synthetic_normal(x, seed, i);
  return y;
}

}  // namespace silo::calibration

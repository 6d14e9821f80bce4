#include "silo/dem/size_distribution.hpp"

#include <string>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"

namespace silo::dem {

void validate(const SizeDistribution& d) {
  if (!(d.mean_diameter > 0.0))
    throw InputError("dem.particles.diameter = " + std::to_string(d.mean_diameter) + ": allowed > 0 m");
  if (d.cov < 0.0 || d.truncation < 0.0 || d.min_diameter() <= 0.0)
    throw InputError("dem.particles.cov = " + std::to_string(d.cov) +
                     " with truncation = " + std::to_string(d.truncation) +
                     " standard deviations gives a smallest diameter <= 0: allowed cov * truncation < 1");
}

std::vector<double> sample_diameters(const SizeDistribution& d, std::size_t count, std::uint64_t seed) {
  validate(d);
  std::vector<double> out;
  out.reserve(count);
  Random rng(seed);
  const double lo = d.min_diameter(), hi = d.max_diameter();
  while (out.size() < count) {
    if (d.cov == 0.0) {
      out.push_back(d.mean_diameter);
      continue;
    }
    const double v = d.mean_diameter * (1.0 + d.cov * rng.normal());
    if (v >= lo && v <= hi) out.push_back(v);
  }
  return out;
}

}  // namespace silo::dem

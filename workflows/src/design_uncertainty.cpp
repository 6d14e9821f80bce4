#include "design_uncertainty.hpp"

#include <cmath>

namespace silo::cli {

std::vector<std::string> varied_parameters(const std::vector<MaterialVariant>& variants) {
  std::vector<std::string> out;
  for (std::size_t i = 1; i + 1 < variants.size(); i += 2) out.push_back(variants[i].parameter);
  return out;
}

Spread spread_of(const std::vector<MaterialVariant>& variants, const std::vector<double>& v) {
  Spread s;
  double sum = 0.0;
  for (std::size_t i = 1; i + 1 < variants.size(); i += 2) {
    ParameterPart part;
    part.parameter = variants[i].parameter;
    part.minus = v[i];
    part.plus = v[i + 1];
    part.half_difference = 0.5 * (part.plus - part.minus);
    sum += part.half_difference * part.half_difference;
    s.parts.push_back(part);
  }
  if (s.parts.empty()) return s;
  s.se = std::sqrt(sum);
  for (auto& part : s.parts) part.share = sum > 0.0 ? part.half_difference * part.half_difference / sum : NAN;
  return s;
}

std::vector<double> profile_se(const std::vector<MaterialVariant>& variants,
                               const std::vector<const PressureProfile*>& profiles) {
  const std::size_t n = profiles.front()->p.size();
  std::vector<double> se(n, 0.0);
  if (variants.size() < 3) return std::vector<double>(n, NAN);
  for (std::size_t i = 1; i + 1 < variants.size(); i += 2) {
    const PressureProfile *lo = profiles[i], *hi = profiles[i + 1];
    if (!lo || !hi || lo->p.size() != n || hi->p.size() != n) return std::vector<double>(n, NAN);
    for (std::size_t j = 0; j < n; ++j) {
      const double h = 0.5 * (hi->p[j] - lo->p[j]);
      se[j] += h * h;
    }
  }
  for (auto& v : se) v = std::sqrt(v);
  return se;
}

}  // namespace silo::cli

#pragma once
/// The calibrated material's standard errors carried into a case's loads by one-at-a-time
/// central differences: each parameter at -1 se and +1 se, the others at their calibrated
/// values. Half the difference of a load between the two runs is that parameter's part of the
/// load's standard error (exact when the load is linear in the parameter over the +-1 se band);
/// the parts combine in quadrature, as for independent parameters, and a parameter's share is
/// its part squared over the sum of the squares (docs/design.md says what this assumes).
#include <string>
#include <vector>

#include "design_loads.hpp"
#include "design_plan.hpp"

namespace silo::cli {

/// One parameter's part in one quantity.
struct ParameterPart {
  std::string parameter;
  double minus = NAN, plus = NAN;  ///< the quantity at -1 se and +1 se
  double half_difference = NAN;    ///< (plus - minus) / 2
  double share = NAN;              ///< half_difference^2 / sum of them (NaN when the sum is 0)
};

/// The quantity's standard error from the parts, sqrt(sum of half_difference^2), and the parts.
struct Spread {
  double se = NAN;
  std::vector<ParameterPart> parts;
};

/// The parameters the variants vary, in order (variants [1 + 2k] and [2 + 2k] are parameter k
/// at -1 se and +1 se).
std::vector<std::string> varied_parameters(const std::vector<MaterialVariant>& variants);

/// The spread of a number given its value at each variant (index as DesignPlan::variants).
Spread spread_of(const std::vector<MaterialVariant>& variants, const std::vector<double>& value_per_variant);

/// Pointwise standard error of a profile: per point, sqrt(sum over parameters of ((p+ - p-)/2)^2).
/// The varied runs share the nominal run's points (one mesh per geometry); a varied profile of
/// another length (a run that failed) gives NaN everywhere.
std::vector<double> profile_se(const std::vector<MaterialVariant>& variants,
                               const std::vector<const PressureProfile*>& profile_per_variant);

}  // namespace silo::cli

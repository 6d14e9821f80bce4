#include "silo/core/consistency.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "silo/core/enum_names.hpp"
#include "silo/core/error.hpp"
#include "silo/core/student_t.hpp"

namespace silo {

ProfileSamples sorted_by_height(const ProfileSamples& c, const std::string& what) {
  if (c.z.size() != c.value.size())
    throw InputError(fmt::format("consistency: {} has {} heights and {} values", what, c.z.size(), c.value.size()));
  if (c.z.size() < 2) throw InputError(fmt::format("consistency: {} has fewer than 2 points", what));
  std::vector<std::size_t> order(c.z.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.z[a] < c.z[b]; });
  ProfileSamples s;
  for (std::size_t i : order) {
    s.z.push_back(c.z[i]);
    s.value.push_back(c.value[i]);
  }
  return s;
}

namespace {

double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v, double mean) {
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

std::string to_string(ConsistencyVerdict v) {
  static constexpr std::array<std::string_view, 3> kNames{"consistent", "inconsistent", "undecided"};
  return std::string(enum_name(kNames, v));
}

double interpolate(const ProfileSamples& c, double z) {
  const auto it = std::lower_bound(c.z.begin(), c.z.end(), z);
  if (it == c.z.begin()) return c.value.front();
  if (it == c.z.end()) return c.value.back();
  const auto j = static_cast<std::size_t>(it - c.z.begin());
  const double dz = c.z[j] - c.z[j - 1];
  const double t = dz > 0 ? (z - c.z[j - 1]) / dz : 0.0;
  return c.value[j - 1] + t * (c.value[j] - c.value[j - 1]);
}

double quantile_type7(std::vector<double> v, double q) {
  if (v.empty()) throw InputError("quantile of no values");
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

ConsistencyFigures compare_with_ensemble(const ProfileSamples& model_in, const std::vector<ProfileSamples>& members_in,
                                         double z_base, double surface, const ConsistencyOptions& o) {
  if (members_in.empty()) throw InputError("consistency: no ensemble members");
  if (!(surface > z_base))
    throw InputError(fmt::format("consistency: fill surface {} m is not above the wall's foot {} m", surface, z_base));
  const ProfileSamples model = sorted_by_height(model_in, "the model profile");
  std::vector<ProfileSamples> members;
  for (std::size_t i = 0; i < members_in.size(); ++i)
    members.push_back(sorted_by_height(members_in[i], fmt::format("member {}", i)));

  ConsistencyFigures f;
  f.members = static_cast<int>(members.size());
  const double want0 = z_base + o.z_low * (surface - z_base), want1 = z_base + o.z_high * (surface - z_base);
  f.z0 = std::max(want0, model.z.front());
  f.z1 = std::min(want1, model.z.back());
  for (const auto& m : members) {
    f.z0 = std::max(f.z0, m.z.front());
    f.z1 = std::min(f.z1, m.z.back());
  }
  const bool use_quantiles = f.members >= o.min_band_members;
  const double level = o.band_upper - o.band_lower;
  f.band_kind =
      use_quantiles
          ? fmt::format("{:g}-{:g}% quantiles over {} members", 100 * o.band_lower, 100 * o.band_upper, f.members)
          : fmt::format("{:g}% Student t interval of the mean of {} members", 100 * level, f.members);
  if (!(f.z1 - f.z0 >= 0.5 * (want1 - want0))) {
    f.reason = fmt::format("the curves share only z = {:.3g}..{:.3g} m of the range {:.3g}..{:.3g} m", f.z0, f.z1,
                           want0, want1);
    return f;
  }
  const double t_multiple = f.members >= 2 ? student_t_quantile(0.5 * (1.0 + level), f.members - 1) : 0.0;
  double sum_sq = 0.0, sum_half = 0.0;
  int inside = 0;
  std::vector<double> column(members.size());
  for (int k = 0; k < o.points; ++k) {
    const double z = f.z0 + (f.z1 - f.z0) * k / std::max(1, o.points - 1);
    for (std::size_t i = 0; i < members.size(); ++i) column[i] = interpolate(members[i], z);
    const double mean = mean_of(column);
    double lo = mean, hi = mean;
    if (use_quantiles) {
      lo = quantile_type7(column, o.band_lower);
      hi = quantile_type7(column, o.band_upper);
    } else if (f.members >= 2) {
      const double half = t_multiple * sample_sd(column, mean) / std::sqrt(static_cast<double>(f.members));
      lo = mean - half;
      hi = mean + half;
    }
    const double v = interpolate(model, z);
    f.z.push_back(z);
    f.model.push_back(v);
    f.mean.push_back(mean);
    f.lower.push_back(lo);
    f.upper.push_back(hi);
    sum_sq += (v - mean) * (v - mean);
    sum_half += 0.5 * (hi - lo);
    if (v >= lo && v <= hi) ++inside;
  }
  const double n = static_cast<double>(o.points);
  f.fraction_inside = inside / n;
  f.rms = std::sqrt(sum_sq / n);
  f.mean_half_width = sum_half / n;
  f.rms_over_half_width = f.mean_half_width > 0 ? f.rms / f.mean_half_width : INFINITY;
  const bool passes = f.fraction_inside >= o.inside_required && f.rms <= f.mean_half_width;
  const std::string figures = fmt::format(
      "{:.0f}% of z = {:.3g}..{:.3g} m inside the band (needed: {:.0f}%), "
      "RMS(model - mean) = {:.3g} x the mean band half-width (needed: <= 1)",
      100 * f.fraction_inside, f.z0, f.z1, 100 * o.inside_required, f.rms_over_half_width);
  if (!use_quantiles) {
    f.verdict = ConsistencyVerdict::kUndecided;
    f.reason = fmt::format("{} members, fewer than the {} a band needs; {} (against the t interval, would {})",
                           f.members, o.min_band_members, figures, passes ? "pass" : "fail");
  } else {
    f.verdict = passes ? ConsistencyVerdict::kConsistent : ConsistencyVerdict::kInconsistent;
    f.reason = figures;
  }
  return f;
}

}  // namespace silo

// Angle of repose from a heap's free surface. The angle is read as the least-squares slope of
// the surface profile of each flank (linear regression along the pile boundary, as in the
// image-analysis methods of the angle of repose, e.g. "A new approach for the automatic
// measurement of the angle of repose of granular materials with maximal least square using
// digital image processing"),
// over a fixed band of heights that excludes the rounded apex and the toe: heap flanks are
// slightly curved (Akbar et al. 2021, "Slope of dry granular materials surface is generally
// curved", arXiv:2112.05264), so the band must be the same at every point. Fitting each flank on
// its own makes the reading independent of where the apex bin falls.
#include "silo/calibration/heap_surface_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"

namespace silo::calibration {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

struct Line {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  void add(double x, double y) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  double slope() const { return (n * sxy - sx * sy) / (n * sxx - sx * sx); }
};

}  // namespace

HeapFitMethod parse_heap_fit_method(std::string_view name) {
  if (name == "combined") return HeapFitMethod::kCombined;
  if (name == "flanks") return HeapFitMethod::kFlanks;
  throw InputError(fmt::format("heap fit method '{}' (allowed: combined, flanks)", name));
}

std::string_view heap_fit_method_name(HeapFitMethod m) { return m == HeapFitMethod::kCombined ? "combined" : "flanks"; }

HeapAngle fit_heap_angle(const HeapSurface& s, HeapFitMethod method, double lo, double hi) {
  if (!(lo >= 0.0 && lo < hi && hi <= 1.0))
    throw InputError(fmt::format("heap fit band [{}, {}] of the apex height (allowed: 0 <= lo < hi <= 1)", lo, hi));
  const auto& top = s.top;
  if (top.empty()) throw RunError("DEM heap: empty surface");
  const int nb = static_cast<int>(top.size());
  const int apex = static_cast<int>(std::max_element(top.begin(), top.end()) - top.begin());
  const double hmax = top[apex];
  auto in_band = [&](int b) { return top[b] > lo * hmax && top[b] < hi * hmax; };
  auto centre = [&](int b) { return s.x0 + (b + 0.5) * s.bin_width; };
  HeapAngle out;
  if (method == HeapFitMethod::kCombined) {
    Line l;
    for (int b = 0; b < nb; ++b)
      if (in_band(b)) l.add(std::abs(b - apex) * s.bin_width, top[b]);
    if (l.n < 4) throw RunError(fmt::format("DEM heap: only {} surface bins on the flanks (need 4)", l.n));
    out.angle_deg = out.left_deg = out.right_deg = std::atan(-l.slope()) * kDegreesPerRadian;
    out.bins = l.n;
    return out;
  }
  // Each flank walks outward from the apex; an empty bin or the floor ends it (bins beyond the
  // toe, e.g. a disc that bounced away, are not part of the flank).
  Line left, right;
  for (int b = apex - 1; b >= 0 && top[b] > 0.0; --b)
    if (in_band(b)) left.add(centre(b), top[b]);
  for (int b = apex + 1; b < nb && top[b] > 0.0; ++b)
    if (in_band(b)) right.add(centre(b), top[b]);
  if (left.n < 3 || right.n < 3)
    throw RunError(
        fmt::format("DEM heap: {} and {} surface bins on the left and right flanks (need 3 each)", left.n, right.n));
  out.left_deg = std::atan(left.slope()) * kDegreesPerRadian;
  out.right_deg = std::atan(-right.slope()) * kDegreesPerRadian;
  out.angle_deg = 0.5 * (out.left_deg + out.right_deg);
  out.bins = left.n + right.n;
  return out;
}

}  // namespace silo::calibration

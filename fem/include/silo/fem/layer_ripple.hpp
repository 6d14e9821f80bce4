#pragma once
/// The wall-pressure ripple of a layered filling. A layer thicker than an element row is placed
/// at once: within it the wall friction is mobilised as under a gravity switch-on, across layers
/// as in progressive filling, so the nodal wall pressure carries a ripple of the layer's period
/// (measured on exercise 2 with 20 x 60 elements: 0.73 kPa rms with layers of 3 element rows,
/// 1.36 kPa with 6 rows, 0.07 kPa with one row per layer; neither a flat top nor a 10 times
/// softer wall penalty changes it; bench/fem_bench_results.md). One element row per layer
/// removes it at no extra cost.
#include <vector>

namespace silo::fem {

/// RMS of the profile p(z) about its running mean over one layer height (the mean of p over
/// [z - h/2, z + h/2], from the piecewise-linear profile), over the points whose window lies
/// inside the profile. 0 for fewer than 3 points or no such point. z ascending.
double layer_ripple_rms(const std::vector<double>& z, const std::vector<double>& p, double layer_height);

}  // namespace silo::fem

#include "silo/fem/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "silo/core/error.hpp"
#include "silo/core/outlet_offset.hpp"

namespace silo::fem {

Eigen::Vector2d Mesh::centroid(int e) const {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int n : elements[e]) c += nodes[n];
  return 0.25 * c;
}

double Mesh::signed_area(std::size_t e) const {
  const auto& q = elements[e];
  double area2 = 0.0;
  for (int a = 0; a < 4; ++a) {
    const auto& p = nodes[q[a]];
    const auto& r = nodes[q[(a + 1) % 4]];
    area2 += p.x() * r.y() - r.x() * p.y();
  }
  return 0.5 * area2;
}

double outlet_edge(const SiloMeshOptions& o, int side) {
  return side > 0 ? o.outlet_offset + 0.5 * o.outlet_width : o.outlet_offset - 0.5 * o.outlet_width;
}

SiloMeshOptions mirrored(const SiloMeshOptions& o) {
  SiloMeshOptions m = o;
  m.outlet_offset = -o.outlet_offset;
  return m;
}

double silo_bottom(const SiloMeshOptions& o, double x) {
  if (!o.hopper) return 0.0;
  // Each hopper wall is a straight line from its outlet edge up to its wall's foot (+-W/2, h_t):
  // its horizontal run is (W - B)/2 -+ e_o, so with e_o = 0 both walls have the same slope.
  const double right_edge = outlet_edge(o, 1), left_edge = outlet_edge(o, -1);
  const double half_run = 0.5 * (o.width - o.outlet_width);
  if (x > right_edge) return o.hopper_height * std::min(1.0, (x - right_edge) / (half_run - o.outlet_offset));
  if (x < left_edge) return o.hopper_height * std::min(1.0, (left_edge - x) / (half_run + o.outlet_offset));
  return 0.0;
}

double silo_top(const SiloMeshOptions& o, double x) {
  // Heap with slope tan(repose) and apex at x = 0; the mean of |x| over [-W/2, W/2] is W/4, the
  // mean of r over a disc of radius W/2 (weight 2 pi r dr) is (2/3)(W/2) = W/3.
  const double t = std::tan(o.repose);
  const double mean_distance = o.section == Section::kAxisymmetric ? o.width / 3.0 : 0.25 * o.width;
  return o.mean_fill_height + mean_distance * t - std::abs(x) * t;
}

namespace {

// Abscissae of n+1 columns on [0, L], widths in geometric progression, narrowest at L with
// widest/narrowest = grading.
std::vector<double> graded(double length, int n, double grading) {
  std::vector<double> x(n + 1, 0.0);
  const double r = n > 1 ? std::pow(grading, -1.0 / (n - 1)) : 1.0;
  double sum = 0.0, w = 1.0;
  std::vector<double> widths(n);
  for (int k = 0; k < n; ++k) {
    widths[k] = w;
    sum += w;
    w *= r;
  }
  for (int k = 0; k < n; ++k) x[k + 1] = x[k] + widths[k] * length / sum;
  x[n] = length;
  return x;
}

// Columns of a full model whose outlet is off-centre: uniform across the outlet (an even number,
// so that a node lies at its centre), graded towards each wall beside it, the share of the
// remaining columns on each side following its width.
std::vector<double> eccentric_columns(const SiloMeshOptions& o) {
  const double half_w = 0.5 * o.width, left_edge = outlet_edge(o, -1), right_edge = outlet_edge(o, 1);
  const double run_left = left_edge + half_w, run_right = half_w - right_edge;
  const int per_half = o.outlet_column
                           ? std::max(2, static_cast<int>(std::lround(0.125 * o.nx)))
                           : std::max(1, static_cast<int>(std::lround(0.5 * o.nx * o.outlet_width / o.width)));
  const int n_out = 2 * per_half, n_sides = o.nx - n_out;
  if (n_sides < 2)
    throw InputError("fem.mesh.nx = " + std::to_string(o.nx) + ": too few columns for an off-centre outlet (" +
                     std::to_string(n_out) + " across the outlet and at least one beside it on each side)");
  // At least 3 columns beside the outlet on a side that has a wall run: with 2, a steep short
  // hopper wall keeps a single free contact node between the held outlet edge and the corner, and
  // the first gravity step of a linear elastic fill was seen not to converge (W = 5 m, B = 1 m,
  // e_o = 1.5 m, h_t = 3.46 m, nx = 16, rough base, grading 3); with 3 it converges in 5 iterations.
  const int min_side = std::min(3, n_sides / 2);
  int n_right = run_right > 0.0 ? static_cast<int>(std::lround(n_sides * run_right / (run_left + run_right))) : 0;
  if (run_right > 0.0) n_right = std::clamp(n_right, min_side, n_sides - min_side);
  const int n_left = n_sides - n_right;
  const double g = std::max(1.0, o.grading);
  std::vector<double> cols;
  const std::vector<double> left = graded(run_left, n_left, g);
  for (int k = n_left; k > 0; --k) cols.push_back(left_edge - left[k]);
  for (int k = 0; k < n_out; ++k)
    cols.push_back(2 * k == n_out ? o.outlet_offset : left_edge + o.outlet_width * k / n_out);
  cols.push_back(right_edge);
  if (n_right > 0) {
    const std::vector<double> right = graded(run_right, n_right, g);
    for (int k = 1; k <= n_right; ++k) cols.push_back(right_edge + right[k]);
  }
  cols.front() = -half_w;
  cols.back() = half_w;
  // The heap's apex is at x = 0 (silo_top): a node there keeps the top's kink, and so the
  // fill's area, exact. The column nearest to 0 moves there, unless it is an outlet edge or
  // centre (those stay: the gate and the hopper walls start at them).
  const std::array<double, 3> fixed{left_edge, o.outlet_offset, right_edge};
  std::size_t nearest = 0;
  for (std::size_t k = 1; k + 1 < cols.size(); ++k) {
    const bool is_fixed = std::any_of(fixed.begin(), fixed.end(), [&](double x) { return x == cols[k]; });
    if (!is_fixed && (nearest == 0 || std::abs(cols[k]) < std::abs(cols[nearest]))) nearest = k;
  }
  const bool apex_on_fixed = std::any_of(fixed.begin(), fixed.end(), [](double x) { return x == 0.0; });
  if (nearest > 0 && !apex_on_fixed) cols[nearest] = 0.0;
  std::sort(cols.begin(), cols.end());
  return cols;
}

}  // namespace

Mesh make_silo_mesh(const SiloMeshOptions& o) {
  if (o.nx < 1 || o.ny < 1) throw InputError("fem.mesh.nx and fem.mesh.ny must be at least 1");
  if (o.section == Section::kAxisymmetric && !o.half)
    throw InputError(
        "fem.mesh.symmetry = \"full\" with geometry.shape = \"axisymmetric\" (allowed: \"auto\", "
        "\"half\": the meridian half-plane 0 <= r <= W/2 is the model)");
  if (!o.half && o.nx % 2 != 0)
    throw InputError("fem.mesh.nx = " + std::to_string(o.nx) +
                     " must be even for a full model (the mesh is symmetric about x = 0)");
  if (o.outlet_offset != 0.0 && o.half)
    throw InputError("geometry.outlet_offset = " + std::to_string(o.outlet_offset) +
                     " m with a half model: an off-centre outlet needs fem.mesh.symmetry = \"full\" (or \"auto\")");
  if (const std::string bad = outlet_offset_violation(std::abs(o.outlet_offset), o.width, o.outlet_width, o.hopper);
      !bad.empty())
    throw InputError("geometry.outlet_offset = " + std::to_string(o.outlet_offset) + " m: allowed " + bad);
  const int n_half = o.half ? o.nx : o.nx / 2;
  std::vector<double> xs = graded(0.5 * o.width, n_half, std::max(1.0, o.grading));
  const double xb_edge = 0.5 * o.outlet_width;
  if (o.outlet_column && xb_edge > 0.0 && n_half >= 3) {
    // Discharge: a quarter of the columns (at least 2) uniform across the outlet, where the
    // gate is lowered and the mechanism starts; the rest graded towards the wall as usual.
    const int n_out = std::max(2, static_cast<int>(std::lround(0.25 * n_half)));
    const std::vector<double> rest = graded(0.5 * o.width - xb_edge, n_half - n_out, std::max(1.0, o.grading));
    xs.clear();
    for (int k = 0; k <= n_out; ++k) xs.push_back(xb_edge * k / n_out);
    for (std::size_t k = 1; k < rest.size(); ++k) xs.push_back(xb_edge + rest[k]);
  } else if (o.hopper && n_half > 1) {
    // Snap the column nearest to the outlet edge onto it, so that the hopper wall starts at a node.
    const double xb = 0.5 * o.outlet_width;
    auto it = std::min_element(xs.begin() + 1, xs.end() - 1,
                               [&](double a, double b) { return std::abs(a - xb) < std::abs(b - xb); });
    *it = xb;
  }
  std::vector<double> cols;
  if (o.outlet_offset != 0.0) {
    cols = eccentric_columns(o);
  } else if (o.half) {
    cols = xs;
  } else {
    for (int k = n_half; k > 0; --k) cols.push_back(-xs[k]);
    for (int k = 0; k <= n_half; ++k) cols.push_back(xs[k]);
  }
  Mesh m;
  m.node_columns = static_cast<int>(cols.size());
  m.node_rows = o.ny + 1;
  m.nodes.resize(static_cast<std::size_t>(m.node_columns) * m.node_rows);
  for (int i = 0; i < m.node_columns; ++i) {
    const double x = cols[i];
    const double yb = silo_bottom(o, x), yt = silo_top(o, x);
    if (yt <= yb)
      throw InputError("the fill surface (mean height " + std::to_string(o.mean_fill_height) +
                       " m) lies below the bottom at x = " + std::to_string(x) + " m");
    for (int j = 0; j <= o.ny; ++j) m.nodes[m.node(i, j)] = {x, yb + (yt - yb) * static_cast<double>(j) / o.ny};
  }
  for (int i = 0; i + 1 < m.node_columns; ++i)
    for (int j = 0; j < o.ny; ++j)
      m.elements.push_back({m.node(i, j), m.node(i + 1, j), m.node(i + 1, j + 1), m.node(i, j + 1)});
  for (std::size_t e = 0; e < m.elements.size(); ++e)
    if (m.signed_area(e) <= 0.0) throw InputError("mesh element " + std::to_string(e) + " has no area");
  return m;
}

Mesh make_rectangle_mesh(double x0, double x1, double y0, double y1, int nx, int ny) {
  Mesh m;
  m.node_columns = nx + 1;
  m.node_rows = ny + 1;
  m.nodes.resize(static_cast<std::size_t>(m.node_columns) * m.node_rows);
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) m.nodes[m.node(i, j)] = {x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      m.elements.push_back({m.node(i, j), m.node(i + 1, j), m.node(i + 1, j + 1), m.node(i, j + 1)});
  return m;
}

}  // namespace silo::fem

#include "silo/fem/discharge_flow.hpp"

#include <algorithm>
#include <cmath>

namespace silo::fem {
double wall_abscissa(const SiloMeshOptions& m, double z, int side) {
  if (side < 0) return -wall_abscissa(mirrored(m), z, 1);
  if (!m.hopper || z >= m.hopper_height) return 0.5 * m.width;
  const double t = std::max(0.0, z) / m.hopper_height;
  if (m.outlet_offset == 0.0) return 0.5 * m.outlet_width + t * 0.5 * (m.width - m.outlet_width);
  const double edge = outlet_edge(m, 1);
  return edge + t * (0.5 * m.width - edge);
}

double continuity_mean_speed(const SiloMeshOptions& m, double z) {
  // The flux through the outlet crosses every section: B over its width per unit thickness
  // (B/2 over x_wall when centred), the disc's area pi (B/2)^2 over pi r_wall^2 in a circular silo.
  if (m.outlet_offset != 0.0) return m.outlet_width / (wall_abscissa(m, z, 1) - wall_abscissa(m, z, -1));
  const double ratio = 0.5 * m.outlet_width / wall_abscissa(m, z);
  return m.section == Section::kAxisymmetric ? ratio * ratio : ratio;
}

ElementFlow element_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m,
                         double threshold) {
  const Mesh& mesh = model.mesh();
  const std::size_t ne = mesh.elements.size();
  ElementFlow f;
  f.ratio.assign(ne, 0.0);
  f.flowing.assign(ne, 0);
  f.plastic_rate.assign(ne, 0);
  for (std::size_t e = 0; e < ne; ++e) {
    Eigen::Vector2d ve = Eigen::Vector2d::Zero();
    for (int nd : mesh.elements[e]) ve += 0.25 * v.segment<2>(2 * nd);
    const Eigen::Vector2d c = mesh.centroid(static_cast<int>(e));
    f.ratio[e] = ve.norm() / continuity_mean_speed(m, c.y());
    f.flowing[e] = f.ratio[e] >= threshold;
    for (int q = 0; q < 4; ++q)
      if (model.states()[4 * e + q].status != MaterialStatus::kElastic) f.plastic_rate[e] = 1;
    if (!f.flowing[e])
      f.stagnant_area += std::abs(mesh.signed_area(e));  // the Gauss weights are not kept with the state
  }
  return f;
}

bool solid_hangs_over_outlet(const Mesh& mesh, const std::vector<char>& flowing, const SiloMeshOptions& m) {
  const double half_b = 0.5 * m.outlet_width;
  const int rows_e = mesh.node_rows - 1;
  bool any = false, flows0 = false, flows1 = rows_e < 2;
  for (std::size_t e = 0; e < mesh.elements.size(); e += static_cast<std::size_t>(rows_e))
    if (std::abs(mesh.centroid(static_cast<int>(e)).x() - m.outlet_offset) < half_b) {
      any = true;
      flows0 = flows0 || flowing[e];
      if (rows_e >= 2) flows1 = flows1 || flowing[e + 1];
    }
  return any && !(flows0 && flows1);
}

std::vector<WallFlow> wall_flow(const SolidModel& model, const Eigen::VectorXd& v, const SiloMeshOptions& m,
                                double threshold, int side) {
  const Mesh& mesh = model.mesh();
  std::vector<WallFlow> wall;
  for (std::size_t c = 0; c < model.contacts().size(); ++c) {
    const WallContact& wc = model.contacts()[c];
    if (wc.side != side || wc.kind == WallKind::kBase || !model.node_active(wc.node)) continue;
    if (model.is_held(2 * wc.node) && model.is_held(2 * wc.node + 1)) continue;
    WallFlow w;
    w.z = mesh.nodes[wc.node].y();
    w.kind = wc.kind;
    w.slipping = model.contact_states()[c].slipping;
    w.slip_ratio = -v.segment<2>(2 * wc.node).dot(wc.tangent) / continuity_mean_speed(m, w.z);
    // Moving down the wall at least at the threshold (slipping, or separated from the wall).
    w.sliding = w.slip_ratio >= threshold;
    wall.push_back(w);
  }
  std::sort(wall.begin(), wall.end(), [](const WallFlow& a, const WallFlow& b) {
    return a.z < b.z || (a.z == b.z && a.kind == WallKind::kHopper && b.kind != WallKind::kHopper);
  });
  return wall;
}

double effective_transition_height(const std::vector<WallFlow>& wall) {
  std::size_t top = wall.size();
  while (top > 0 && wall[top - 1].sliding) --top;
  if (top == 0 && !wall.empty()) return 0.0;
  if (top < wall.size()) return wall[top].z;
  return std::numeric_limits<double>::quiet_NaN();
}

bool is_mass_flow(const std::vector<WallFlow>& wall, const SiloMeshOptions& m) {
  if (!m.hopper) return false;
  for (const auto& w : wall)
    if (w.kind == WallKind::kHopper && w.z < m.hopper_height * (1.0 - 1e-9) && !w.sliding) return false;
  return true;
}

std::vector<Eigen::Vector2d> flow_channel_boundary(const Mesh& mesh, const ElementFlow& flow, const SiloMeshOptions& m,
                                                   double threshold) {
  std::vector<Eigen::Vector2d> boundary;
  const int ny = mesh.node_rows - 1, nxe = mesh.node_columns - 1;  // element (i, j) = i ny + j
  // The first element column right of the outlet's centre (a node lies there, mesh.hpp).
  int i_axis = 0;
  if (!m.half)
    while (i_axis < nxe && mesh.nodes[mesh.node(i_axis, 0)].x() < m.outlet_offset - 1e-9 * m.width) ++i_axis;
  for (int j = 0; j < ny; ++j) {
    int i = i_axis;
    while (i < nxe && flow.flowing[i * ny + j]) ++i;
    if (i == i_axis) continue;  // no flow on the axis in this row
    if (i == nxe) {
      const Eigen::Vector2d c = mesh.centroid((nxe - 1) * ny + j);
      boundary.emplace_back(wall_abscissa(m, c.y()), c.y());
      continue;
    }
    const int ea = (i - 1) * ny + j, eb = i * ny + j;
    const double t = std::clamp((threshold - flow.ratio[ea]) / (flow.ratio[eb] - flow.ratio[ea]), 0.0, 1.0);
    boundary.push_back(mesh.centroid(ea) + t * (mesh.centroid(eb) - mesh.centroid(ea)));
  }
  return boundary;
}

}  // namespace silo::fem

#include "silo/fem/wall_windows.hpp"

#include <algorithm>
#include <cmath>

namespace silo::fem {

std::vector<WallPartGeometry> right_wall_parts(const SiloMeshOptions& m) {
  std::vector<WallPartGeometry> parts;
  const double half_w = 0.5 * m.width, edge = outlet_edge(m, 1);
  WallPartGeometry v;
  v.kind = WallKind::kVertical;
  v.anchor = {half_w, m.hopper ? m.hopper_height : 0.0};
  v.length = std::max(0.0, silo_top(m, half_w) - v.anchor.y());
  parts.push_back(v);
  if (m.hopper) {
    WallPartGeometry h;
    h.kind = WallKind::kHopper;
    h.anchor = {half_w, m.hopper_height};
    h.along = Eigen::Vector2d(edge - half_w, -m.hopper_height).normalized();  // down to the outlet edge
    h.length = std::hypot(half_w - edge, m.hopper_height);
    parts.push_back(h);
  }
  return parts;
}

std::vector<WallSample> mirrored_samples(const std::vector<WallSample>& samples) {
  std::vector<WallSample> out = samples;
  for (auto& w : out) {
    w.x = -w.x;
    w.side = -w.side;
  }
  return out;
}

namespace {

// One node of a wall part: its position s along the part, its force and tributary segment.
struct Lumped {
  double s = 0.0, lo = 0.0, hi = 0.0, normal = 0.0, shear = 0.0;
};

std::vector<Lumped> lump(const std::vector<WallSample>& samples, const WallPartGeometry& part) {
  std::vector<Lumped> nodes;
  for (const auto& w : samples) {
    if (w.kind != part.kind || w.side != 1) continue;
    Lumped l;
    l.s = (Eigen::Vector2d(w.x, w.z) - part.anchor).dot(part.along);
    l.normal = w.pressure * w.length;
    l.shear = w.shear * w.length;
    l.lo = w.length;  // the tributary length until the segments are placed
    nodes.push_back(l);
  }
  std::sort(nodes.begin(), nodes.end(), [](const Lumped& a, const Lumped& b) { return a.s < b.s; });
  // Tributary segments end half-way to the neighbours (wall_interface.hpp); an end node's
  // segment has its own tributary length on its one side (a node beside a held one, whose
  // half segment is not carried by any contact, keeps the half towards its neighbour only).
  const std::size_t n = nodes.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double w = nodes[k].lo;
    if (n == 1) {
      nodes[k].lo = nodes[k].s - 0.5 * w;
      nodes[k].hi = nodes[k].s + 0.5 * w;
    } else if (k == 0) {
      nodes[k].hi = 0.5 * (nodes[k].s + nodes[k + 1].s);
      nodes[k].lo = nodes[k].hi - w;
    } else if (k + 1 == n) {
      nodes[k].lo = 0.5 * (nodes[k - 1].s + nodes[k].s);
      nodes[k].hi = nodes[k].lo + w;
    } else {
      nodes[k].lo = 0.5 * (nodes[k - 1].s + nodes[k].s);
      nodes[k].hi = 0.5 * (nodes[k].s + nodes[k + 1].s);
    }
  }
  return nodes;
}

}  // namespace

std::vector<WallWindow> wall_windows(const std::vector<WallSample>& samples, const SiloMeshOptions& m, double window) {
  std::vector<WallWindow> out;
  if (!(window > 0.0)) return out;
  for (const auto& part : right_wall_parts(m)) {
    const std::vector<Lumped> nodes = lump(samples, part);
    if (nodes.empty()) continue;
    const double end = part.length;
    for (int k = 0; k * window < end - 1e-9 * window; ++k) {
      WallWindow win;
      win.kind = part.kind;
      win.s0 = k * window;
      win.s1 = std::min((k + 1) * window, end);
      const double za = part.anchor.y() + win.s0 * part.along.y(), zb = part.anchor.y() + win.s1 * part.along.y();
      win.z0 = std::min(za, zb);
      win.z1 = std::max(za, zb);
      for (const auto& l : nodes) {
        const double len = l.hi - l.lo;
        const double overlap = std::min(l.hi, win.s1) - std::max(l.lo, win.s0);
        if (overlap <= 0.0 || len <= 0.0) continue;
        win.covered += overlap;
        win.normal_force += l.normal * overlap / len;
        win.shear_force += l.shear * overlap / len;
      }
      if (win.covered > 0.0) out.push_back(win);
    }
  }
  return out;
}

std::vector<WallResultant> wall_resultants(const std::vector<WallSample>& samples, const SiloMeshOptions& m) {
  std::vector<WallResultant> out;
  for (const auto& part : right_wall_parts(m)) {
    WallResultant r;
    r.kind = part.kind;
    // Right wall: the normal from the solid into the wall and the upward tangent
    // (silo_fill.cpp's contact lines); the wall pushes the solid along -normal.
    const Eigen::Vector2d up = part.along.y() >= 0.0 ? part.along : Eigen::Vector2d(-part.along);
    const Eigen::Vector2d normal(up.y(), -up.x());
    double moment = 0.0;
    for (const auto& w : samples) {
      if (w.kind != part.kind || w.side != 1) continue;
      const double fn = w.pressure * w.length, ft = w.shear * w.length;
      r.normal_force += fn;
      r.shear_force += ft;
      r.vertical_force += -fn * normal.y() + ft * up.y();
      moment += fn * w.z;
    }
    r.normal_height = r.normal_force > 0.0 ? moment / r.normal_force : 0.0;
    out.push_back(r);
  }
  return out;
}

}  // namespace silo::fem

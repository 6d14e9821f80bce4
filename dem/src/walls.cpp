#include "silo/dem/walls.hpp"

#include <cmath>

#include "silo/core/enum_names.hpp"
#include "silo/core/error.hpp"

namespace silo::dem {

std::string wall_tag_name(WallTag t) {
  static constexpr std::array<std::string_view, 8> kNames{"left",         "right", "base", "hopper_left",
                                                          "hopper_right", "gate",  "feed", "other"};
  return std::string(enum_name(kNames, t));
}

std::vector<WallSegment> polyline(const std::vector<Point2>& p, WallTag tag) {
  std::vector<WallSegment> out;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    WallSegment s;
    s.ax = p[k].x;
    s.ay = p[k].y;
    s.bx = p[k + 1].x;
    s.by = p[k + 1].y;
    s.tag = tag;
    s.cap_a = (k == 0);  // the joint belongs to the previous segment's end cap
    s.cap_b = true;
    out.push_back(s);
  }
  return out;
}

// Every silo wall is one-sided, its inside towards the silo axis (x = 0) and upward for the base.
static void set_inside(std::vector<WallSegment>& walls) {
  for (auto& s : walls) {
    const double ex = s.bx - s.ax, ey = s.by - s.ay, len = std::hypot(ex, ey);
    double nx = -ey / len, ny = ex / len;
    const double mx = 0.5 * (s.ax + s.bx), my = 0.5 * (s.ay + s.by);
    // Towards the axis for walls; upward for horizontal segments.
    const double probe = std::fabs(ey) < 1e-12 * len ? ny : nx * (0.0 - mx) + ny * (0.0 * my);
    if (probe < 0) {
      nx = -nx;
      ny = -ny;
    }
    s.in_x = nx;
    s.in_y = ny;
  }
}

std::vector<WallSegment> build_silo_walls(const SiloGeometry& g) {
  auto w = build_silo_walls_two_sided(g);
  set_inside(w);
  return w;
}

std::vector<WallSegment> build_silo_walls_two_sided(const SiloGeometry& g) {
  if (!(g.width > 0) || !(g.height > 0)) throw InputError("silo width and height must be > 0 m");
  if (g.outlet_width < 0 || g.outlet_width >= g.width)
    throw InputError("dem.silo.outlet_width = " + std::to_string(g.outlet_width) +
                     ": allowed 0 <= B < W = " + std::to_string(g.width) + " m");
  if (g.hopper_height < 0 || g.hopper_height >= g.height)
    throw InputError("dem.silo.hopper_height = " + std::to_string(g.hopper_height) +
                     ": allowed 0 <= h_t < H = " + std::to_string(g.height) + " m");
  const double hw = 0.5 * g.width, hb = 0.5 * g.outlet_width;
  std::vector<WallSegment> out;
  auto append = [&out](std::vector<WallSegment> v) { out.insert(out.end(), v.begin(), v.end()); };
  if (g.hopper_height > 0.0) {
    append(polyline({{-hw, g.height}, {-hw, g.hopper_height}}, WallTag::kLeft));
    append(polyline({{hw, g.height}, {hw, g.hopper_height}}, WallTag::kRight));
    // The transition is a convex corner seen from the solid: give it to the vertical wall only.
    auto hl = polyline({{-hw, g.hopper_height}, {-hb, 0.0}}, WallTag::kHopperLeft);
    auto hr = polyline({{hw, g.hopper_height}, {hb, 0.0}}, WallTag::kHopperRight);
    hl[0].cap_a = false;
    hr[0].cap_a = false;
    append(hl);
    append(hr);
    if (hb > 0.0) {
      auto gate = polyline({{-hb, 0.0}, {hb, 0.0}}, WallTag::kGate);
      gate[0].cap_a = false;
      gate[0].cap_b = false;
      append(gate);
    }
    return out;
  }
  append(polyline({{-hw, g.height}, {-hw, 0.0}}, WallTag::kLeft));
  append(polyline({{hw, g.height}, {hw, 0.0}}, WallTag::kRight));
  if (hb > 0.0) {
    append(polyline({{-hw, 0.0}, {-hb, 0.0}}, WallTag::kBase));
    auto gate = polyline({{-hb, 0.0}, {hb, 0.0}}, WallTag::kGate);
    gate[0].cap_a = false;  // collinear joints: one cap each
    gate[0].cap_b = true;
    append(gate);
    auto right = polyline({{hb, 0.0}, {hw, 0.0}}, WallTag::kBase);
    right[0].cap_a = false;
    append(right);
  } else {
    append(polyline({{-hw, 0.0}, {hw, 0.0}}, WallTag::kBase));
  }
  return out;
}

std::vector<WallSegment> build_feed_hopper_walls(double slot_centre, double slot_width, double slot_height,
                                                 double hopper_height, double angle_deg) {
  if (!(slot_width > 0)) throw InputError("feed hopper: slot width " + std::to_string(slot_width) + " m: allowed > 0");
  if (!(hopper_height > 0))
    throw InputError("dem.fill.feed_hopper_height = " + std::to_string(hopper_height) + " m: allowed > 0");
  if (!(angle_deg >= 0 && angle_deg <= 75))
    throw InputError("dem.fill.feed_hopper_angle = " + std::to_string(angle_deg) + " deg: allowed 0-75");
  const double spread = hopper_height * std::tan(angle_deg * 3.141592653589793 / 180.0);
  const double xl = slot_centre - 0.5 * slot_width, xr = slot_centre + 0.5 * slot_width,
               top = slot_height + hopper_height;
  auto left = polyline({{xl - spread, top}, {xl, slot_height}}, WallTag::kFeed);
  auto right = polyline({{xr, slot_height}, {xr + spread, top}}, WallTag::kFeed);
  std::vector<WallSegment> out{left[0], right[0]};
  for (auto& w : out) w.cap_a = w.cap_b = true;  // free ends: round, two-sided (in_x = in_y = 0)
  return out;
}

}  // namespace silo::dem

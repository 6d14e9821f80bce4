#include "silo/dem/probes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace silo::dem {

namespace {

// One wall contact along the wall: position s from the lower end, height, normal and shear force.
struct ContactRow {
  double s, z, n, t;
};

// The columns of `w` from rows in wall order (replacing what they held).
void set_columns(const std::vector<ContactRow>& rows, WallForces& w) {
  w.s.clear();
  w.z.clear();
  w.normal.clear();
  w.shear.clear();
  for (const auto& r : rows) {
    w.s.push_back(r.s);
    w.z.push_back(r.z);
    w.normal.push_back(r.n);
    w.shear.push_back(r.t);
  }
}

}  // namespace

ProbeState probe_state(const Engine& eng) {
  ProbeState s;
  s.particles = &eng.particles();
  s.walls = &eng.walls();
  s.contacts = eng.wall_contacts();
  s.gravity = eng.config().gravity;
  return s;
}

WallForces wall_forces(const Engine& eng, WallTag tag) { return wall_forces(probe_state(eng), tag); }

WallForces wall_forces(const ProbeState& state, WallTag tag) {
  WallForces w;
  w.tag = tag;
  const auto& walls = *state.walls;
  const WallSegment* line = nullptr;
  for (const auto& s : walls)
    if (s.tag == tag) {
      line = &s;
      break;
    }
  if (!line) return w;
  // Lower end first; the inward side is towards the silo axis x = 0.
  double ax = line->ax, ay = line->ay, bx = line->bx, by = line->by;
  if (by < ay) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  w.length = std::hypot(bx - ax, by - ay);
  w.origin_x = ax;
  w.origin_y = ay;
  w.dir_x = (bx - ax) / w.length;
  w.dir_y = (by - ay) / w.length;
  double nx = -w.dir_y, ny = w.dir_x;  // a normal of the line
  if (nx * (0.0 - ax) + ny * (0.5 * (ay + by) - ay) > 0) {
    nx = -nx;
    ny = -ny;
  }  // point into the wall
  std::vector<ContactRow> rows;
  for (const auto& c : state.contacts) {
    if (walls[c.segment].tag != tag) continue;
    const double s = (c.cx - ax) * w.dir_x + (c.cy - ay) * w.dir_y;
    rows.push_back({s, c.cy, c.fx * nx + c.fy * ny, -(c.fx * w.dir_x + c.fy * w.dir_y)});
  }
  std::sort(rows.begin(), rows.end(), [](const ContactRow& a, const ContactRow& b) { return a.s < b.s; });
  set_columns(rows, w);
  return w;
}

WallForces merge_snapshots(const std::vector<WallForces>& snaps) {
  WallForces out;
  if (snaps.empty()) return out;
  out = snaps[0];
  std::vector<ContactRow> rows;
  const double wgt = 1.0 / static_cast<double>(snaps.size());
  for (const auto& w : snaps)
    for (std::size_t k = 0; k < w.s.size(); ++k) rows.push_back({w.s[k], w.z[k], w.normal[k] * wgt, w.shear[k] * wgt});
  std::stable_sort(rows.begin(), rows.end(), [](const ContactRow& a, const ContactRow& b) { return a.s < b.s; });
  set_columns(rows, out);
  return out;
}

WallPressureProfile moving_average_profile(const WallForces& w, int count, const std::string& label) {
  WallPressureProfile out;
  out.label = label;
  const int n = static_cast<int>(w.s.size());
  if (n < count || count < 1) return out;
  // Boundaries midway between consecutive contacts; the ends mirror the first and last gaps.
  std::vector<double> b(n + 1);
  for (int k = 1; k < n; ++k) b[k] = 0.5 * (w.s[k - 1] + w.s[k]);
  b[0] = n > 1 ? w.s[0] - 0.5 * (w.s[1] - w.s[0]) : w.s[0];
  b[n] = n > 1 ? w.s[n - 1] + 0.5 * (w.s[n - 1] - w.s[n - 2]) : w.s[0];
  for (int a = 0; a + count <= n; ++a) {
    double fn = 0, ft = 0, s = 0;
    for (int k = a; k < a + count; ++k) {
      fn += w.normal[k];
      ft += w.shear[k];
      s += w.s[k];
    }
    const double len = b[a + count] - b[a];
    if (len <= 0) continue;
    s /= count;
    out.z.push_back(w.origin_y + s * w.dir_y);
    out.normal.push_back(fn / len);
    out.shear.push_back(ft / len);
  }
  return out;
}

WallPressureProfile coarse_grained_profile(const WallForces& w, double width, double spacing,
                                           const std::string& label) {
  WallPressureProfile out;
  out.label = label;
  if (w.length <= 0 || width <= 0 || spacing <= 0) return out;
  const double inv = 1.0 / (std::sqrt(2.0 * std::numbers::pi) * width), cut = 3.0 * width;
  auto cdf = [width](double u) { return 0.5 * std::erfc(-u / (width * std::sqrt(2.0))); };
  const int np = static_cast<int>(std::floor(w.length / spacing)) + 1;
  for (int k = 0; k < np; ++k) {
    const double s = k * spacing;
    double fn = 0, ft = 0;
    // Contacts are sorted by s: scan only those within the cut.
    auto lo = std::lower_bound(w.s.begin(), w.s.end(), s - cut);
    for (auto it = lo; it != w.s.end() && *it <= s + cut; ++it) {
      const std::size_t c = static_cast<std::size_t>(it - w.s.begin());
      const double u = *it - s;
      const double phi = inv * std::exp(-0.5 * u * u / (width * width));
      fn += w.normal[c] * phi;
      ft += w.shear[c] * phi;
    }
    // Kernel mass on the wall [0, length] within the cut.
    const double mass = cdf(std::min(w.length - s, cut)) - cdf(std::max(-s, -cut));
    if (mass <= 0) continue;
    out.z.push_back(w.origin_y + s * w.dir_y);
    out.normal.push_back(fn / mass);
    out.shear.push_back(ft / mass);
  }
  return out;
}

static double interp(const std::vector<double>& x, const std::vector<double>& y, double v, bool* ok) {
  *ok = false;
  if (x.size() < 2 || v < x.front() || v > x.back()) return 0.0;
  auto it = std::upper_bound(x.begin(), x.end(), v);
  std::size_t k = static_cast<std::size_t>(it - x.begin());
  if (k >= x.size()) k = x.size() - 1;
  const double t = (v - x[k - 1]) / (x[k] - x[k - 1]);
  *ok = true;
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

WallPressureProfile average_profiles(const std::vector<double>& z, const std::vector<WallPressureProfile>& ps,
                                     const std::string& label) {
  WallPressureProfile out;
  out.label = label;
  if (ps.empty()) return out;
  const double n = static_cast<double>(ps.size());
  for (double h : z) {
    double sn = 0, st = 0;
    bool all = true;
    for (const auto& p : ps) {
      bool ok1, ok2;
      sn += interp(p.z, p.normal, h, &ok1);
      st += interp(p.z, p.shear, h, &ok2);
      all = all && ok1 && ok2;
    }
    if (!all) continue;
    out.z.push_back(h);
    out.normal.push_back(sn / n);
    out.shear.push_back(st / n);
  }
  return out;
}

WallPressureProfile mean_profile(const std::vector<double>& z, const WallPressureProfile& a,
                                 const WallPressureProfile& b, const std::string& label) {
  return average_profiles(z, {a, b}, label);
}

std::vector<double> slice_vertical_stress(const Particles& p, double gravity, double width,
                                          const std::vector<const WallForces*>& walls, const std::vector<double>& z) {
  // Sorted heights and cumulative sums from the top, then one lookup per z.
  std::vector<std::pair<double, double>> load;  // (height, downward force)
  for (std::size_t i = 0; i < p.size(); ++i) load.push_back({p.y[i], p.m[i] * gravity});
  for (const WallForces* w : walls)
    for (std::size_t k = 0; k < w->z.size(); ++k)
      load.push_back({w->z[k], -w->shear[k] * w->dir_y});  // support: shear along the wall, vertical part
  std::sort(load.begin(), load.end());
  std::vector<double> above(load.size() + 1, 0.0);  // above[k] = sum over entries k..end
  for (std::size_t k = load.size(); k-- > 0;) above[k] = above[k + 1] + load[k].second;
  std::vector<double> out;
  out.reserve(z.size());
  for (double h : z) {
    const auto it = std::upper_bound(load.begin(), load.end(), std::make_pair(h, 1e300));
    out.push_back(above[static_cast<std::size_t>(it - load.begin())] / width);
  }
  return out;
}

static double fit_slope(const std::vector<double>& x, const std::vector<double>& z) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return 0.0;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double mz = std::accumulate(z.begin(), z.end(), 0.0) / n;
  double sxx = 0, sxz = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxz += (x[k] - mx) * (z[k] - mz);
  }
  return sxx > 0 ? sxz / sxx : 0.0;
}

SurfaceProfile surface_profile(const Particles& p, double width, double bin) {
  SurfaceProfile out;
  const int nb = std::max(1, static_cast<int>(std::floor(width / bin)));
  const double bw = width / nb;
  std::vector<double> top(nb, -1e300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    int k = static_cast<int>(std::floor((p.x[i] + 0.5 * width) / bw));
    if (k < 0 || k >= nb) continue;
    top[k] = std::max(top[k], p.y[i] + p.r[i]);
  }
  std::vector<double> xl, zl, xr, zr;
  double sum = 0;
  int cnt = 0;
  for (int k = 0; k < nb; ++k) {
    if (top[k] < -1e299) continue;
    const double x = -0.5 * width + (k + 0.5) * bw;
    out.x.push_back(x);
    out.z.push_back(top[k]);
    sum += top[k];
    ++cnt;
    const bool side = std::fabs(x) <= 0.5 * width - 2.0 * bw && std::fabs(x) >= 0.1 * width;
    if (side && x < 0) {
      xl.push_back(x);
      zl.push_back(top[k]);
    }
    if (side && x > 0) {
      xr.push_back(x);
      zr.push_back(top[k]);
    }
  }
  out.mean_height = cnt ? sum / cnt : 0.0;
  out.slope_left = fit_slope(xl, zl);
  out.slope_right = fit_slope(xr, zr);
  out.repose_deg = 0.5 * (std::atan(out.slope_left) - std::atan(out.slope_right)) * 180.0 / std::numbers::pi;
  return out;
}

EquilibriumCheck vertical_equilibrium(const Engine& eng) { return vertical_equilibrium(probe_state(eng)); }

EquilibriumCheck vertical_equilibrium(const ProbeState& state) {
  EquilibriumCheck e;
  const auto& p = *state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.weight += p.m[i] * state.gravity;
    e.net_force += p.fy[i];
  }
  for (const auto& c : state.contacts) {
    const WallTag t = (*state.walls)[c.segment].tag;
    // The particles push the wall down: -fy is the support the wall gives.
    if (t == WallTag::kBase || t == WallTag::kGate)
      e.base_force += -c.fy;
    else
      e.wall_force += -c.fy;
  }
  e.error = e.weight > 0 ? std::fabs(e.weight - e.base_force - e.wall_force) / e.weight : 0.0;
  e.base_to_wall = e.wall_force != 0 ? e.base_force / e.wall_force : 0.0;
  return e;
}

EquilibriumCheck average(const std::vector<EquilibriumCheck>& checks) {
  EquilibriumCheck e;
  if (checks.empty()) return e;
  for (const auto& c : checks) {
    e.weight += c.weight;
    e.base_force += c.base_force;
    e.wall_force += c.wall_force;
    e.net_force += c.net_force;
  }
  const double n = static_cast<double>(checks.size());
  e.weight /= n;
  e.base_force /= n;
  e.wall_force /= n;
  e.net_force /= n;
  e.error = e.weight > 0 ? std::fabs(e.weight - e.base_force - e.wall_force) / e.weight : 0.0;
  e.base_to_wall = e.wall_force != 0 ? e.base_force / e.wall_force : 0.0;
  return e;
}

}  // namespace silo::dem

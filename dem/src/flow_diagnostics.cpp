#include "silo/dem/flow_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "silo/core/error.hpp"

namespace silo::dem {

VelocityField velocity_field(const Particles& p, double x0, double z0, double cell, int nx, int nz) {
  if (!(cell > 0.0) || nx < 1 || nz < 1) throw InputError("velocity_field: cell must be > 0 and the grid non-empty");
  VelocityField f;
  f.x0 = x0;
  f.z0 = z0;
  f.cell = cell;
  f.nx = nx;
  f.nz = nz;
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz);
  std::vector<double> mass(n, 0.0), px(n, 0.0), pz(n, 0.0), area(n, 0.0), cnt(n, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int ix = static_cast<int>(std::floor((p.x[i] - x0) / cell));
    const int iz = static_cast<int>(std::floor((p.y[i] - z0) / cell));
    if (ix < 0 || ix >= nx || iz < 0 || iz >= nz) continue;
    const auto k = static_cast<std::size_t>(iz) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
    mass[k] += p.m[i];
    px[k] += p.m[i] * p.vx[i];
    pz[k] += p.m[i] * p.vy[i];
    area[k] += 3.141592653589793 * p.r[i] * p.r[i];
    cnt[k] += 1.0;
  }
  f.vx.assign(n, 0.0);
  f.vz.assign(n, 0.0);
  f.speed.assign(n, 0.0);
  f.solid_fraction.assign(n, 0.0);
  f.count = cnt;
  for (std::size_t k = 0; k < n; ++k) {
    if (mass[k] > 0.0) {
      f.vx[k] = px[k] / mass[k];
      f.vz[k] = pz[k] / mass[k];
      f.speed[k] = std::hypot(f.vx[k], f.vz[k]);
    }
    f.solid_fraction[k] = area[k] / (cell * cell);
  }
  return f;
}

int centre_column(const VelocityField& f, double wall_left, double wall_right) {
  return std::min(f.nx - 1,
                  std::max(0, static_cast<int>(std::floor((0.5 * (wall_left + wall_right) - f.x0) / f.cell))));
}

namespace {

std::size_t cell_index(const VelocityField& f, int ix, int iz) {
  return static_cast<std::size_t>(iz) * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(ix);
}

// A row's channel: the outermost flowing cells connected to the centre line through flowing
// cells. `flows(ix, iz)` says whether an occupied cell flows.
template <class Flows>
FlowChannel channel_by(const VelocityField& f, double wall_left, double wall_right, Flows&& flows_cell) {
  FlowChannel c;
  c.transition_height = std::numeric_limits<double>::quiet_NaN();
  std::size_t occupied = 0, flowing = 0, stagnant = 0;
  const int ic = centre_column(f, wall_left, wall_right);
  const double xm = 0.5 * (wall_left + wall_right);
  for (int iz = 0; iz < f.nz; ++iz) {
    auto flows = [&](int ix) { return f.count[cell_index(f, ix, iz)] > 0.0 && flows_cell(ix, iz); };
    // Extent of the packing in this row: in a hopper the wall is nearer than the vertical walls.
    int occ_l = f.nx, occ_r = -1;
    for (int ix = 0; ix < f.nx; ++ix) {
      if (f.count[cell_index(f, ix, iz)] <= 0.0) continue;
      occ_l = std::min(occ_l, ix);
      occ_r = std::max(occ_r, ix);
      ++occupied;
      if (flows(ix))
        ++flowing;
      else
        ++stagnant;
    }
    if (occ_r < 0) continue;
    c.z.push_back(f.zc(iz));
    if (!flows(ic)) {
      c.x_left.push_back(xm);
      c.x_right.push_back(xm);
      c.flowing.push_back(0.0);
      continue;
    }
    int il = ic, ir = ic;
    while (il > 0 && flows(il - 1)) --il;
    while (ir + 1 < f.nx && flows(ir + 1)) ++ir;
    const double xl = f.x0 + il * f.cell, xr = f.x0 + (ir + 1) * f.cell;
    c.x_left.push_back(xl);
    c.x_right.push_back(xr);
    c.flowing.push_back(1.0);
    // Touching a wall: the channel reaches the vertical wall, or the outermost occupied cell of
    // the row (the wall of a hopper, which the discs line).
    const bool touch_l = xl <= wall_left + f.cell || il <= occ_l;
    const bool touch_r = xr >= wall_right - f.cell || ir >= occ_r;
    if (std::isnan(c.transition_height) && touch_l && touch_r)
      c.transition_height = f.z0 + iz * f.cell;  // lower edge of the first wall-to-wall row
  }
  if (occupied > 0) {
    c.flowing_fraction = static_cast<double>(flowing) / static_cast<double>(occupied);
    c.stagnant_fraction = static_cast<double>(stagnant) / static_cast<double>(occupied);
  }
  c.flowing_area = static_cast<double>(flowing) * f.cell * f.cell;
  c.stagnant_area = static_cast<double>(stagnant) * f.cell * f.cell;
  return c;
}

// The centre line descends in a row when its downward speed exceeds 1% of the fastest
// centre-line descent of the field (relative_flow_channel).
double descent_floor(const VelocityField& f, int ic) {
  double fastest = 0.0;
  for (int iz = 0; iz < f.nz; ++iz)
    if (f.count[cell_index(f, ic, iz)] > 0.0) fastest = std::max(fastest, -f.vz[cell_index(f, ic, iz)]);
  return 0.01 * fastest;
}

}  // namespace

FlowChannel flow_channel(const VelocityField& f, double v, double wall_left, double wall_right) {
  FlowChannel c =
      channel_by(f, wall_left, wall_right, [&](int ix, int iz) { return f.speed[cell_index(f, ix, iz)] > v; });
  c.flowing_speed = v;
  return c;
}

FlowChannel relative_flow_channel(const VelocityField& f, double fraction, double wall_left, double wall_right) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw InputError("relative_flow_channel: the fraction of the centre line's descent must be in (0, 1]");
  const int ic = centre_column(f, wall_left, wall_right);
  const double floor = descent_floor(f, ic);
  FlowChannel c = channel_by(f, wall_left, wall_right, [&](int ix, int iz) {
    const std::size_t kc = cell_index(f, ic, iz);
    const double centre = f.count[kc] > 0.0 ? -f.vz[kc] : 0.0;
    return centre > floor && -f.vz[cell_index(f, ix, iz)] >= fraction * centre;
  });
  c.flowing_speed = std::numeric_limits<double>::quiet_NaN();
  c.fraction = fraction;
  return c;
}

DescentProfile descent_profile(const VelocityField& f, double wall_left, double wall_right) {
  DescentProfile d;
  const int ic = centre_column(f, wall_left, wall_right);
  const double floor = descent_floor(f, ic);
  for (int iz = 0; iz < f.nz; ++iz) {
    int occ_l = f.nx, occ_r = -1;
    for (int ix = 0; ix < f.nx; ++ix)
      if (f.count[cell_index(f, ix, iz)] > 0.0) {
        occ_l = std::min(occ_l, ix);
        occ_r = std::max(occ_r, ix);
      }
    const std::size_t kc = cell_index(f, ic, iz);
    if (occ_r <= occ_l || f.count[kc] <= 0.0) continue;
    const double centre = -f.vz[kc];
    const double wall = -0.5 * (f.vz[cell_index(f, occ_l, iz)] + f.vz[cell_index(f, occ_r, iz)]);
    d.z.push_back(f.zc(iz));
    d.centre.push_back(centre);
    d.wall.push_back(wall);
    d.ratio.push_back(centre > floor ? wall / centre : std::numeric_limits<double>::quiet_NaN());
  }
  return d;
}

}  // namespace silo::dem

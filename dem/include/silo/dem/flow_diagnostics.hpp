#pragma once
/// Flow diagnostics of a discharging silo (exercises 2 and 3, docs/benchmark.md): a coarse-grained
/// velocity field, flowing and stagnant zones, the flow-channel boundary and the effective
/// transition.
///
/// Velocity field: mass-weighted mean velocity of the discs whose centre lies in each square
/// cell of side `cell` (binning, the zeroth-order coarse graining of Goldhirsch 2010,
/// Granular Matter 12:239), and the solid fraction of the cell (disc areas by centre / cell area).
/// Flowing zone: cells whose mean speed exceeds `flowing_speed` (stated in the scene,
/// dem.discharge.flowing_speed); cells with discs but slower are stagnant; empty cells neither.
/// Channel boundary: in each row, the outermost flowing cells connected to the centre line
/// through flowing cells of that row. Effective transition (Jenike's "effective transition" of
/// funnel flow): the lowest row in which the channel spans the silo from wall to wall, i.e. its
/// outermost cells reach both vertical walls (within one cell) or the outermost occupied cells
/// of the row (the inclined walls of a hopper, which the discs line): 0 for mass flow; NaN when
/// no row does (pure funnel flow to the top, or no flow).
#include <cstdint>
#include <vector>

#include "silo/dem/particles.hpp"

namespace silo::dem {

struct VelocityField {
  double x0 = 0, z0 = 0, cell = 0.2;  ///< lower-left corner and cell side, m
  int nx = 0, nz = 0;
  /// Row-major (k = iz * nx + ix): mean velocity (m/s), speed |v| of the mean (m/s), solid
  /// fraction, disc count.
  std::vector<double> vx, vz, speed, solid_fraction, count;
  double xc(int ix) const { return x0 + (ix + 0.5) * cell; }
  double zc(int iz) const { return z0 + (iz + 0.5) * cell; }
};

/// Binned field over [x0, x0 + nx cell] x [z0, z0 + nz cell]; discs outside are ignored.
VelocityField velocity_field(const Particles& p, double x0, double z0, double cell, int nx, int nz);

struct FlowChannel {
  double flowing_speed = 0.05;          ///< criterion, m/s (NaN for the relative channel)
  double fraction = 0.0;                ///< relative criterion (relative_flow_channel; 0 for the absolute one)
  std::vector<double> z;                ///< row centres that hold discs, m
  std::vector<double> x_left, x_right;  ///< outer edges of the channel (cell edges), m; equal when no flow in the row
  std::vector<double> flowing;          ///< 1 if the row has flowing cells on the centre line
  double transition_height = 0.0;       ///< effective transition, m (NaN: none)
  double flowing_fraction = 0.0;        ///< flowing cells / cells with discs
  double stagnant_fraction = 0.0;       ///< stagnant cells / cells with discs
  double flowing_area = 0.0;            ///< area of the flowing cells, m^2 per m (typical 50 for exercise 2)
  double stagnant_area = 0.0;           ///< area of the stagnant cells (discs, not flowing), m^2 per m
};

/// The column of cells holding the centre line, midway between the walls at `wall_left` and
/// `wall_right` (m), clamped to the grid.
int centre_column(const VelocityField& f, double wall_left, double wall_right);

/// `wall_left`, `wall_right`: x of the vertical walls (m); a channel touches a wall when its
/// edge lies within one cell of it.
FlowChannel flow_channel(const VelocityField& f, double flowing_speed, double wall_left, double wall_right);

/// The flow channel by a criterion without an absolute speed: a cell flows when it descends at
/// least `fraction` times as fast as its row's centre line. A whole column that descends (mass
/// flow, or the descending block of a flat-bottomed silo) then flows from wall to wall however
/// slowly it moves, and a channel is a channel at any discharge rate; an absolute speed calls
/// every slowly creeping cell stagnant and every fast one flowing. A row whose centre line does
/// not descend (a downward speed at most 1% of the field's fastest centre-line descent: the
/// outlet jet sets the scale) has no channel. The edges, the transition and the fractions are
/// defined as for flow_channel.
FlowChannel relative_flow_channel(const VelocityField& f, double fraction, double wall_left, double wall_right);

/// Descent at the walls against the centre line, row by row: the distinction of mass flow
/// (the wall layer descends with the core: ratio near 1) from funnel flow (the wall layer rests:
/// ratio near 0) that the benchmark asks for (docs/benchmark.md), read from the field itself.
struct DescentProfile {
  std::vector<double> z;       ///< row centres whose centre-line cell and wall cells hold discs, m
  std::vector<double> centre;  ///< downward speed of the centre-line cell, m/s
  std::vector<double> wall;    ///< mean downward speed of the row's outermost occupied cells, m/s
  std::vector<double> ratio;   ///< wall / centre; NaN where the centre line does not descend (as above)
};
DescentProfile descent_profile(const VelocityField& f, double wall_left, double wall_right);

}  // namespace silo::dem

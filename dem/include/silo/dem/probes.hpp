#pragma once
/// Probes of a filled silo (docs/benchmark.md "What every run reports"): wall pressure and shear
/// profiles (moving average over a number of wall contacts, and coarse-grained traction with a
/// Gaussian kernel), the top surface and angle of repose, bulk unit weight and porosity, and
/// the vertical equilibrium of the whole fill. Each reads the engine's state; nothing runs in
/// the time loop.
#include <string>
#include <vector>

#include "silo/core/wall_profile.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

/// Forces of the particles on one wall line, ordered along it.
struct WallForces {
  WallTag tag = WallTag::kLeft;
  std::vector<double> s;       ///< position along the wall from its lower end, m
  std::vector<double> z;       ///< height of the contact, m
  std::vector<double> normal;  ///< force into the wall, N per m
  std::vector<double> shear;   ///< force along the wall, positive downward (the solid drags it down), N per m
  double origin_x = 0, origin_y = 0, dir_x = 0, dir_y = 1;  ///< lower end and unit direction upward
  double length = 0.0;                                      ///< m
};

/// What the probes read of a DEM state, whichever engine computed it (the built-in Engine, or
/// LAMMPS' dumps read back by workflows/src/run_lammps.cpp): the discs, the walls and the
/// contacts of the discs with the walls (force of the particle on the wall). The particles and
/// walls are borrowed and must outlive the state.
struct ProbeState {
  const Particles* particles = nullptr;
  const std::vector<WallSegment>* walls = nullptr;
  std::vector<WallContact> contacts;
  double gravity = 9.81;  ///< m/s^2 along -y
};
/// The engine's current state (its wall contacts are computed once here).
ProbeState probe_state(const Engine& eng);

/// Contacts on the segments tagged `tag` (the first such segment defines the line).
WallForces wall_forces(const ProbeState& state, WallTag tag);
WallForces wall_forces(const Engine& eng, WallTag tag);

/// Time average of several snapshots of one wall: all their contacts, each force divided by the
/// number of snapshots, ordered along the wall (for the coarse-grained traction, which is linear
/// in the forces; the moving average is averaged profile by profile, see average_profiles).
WallForces merge_snapshots(const std::vector<WallForces>& snapshots);

/// Moving average over `count` consecutive contacts (the benchmark's measure): each window's
/// summed force divided by the wall length the contacts stand for (from midway to the contact
/// below the window to midway to the one above), at the window's mean height. Pa.
WallPressureProfile moving_average_profile(const WallForces& w, int count, const std::string& label);

/// Coarse-grained traction t(s) = sum_c f_c phi(s - s_c) (interaction force density at the
/// contact points, Weinhart et al. 2012, Granular Matter 14), with a Gaussian phi of standard
/// deviation `width`, cut at 3 width, divided by the part of the kernel that lies on the wall
/// (so that the ends of the wall are not under-read). Evaluated at points `spacing` apart. Pa.
WallPressureProfile coarse_grained_profile(const WallForces& w, double width, double spacing, const std::string& label);

/// Mean of several profiles at the heights z, each linearly interpolated; heights outside any
/// profile's range are dropped.
WallPressureProfile average_profiles(const std::vector<double>& z, const std::vector<WallPressureProfile>& ps,
                                     const std::string& label);

/// Mean of two profiles at the heights z, each linearly interpolated; heights outside either
/// profile's range are dropped.
WallPressureProfile mean_profile(const std::vector<double>& z, const WallPressureProfile& a,
                                 const WallPressureProfile& b, const std::string& label);

/// Mean vertical stress of the horizontal slice at each height z, from the equilibrium of the
/// material above it (the slice method, not a coarse-grained stress field):
///   sigma_v(z) W = (weight of the discs whose centre is above z) - (vertical wall support above z),
/// using the wall forces given (time-averaged), for a vertical-walled section of width W. Pa.
std::vector<double> slice_vertical_stress(const Particles& p, double gravity, double width,
                                          const std::vector<const WallForces*>& walls, const std::vector<double>& z);

struct SurfaceProfile {
  std::vector<double> x, z;                    ///< bin centres and top of the highest disc in each bin, m
  double mean_height = 0.0;                    ///< H0, m
  double slope_left = 0.0, slope_right = 0.0;  ///< dz/dx of the line fits
  /// Mean of the two side slopes as an angle, degrees, positive for a convex heap:
  /// (atan(slope_left) - atan(slope_right)) / 2. Fitted between 2 bins from the wall and 0.1 W
  /// from the centre line, on each side.
  double repose_deg = 0.0;
};

SurfaceProfile surface_profile(const Particles& p, double width, double bin);

struct EquilibriumCheck {
  double weight = 0.0;        ///< sum m g, N per m
  double base_force = 0.0;    ///< vertical force on base and gate, N per m
  double wall_force = 0.0;    ///< vertical force on vertical and hopper walls, N per m
  double error = 0.0;         ///< |weight - base - wall| / weight
  double base_to_wall = 0.0;  ///< base_force / wall_force
  /// Sum of the net forces on the particles (weight included), N per m: the part of the
  /// imbalance that is inertia (m a); weight - base - wall + net = 0 up to round-off.
  double net_force = 0.0;
};

EquilibriumCheck vertical_equilibrium(const ProbeState& state);
EquilibriumCheck vertical_equilibrium(const Engine& eng);
/// Mean of several checks (forces averaged first, then error and ratio): contact forces of a
/// settled packing oscillate at the contact frequency, and the inertia of those oscillations
/// averages out over a window much longer than the contact duration.
EquilibriumCheck average(const std::vector<EquilibriumCheck>& checks);

}  // namespace silo::dem

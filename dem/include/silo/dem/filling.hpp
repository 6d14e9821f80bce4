#pragma once
/// Central-chute filling (docs/benchmark.md "DEM filling"): particles enter through a feed-hopper
/// slot centred above the silo, at a stated height and feed rate, and fall freely; the run then
/// waits until the kinetic energy has decayed.
///
/// The feed hopper: two straight walls (tag kFeed, two-sided) rise from the slot edges, outward at
/// `hopper_angle_deg` from the vertical, to `hopper_height` above the slot (hopper_height = 0: the
/// slot alone, without walls). Every batch interval dt_b = band / v_in, a band of height `band`
/// just above the slot, inside the hopper, is filled with new discs moving down at v_in, placed at
/// random without overlap over the slot's width (the hopper walls are then at least a radius
/// away, and the stream needs no convergence that could arch in a narrow slot); the previous
/// batch has left the band by then (it moved at least v_in dt_b = band). The walls keep every
/// disc that a collision in the stream, or a rebound from a heap that has reached the slot,
/// throws sideways inside the feed hopper, so the stream leaves through the slot. The mass per
/// batch is feed_rate dt_b; what cannot be placed is carried over to the next batch (the log
/// says so, and the summary reports the achieved rate).
///
/// Settling criterion: after the last particle entered and at least `min_settle_time` later, the
/// mean kinetic energy per particle is below ke_fraction * m_mean g d_mean (evaluated every
/// check_interval seconds). A run that does not meet it by max_time stops and says so.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <vector>

#include "silo/core/random.hpp"
#include "silo/dem/engine.hpp"

namespace silo::dem {

struct FillOptions {
  double slot_centre = 0.0;        ///< x of the slot centre, m
  double slot_width = 1.5;         ///< m; 0.3 W in the benchmark
  double slot_height = 25.0;       ///< z of the slot, m; default: top of the silo walls
  double band_height = 0.4;        ///< m; a few particle diameters
  double inlet_speed = 2.0;        ///< downward speed of the particles entering, m/s
  double feed_rate = 0.0;          ///< kg/s per m; 0 = as fast as the slot allows
  double hopper_height = 0.0;      ///< feed hopper walls' height above the slot, m (0: no walls); >= band
  double hopper_angle_deg = 30.0;  ///< feed hopper walls' angle from the vertical, degrees, [0, 75]
  double density = 1607.0;         ///< kg/m^3
  std::vector<double> diameters;   ///< the particles to feed, in order
  std::uint64_t seed = 1;
  double ke_fraction = 1e-4;       ///< settling threshold, see above
  double check_interval = 0.02;    ///< s
  double min_settle_time = 0.5;    ///< s after the last insertion
  double max_time = 200.0;         ///< s of simulated time, filling included
  int attempts_per_particle = 40;  ///< random placements tried before a particle waits
  /// Called after every feed batch and every settling check (series, snapshots); may be empty.
  std::function<void(const Engine&)> observer;
};

struct FillSummary {
  std::int64_t inserted = 0;
  double fill_time = 0.0;    ///< s, when the last particle entered
  double settle_time = 0.0;  ///< s, when the criterion was met (or max_time)
  bool settled = false;
  double ke_per_particle = 0.0;     ///< J per m at the end
  double ke_threshold = 0.0;        ///< J per m
  double achieved_feed_rate = 0.0;  ///< kg/s per m over the filling
};

/// The feed band over the slot, where each batch's discs are placed.
struct FeedBand {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  ///< m
};
FeedBand feed_band(const FillOptions& options);

/// A disc in or near the band that a new one must not overlap.
struct BandDisc {
  double x = 0, y = 0, r = 0;
};

/// Up to `attempts` random centres for a disc of radius r inside the band, the first that
/// overlaps none of `near`; false if none did (the disc waits for the next batch). Both engines
/// place their feed with it (fill_and_settle, and the LAMMPS feed of lammps_feed.hpp).
bool place_in_band(Random& rng, const FeedBand& band, double r, int attempts, const std::vector<BandDisc>& near,
                   double& x, double& y);

/// Steps between feed batches: the band's height at the inlet speed, at least one.
std::int64_t feed_batch_steps(const FillOptions& options, double dt);

/// Seed of the feed's generator for a run seed (one stream for the placements).
std::uint64_t feed_seed(std::uint64_t seed);

/// Throws InputError for a slot or band that cannot hold the largest particle. Adds the feed
/// hopper walls (if hopper_height > 0 and the engine has none yet) to the engine's walls, where
/// they stay.
FillSummary fill_and_settle(Engine& engine, const FillOptions& options, std::ostream* log);

}  // namespace silo::dem

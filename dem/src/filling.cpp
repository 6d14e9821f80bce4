#include "silo/dem/filling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"

namespace silo::dem {

FeedBand feed_band(const FillOptions& o) {
  return {o.slot_centre - 0.5 * o.slot_width, o.slot_centre + 0.5 * o.slot_width, o.slot_height,
          o.slot_height + o.band_height};
}

bool place_in_band(Random& rng, const FeedBand& band, double r, int attempts, const std::vector<BandDisc>& near,
                   double& x, double& y) {
  for (int a = 0; a < attempts; ++a) {
    x = rng.uniform(band.x_lo + r, band.x_hi - r);
    y = rng.uniform(band.y_lo + r, band.y_hi - r);
    bool free = true;
    for (const BandDisc& k : near) {
      const double dx = k.x - x, dy = k.y - y, rs = k.r + r;
      if (dx * dx + dy * dy < rs * rs) {
        free = false;
        break;
      }
    }
    if (free) return true;
  }
  return false;
}

std::int64_t feed_batch_steps(const FillOptions& o, double dt) {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(o.band_height / o.inlet_speed / dt)));
}

std::uint64_t feed_seed(std::uint64_t seed) { return seed ^ 0x5EEDF11ULL; }

FillSummary fill_and_settle(Engine& eng, const FillOptions& o, std::ostream* log) {
  FillSummary sum;
  if (o.diameters.empty()) return sum;
  const double dmax = *std::max_element(o.diameters.begin(), o.diameters.end());
  double dmean = 0.0;
  for (double d : o.diameters) dmean += d;
  dmean /= static_cast<double>(o.diameters.size());
  if (o.slot_width <= dmax)
    throw InputError("dem.fill.slot_fraction gives a slot of " + std::to_string(o.slot_width) +
                     " m: allowed wider than the largest particle, " + std::to_string(dmax) + " m");
  if (o.band_height <= dmax)
    throw InputError("dem.fill.band_height = " + std::to_string(o.band_height) +
                     " m: allowed taller than the largest particle, " + std::to_string(dmax) + " m");
  if (!(o.inlet_speed > 0.0)) throw InputError("dem.fill.inlet_speed must be > 0 m/s");
  if (o.hopper_height > 0.0) {
    if (o.hopper_height < o.band_height)
      throw InputError("dem.fill.feed_hopper_height = " + std::to_string(o.hopper_height) +
                       " m: allowed at least dem.fill.band_height = " + std::to_string(o.band_height) + " m");
    const auto& existing = eng.walls();
    const bool has_feed =
        std::any_of(existing.begin(), existing.end(), [](const WallSegment& w) { return w.tag == WallTag::kFeed; });
    if (!has_feed) {
      const auto feed =
          build_feed_hopper_walls(o.slot_centre, o.slot_width, o.slot_height, o.hopper_height, o.hopper_angle_deg);
      auto& walls = eng.mutable_walls();
      walls.insert(walls.end(), feed.begin(), feed.end());
      if (log)
        *log << "dem fill: feed hopper walls from (" << feed[0].ax << ", " << feed[0].ay << ") to (" << feed[0].bx
             << ", " << feed[0].by << ") and from (" << feed[1].ax << ", " << feed[1].ay << ") to (" << feed[1].bx
             << ", " << feed[1].by << ") m; discs enter over the slot's width\n";
    }
  }

  const double dt = eng.config().dt, g = eng.config().gravity;
  const std::int64_t batch_steps = feed_batch_steps(o, dt);
  const std::int64_t check_steps =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::round(o.check_interval / dt)));
  const double m_mean = o.density * std::numbers::pi * dmean * dmean / 4.0;
  sum.ke_threshold = o.ke_fraction * m_mean * g * dmean;
  eng.reserve(o.diameters.size());

  Random rng(feed_seed(o.seed));
  std::size_t next = 0;
  double budget = 0.0;  // kg per m allowed but not yet placed
  const FeedBand band = feed_band(o);
  const double y_lo = band.y_lo;
  std::vector<BandDisc> near;  // particles that reach into the band
  bool warned_rate = false;
  const std::int64_t max_steps = static_cast<std::int64_t>(o.max_time / dt);

  while (next < o.diameters.size()) {
    if (eng.step() >= max_steps) break;
    // One batch.
    budget += o.feed_rate > 0.0 ? o.feed_rate * static_cast<double>(batch_steps) * dt : 1e300;
    near.clear();
    const auto& p = eng.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] + p.r[i] > y_lo - dmax) near.push_back({p.x[i], p.y[i], p.r[i]});
    while (next < o.diameters.size()) {
      const double d = o.diameters[next], r = 0.5 * d;
      const double m = o.density * std::numbers::pi * r * r;
      if (m > budget) break;
      double x = 0, y = 0;
      if (!place_in_band(rng, band, r, o.attempts_per_particle, near, x, y))
        break;  // the band is full: the rest waits for the next batch
      eng.add_particle(x, y, d, o.density, 0.0, -o.inlet_speed);
      near.push_back({x, y, r});
      budget -= m;
      ++next;
    }
    if (o.feed_rate > 0.0 && budget > 2.0 * o.feed_rate * static_cast<double>(batch_steps) * dt && !warned_rate &&
        log) {
      *log << "dem fill: the slot cannot pass the feed rate " << o.feed_rate << " kg/s/m at inlet speed "
           << o.inlet_speed << " m/s; the rate is limited by the slot\n";
      warned_rate = true;
    }
    if (o.feed_rate <= 0.0) budget = 0.0;
    eng.run(batch_steps);
    if (o.observer) o.observer(eng);
    if (log && (next == o.diameters.size() || (eng.step() / batch_steps) % 100 == 0))
      *log << "dem fill: t = " << eng.time() << " s, " << next << " of " << o.diameters.size()
           << " particles in, largest overlap so far " << eng.largest_overlap_fraction() << " d\n";
  }
  sum.inserted = static_cast<std::int64_t>(next);
  sum.fill_time = eng.time();
  double mass = 0.0;
  for (double mm : eng.particles().m) mass += mm;
  sum.achieved_feed_rate = sum.fill_time > 0 ? mass / sum.fill_time : 0.0;

  const double t_fill = eng.time();
  while (eng.step() < max_steps) {
    eng.run(check_steps);
    if (o.observer) o.observer(eng);
    const double ke = eng.kinetic_energy() / static_cast<double>(eng.particles().size());
    sum.ke_per_particle = ke;
    if (eng.time() - t_fill >= o.min_settle_time && ke < sum.ke_threshold && next == o.diameters.size()) {
      sum.settled = true;
      break;
    }
  }
  sum.settle_time = eng.time();
  sum.ke_per_particle = eng.kinetic_energy() / static_cast<double>(std::max<std::size_t>(1, eng.particles().size()));
  if (log)
    *log << "dem fill: " << (sum.settled ? "settled" : "NOT settled") << " at t = " << sum.settle_time
         << " s: kinetic energy per particle " << sum.ke_per_particle << " J/m (threshold " << sum.ke_threshold
         << ")\n";
  return sum;
}

}  // namespace silo::dem

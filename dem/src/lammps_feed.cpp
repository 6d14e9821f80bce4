#include "silo/dem/lammps_feed.hpp"

#include <numbers>

namespace silo::dem {

FeedSchedule feed_schedule(const FillOptions& o, double dt) {
  FeedSchedule s;
  s.batch_steps = feed_batch_steps(o, dt);
  const FeedBand band = feed_band(o);
  const std::int64_t max_steps = static_cast<std::int64_t>(o.max_time / dt);
  const double batch_mass = o.feed_rate * static_cast<double>(s.batch_steps) * dt;
  Random rng(feed_seed(o.seed));
  std::size_t next = 0;
  double budget = 0.0;  // kg per m allowed but not yet placed, as fill_and_settle keeps it
  std::vector<BandDisc> near;
  for (std::int64_t step = 0; next < o.diameters.size() && step < max_steps; step += s.batch_steps) {
    budget += o.feed_rate > 0.0 ? batch_mass : 1e300;
    near.clear();
    std::vector<FedDisc> batch;
    while (next < o.diameters.size()) {
      const double d = o.diameters[next], r = 0.5 * d;
      const double m = o.density * std::numbers::pi * r * r;
      if (m > budget) break;
      double x = 0, y = 0;
      if (!place_in_band(rng, band, r, o.attempts_per_particle, near, x, y)) break;
      near.push_back({x, y, r});
      batch.push_back({x, y, d});
      budget -= m;
      ++next;
    }
    if (o.feed_rate <= 0.0) budget = 0.0;
    s.batches.push_back(std::move(batch));
  }
  s.placed = static_cast<std::int64_t>(next);
  return s;
}

}  // namespace silo::dem

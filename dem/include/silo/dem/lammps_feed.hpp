#pragma once
/// The central-chute feed of a DEM silo scene (filling.hpp) as a schedule of batches, for an
/// engine that cannot call back into silo between batches (LAMMPS): every batch interval a band
/// over the slot receives the discs the feed rate allows, placed by the same generator and rule
/// as fill_and_settle places them (place_in_band, with the same seed and diameters).
///
/// fill_and_settle also keeps a new disc off the discs that are still in the band when the batch
/// starts. The stream has left the band by then (a disc entering at the inlet speed has moved at
/// least one band height in one batch interval, filling.hpp), so in a free stream the two
/// placements are the same draws; they part only where a disc thrown back up by a collision sits
/// in the band, which the schedule cannot see.
#include <cstdint>
#include <vector>

#include "silo/dem/filling.hpp"

namespace silo::dem {

struct FedDisc {
  double x = 0, y = 0, d = 0;  ///< centre and diameter, m
};

struct FeedSchedule {
  std::int64_t batch_steps = 1;               ///< steps between batches (feed_batch_steps)
  std::vector<std::vector<FedDisc>> batches;  ///< in order; a batch may be empty (the rate's budget)
  std::int64_t placed = 0;                    ///< discs in all batches
};

/// The batches of `options.diameters` until all are placed or options.max_time is reached.
FeedSchedule feed_schedule(const FillOptions& options, double dt);

}  // namespace silo::dem

#include "silo/core/outlet_offset.hpp"

#include <fmt/format.h>

namespace silo {

std::string outlet_offset_violation(double offset, double width, double outlet_width, bool hopper) {
  const double limit = 0.5 * (width - outlet_width);
  // The relative slack lets an outlet flush with the wall (e = (W - B)/2 computed in floating
  // point from a design's e_o / d_c) through over a flat base.
  const bool beyond = offset > limit * (1.0 + 1e-12) || (hopper && offset >= limit);
  if (offset >= 0.0 && !beyond) return {};
  return fmt::format(
      "0 <= outlet_offset {} (geometry.width - geometry.outlet_width)/2 = {:.6g} m (the outlet must lie "
      "within the base{})",
      hopper ? "<" : "<=", limit, hopper ? "; a hopper wall needs a run > 0" : "");
}

}  // namespace silo

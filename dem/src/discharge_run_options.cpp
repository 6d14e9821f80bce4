#include "silo/dem/discharge_run_options.hpp"

#include <algorithm>
#include <limits>

namespace silo::dem {

DischargeRunOptions discharge_run_options(const Scene& scene, const SiloGeometry& silo) {
  DischargeRunOptions o;
  o.enabled = scene.boolean("dem.discharge.enabled");
  DischargeOptions& d = o.process;
  d.outlet_width = silo.outlet_width;
  d.removal_depth = scene.number("dem.discharge.removal_depth");
  d.max_time = scene.number("dem.discharge.max_time");
  d.sample_interval = scene.number("dem.discharge.sample_interval");
  d.stall_time = scene.number("dem.discharge.stall_time");
  if (!scene.boolean("dem.discharge.stop_on_jam")) d.stall_time = std::numeric_limits<double>::infinity();
  o.flowing_speed = scene.number("dem.discharge.flowing_speed");
  o.channel_fraction = scene.number("dem.discharge.channel_fraction");
  o.cell = scene.number("dem.discharge.cell");
  o.profile_window = scene.number("dem.discharge.profile_window");
  o.rate_window = scene.number("dem.discharge.rate_window");
  o.instants = scene.number_list("dem.discharge.instants");
  std::sort(o.instants.begin(), o.instants.end());
  if (!o.enabled) return o;  // the keys of a discharge that does not run are not checked
  if (!(silo.outlet_width > 0.0))
    throw scene.error("geometry.outlet_width", "an outlet width > 0 m for a discharge (dem.discharge.enabled)");
  for (double t : o.instants)
    if (!(t >= 0.0)) throw scene.error("dem.discharge.instants", "times >= 0 s");
  return o;
}

}  // namespace silo::dem

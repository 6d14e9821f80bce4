#include "silo/dem/discharge_schema.hpp"

namespace silo::dem {

void add_discharge_schema(Schema& s) {
  using D = Dimension;
  s.declare({
      boolean_key("dem.discharge.enabled", false,
                  "after the filled-state probes, open the outlet gate (t = 0) and discharge"),
      number_key("dem.discharge.max_time", 8.0, D::kTime, "(0, 1e4]",
                 "discharge duration after the gate opens, s (the benchmark's 8 s; the run also stops when "
                 "the flow stops)"),
      number_key("dem.discharge.removal_depth", 1.0, D::kLength, "(0, inf)",
                 "discs whose centre falls this far below the outlet are removed and counted, m"),
      number_key("dem.discharge.sample_interval", 0.01, D::kTime, "(0, 1]",
                 "interval of removal, series samples and field checks, s"),
      number_key("dem.discharge.stall_time", 1.0, D::kTime, "(0, inf)",
                 "no disc leaving or falling below the outlet for this long means the flow has stopped: "
                 "jammed if discs remain above the opening (an arch), drained otherwise, s (at least "
                 "sample_interval + sqrt(2 d_max / g))"),
      number_key("dem.discharge.flowing_speed", 0.05, D::kVelocity, "(0, inf)",
                 "a cell of the velocity field flows when its mean speed exceeds this, else it is stagnant, m/s"),
      number_key("dem.discharge.channel_fraction", 0.5, D::kNone, "(0, 1]",
                 "the relative flow channel (dem/flow_diagnostics.hpp): a cell flows when it descends at least this "
                 "fraction of its row's centre-line speed; no absolute speed, so a slowly descending column counts "
                 "as flowing and the effective transition does not hinge on the discharge rate"),
      number_key("dem.discharge.cell", 0.2, D::kLength, "(0, inf)",
                 "cell side of the coarse-grained velocity field, m (about 2 mean diameters)"),
      number_list_key("dem.discharge.instants", std::vector<double>{0.2, 1.0, 2.0, 4.0, 8.0}, "(-inf, inf)",
                      "times after the gate opens at which fields and wall pressure profiles are taken, s "
                      "(the benchmark's 0.2, 1, 2, 4, 8 s; t = 0 is the filled state)"),
      number_key("dem.discharge.profile_window", 0.1, D::kTime, "(0, inf)",
                 "wall pressure and velocity at an instant t are averaged over the samples in [t, t + window), s"),
      number_key("dem.discharge.rate_window", 0.2, D::kTime, "(0, inf)",
                 "the flow-rate series is the removed mass over the last rate_window, s"),
      boolean_key("dem.discharge.stop_on_jam", true,
                  "stop when the outlet jams (jammed = 1 in the result); false: go on to max_time"),
  });
}

}  // namespace silo::dem

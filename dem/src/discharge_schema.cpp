#include "silo/dem/discharge_schema.hpp"

namespace silo::dem {

void add_discharge_schema(Schema& s) {
  using D = Dimension;
  s.boolean("dem.discharge.enabled", false)
      .help("after the filled-state probes, open the outlet gate (t = 0) and discharge");
  s.number("dem.discharge.max_time", 8.0)
      .unit(D::kTime)
      .positive()
      .max(1e4)
      .help(
          "discharge duration after the gate opens, s (the benchmark's 8 s; the run also stops when "
          "the flow stops)");
  s.number("dem.discharge.removal_depth", 1.0)
      .unit(D::kLength)
      .positive()
      .help("discs whose centre falls this far below the outlet are removed and counted, m");
  s.number("dem.discharge.sample_interval", 0.01)
      .unit(D::kTime)
      .positive()
      .max(1)
      .help("interval of removal, series samples and field checks, s");
  s.number("dem.discharge.stall_time", 1.0)
      .unit(D::kTime)
      .positive()
      .help(
          "no disc leaving or falling below the outlet for this long means the flow has stopped: "
          "jammed if discs remain above the opening (an arch), drained otherwise, s (at least "
          "sample_interval + sqrt(2 d_max / g))");
  s.number("dem.discharge.flowing_speed", 0.05)
      .unit(D::kVelocity)
      .positive()
      .help("a cell of the velocity field flows when its mean speed exceeds this, else it is stagnant, m/s");
  s.number("dem.discharge.channel_fraction", 0.5)
      .positive()
      .max(1)
      .help(
          "the relative flow channel (dem/flow_diagnostics.hpp): a cell flows when it descends at least this "
          "fraction of its row's centre-line speed; no absolute speed, so a slowly descending column counts as "
          "flowing and the effective transition does not hinge on the discharge rate");
  s.number("dem.discharge.cell", 0.2)
      .unit(D::kLength)
      .positive()
      .help("cell side of the coarse-grained velocity field, m (about 2 mean diameters)");
  s.number_list("dem.discharge.instants", std::vector<double>{0.2, 1.0, 2.0, 4.0, 8.0})
      .help(
          "times after the gate opens at which fields and wall pressure profiles are taken, s "
          "(the benchmark's 0.2, 1, 2, 4, 8 s; t = 0 is the filled state)");
  s.number("dem.discharge.profile_window", 0.1)
      .unit(D::kTime)
      .positive()
      .help("wall pressure and velocity at an instant t are averaged over the samples in [t, t + window), s");
  s.number("dem.discharge.rate_window", 0.2)
      .unit(D::kTime)
      .positive()
      .help("the flow-rate series is the removed mass over the last rate_window, s");
  s.boolean("dem.discharge.stop_on_jam", true)
      .help("stop when the outlet jams (jammed = 1 in the result); false: go on to max_time");
}

}  // namespace silo::dem

#pragma once
// The report instants of a dynamic discharge (fem/dynamic_discharge.hpp): the instant t is the
// mean of the converged states at the time steps in [t, t + window), as the DEM discharge's
// instants average their samples (dem.discharge.profile_window); t = 0 is the filled state
// itself. A window that would pass the end of the run takes the states up to the end.
// Internal to fem/.
#include <functional>
#include <vector>

#include "silo/fem/dynamic_discharge.hpp"

namespace silo::fem {

class InstantRecorder {
 public:
  explicit InstantRecorder(const DynamicDischargeOptions& d);

  // The times the steps must land on: each report time within the run and its window's end,
  // the end of the opening and the end of the run, sorted, each once.
  std::vector<double> landing_times() const;

  // The converged state at time t: windows ending at t are closed (t itself excluded), those
  // starting at t opened, and the state added to every open window. `state` is called only
  // when some window needs it. Returns true when the discharge instant (discharged_instant)
  // opens at t, so that the caller reads the flow of this state.
  bool sample(double t, double outlet_drop, const std::function<FillResult()>& state);

  // Closes the windows still open (the run ended or stopped at t_reached), each with the
  // states it has.
  void close_all(double t_reached);

  // The instants closed so far, in time order.
  std::vector<DynamicInstant>& instants() { return done_; }
  // Index in instants() of the discharge instant once closed, else -1.
  int discharge_index() const { return discharge_index_; }

 private:
  struct Open {
    DynamicInstant ins;
    double until = 0.0;
    int samples = 0;
    bool discharge = false;
  };
  void close(Open& w);

  DynamicDischargeOptions d_;
  double t_discharge_;
  std::vector<double> starts_;  // report times within the run, sorted
  std::size_t next_ = 0;        // the next report time to open
  std::vector<Open> open_;
  std::vector<DynamicInstant> done_;
  int discharge_index_ = -1;
};

// The instant the quasi-static readers take as "the discharge": t = 1 s if the run reports it
// (the benchmark's discharge instant), else the last report time within the run.
double discharged_instant(const DynamicDischargeOptions& d);

}  // namespace silo::fem

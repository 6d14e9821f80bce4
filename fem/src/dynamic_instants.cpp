#include "dynamic_instants.hpp"

#include <algorithm>
#include <cmath>

namespace silo::fem {
namespace {

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b)); }

// The sums of a window: wall tractions, element stresses, displacements and support forces.
void add_to(FillResult& sum, const FillResult& s) {
  for (std::size_t k = 0; k < sum.wall.size() && k < s.wall.size(); ++k) {
    sum.wall[k].pressure += s.wall[k].pressure;
    sum.wall[k].shear += s.wall[k].shear;
  }
  for (std::size_t e = 0; e < sum.element_stress.size() && e < s.element_stress.size(); ++e)
    sum.element_stress[e] += s.element_stress[e];
  if (sum.displacement.size() == s.displacement.size()) sum.displacement += s.displacement;
  sum.base_force += s.base_force;
  sum.wall_force += s.wall_force;
  sum.equilibrium_error += s.equilibrium_error;
}

void divide(FillResult& sum, int n) {
  const double f = 1.0 / n;
  for (auto& w : sum.wall) {
    w.pressure *= f;
    w.shear *= f;
  }
  for (auto& s : sum.element_stress) s *= f;
  sum.displacement *= f;
  sum.base_force *= f;
  sum.wall_force *= f;
  sum.equilibrium_error *= f;
}

}  // namespace

double discharged_instant(const DynamicDischargeOptions& d) {
  double last = 0.0;
  for (double r : d.report_times) {
    if (same_time(r, 1.0) && r <= d.end_time) return 1.0;
    if (r <= d.end_time * (1.0 + 1e-12)) last = std::max(last, r);
  }
  return last;
}

InstantRecorder::InstantRecorder(const DynamicDischargeOptions& d) : d_(d), t_discharge_(discharged_instant(d)) {
  for (double r : d.report_times)
    if (r <= d.end_time * (1.0 + 1e-12)) starts_.push_back(std::min(r, d.end_time));
  std::sort(starts_.begin(), starts_.end());
  starts_.erase(std::unique(starts_.begin(), starts_.end(), same_time), starts_.end());
}

std::vector<double> InstantRecorder::landing_times() const {
  std::vector<double> t;
  for (double r : starts_) {
    if (r > 0.0) t.push_back(r);
    if (r > 0.0 && r + d_.profile_window < d_.end_time) t.push_back(r + d_.profile_window);
  }
  if (d_.t_open > 0.0 && d_.t_open < d_.end_time) t.push_back(d_.t_open);
  t.push_back(d_.end_time);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end(), same_time), t.end());
  return t;
}

void InstantRecorder::close(Open& w) {
  divide(w.ins.state, w.samples);
  w.ins.samples = w.samples;
  if (w.discharge) discharge_index_ = static_cast<int>(done_.size());
  done_.push_back(std::move(w.ins));
}

bool InstantRecorder::sample(double t, double outlet_drop, const std::function<FillResult()>& state) {
  // Windows [r, r + window) that end at t do not take t.
  for (auto it = open_.begin(); it != open_.end();) {
    if (t >= it->until - 1e-9 * (1.0 + it->until)) {
      close(*it);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  bool discharge_opens = false;
  while (next_ < starts_.size() && same_time(starts_[next_], t)) {
    Open w;
    w.ins.time = starts_[next_];
    w.ins.outlet_drop = outlet_drop;
    // t = 0 is the filled state; a zero window is the state at t alone.
    w.until = w.ins.time > 0.0 && d_.profile_window > 0.0 ? w.ins.time + d_.profile_window : w.ins.time;
    w.ins.window = w.until - w.ins.time;
    w.discharge = same_time(w.ins.time, t_discharge_);
    discharge_opens = discharge_opens || w.discharge;
    open_.push_back(std::move(w));
    ++next_;
  }
  if (open_.empty()) return discharge_opens;
  const FillResult s = state();
  for (auto& w : open_) {
    if (w.samples == 0)
      w.ins.state = s;
    else
      add_to(w.ins.state, s);
    ++w.samples;
  }
  // Zero-length windows (t = 0, or no averaging) hold the state at t alone.
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->until <= it->ins.time) {
      close(*it);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  return discharge_opens;
}

void InstantRecorder::close_all(double t_reached) {
  for (auto& w : open_) {
    w.ins.window = std::min(w.ins.window, t_reached - w.ins.time);
    close(w);
  }
  open_.clear();
}

}  // namespace silo::fem

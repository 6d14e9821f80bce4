#include "silo/dem/discharge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include "silo/core/error.hpp"

namespace silo::dem {

namespace {
constexpr double kPi = 3.141592653589793;
}  // namespace

std::int64_t particles_above_outlet(const Particles& p, double outlet_width) {
  std::int64_t c = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.x[i]) < 0.5 * outlet_width && p.y[i] > 0.0 && p.y[i] < 2.0 * outlet_width) ++c;
  return c;
}

double steady_flow_rate(const std::vector<double>& t, const std::vector<double>& m, const std::vector<double>& y) {
  if (t.empty() || t.size() != m.size() || t.size() != y.size()) return 0.0;
  const double mf = m.back();
  double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (m[k] >= 0.1 * mf && m[k] <= 0.6 * mf) {
      st += t[k];
      sy += y[k];
      stt += t[k] * t[k];
      sty += t[k] * y[k];
      n += 1;
    }
  const double den = n * stt - st * st;
  if (n < 3 || den <= 0) return t.back() > 0 ? y.back() / t.back() : 0.0;
  return (n * sty - st * sy) / den;
}

DischargeSummary discharge(Engine& eng, const DischargeOptions& o,
                           const std::function<void(const Engine&, const DischargeSample&)>& observer,
                           std::ostream* log) {
  if (!(o.outlet_width > 0.0)) throw InputError("discharge: the silo has no outlet (geometry.outlet_width = 0)");
  if (!(o.removal_depth > 0.0)) throw InputError("dem.discharge.removal_depth must be > 0 m");
  if (!(o.sample_interval > 0.0)) throw InputError("dem.discharge.sample_interval must be > 0 s");
  bool has_gate = false;
  std::vector<WallSegment>& walls = eng.mutable_walls();
  for (auto& s : walls)
    if (s.tag == WallTag::kGate) {
      s.active = false;
      has_gate = true;
    }
  // The walls that meet the gate end at the edge of the opening now: a round cap there, and
  // two-sided, because a disc falling past the edge has its centre below their line beside
  // them, which a one-sided wall would take for a disc that has tunnelled through it.
  for (const auto& gs : walls) {
    if (gs.tag != WallTag::kGate) continue;
    for (auto& s : walls) {
      if (s.tag == WallTag::kGate) continue;
      const auto at = [](double x, double y, double px, double py) { return std::hypot(x - px, y - py) < 1e-9; };
      const bool a_edge = at(s.ax, s.ay, gs.ax, gs.ay) || at(s.ax, s.ay, gs.bx, gs.by);
      const bool b_edge = at(s.bx, s.by, gs.ax, gs.ay) || at(s.bx, s.by, gs.bx, gs.by);
      if (!a_edge && !b_edge) continue;
      if (a_edge) s.cap_a = true;
      if (b_edge) s.cap_b = true;
      s.in_x = 0.0;
      s.in_y = 0.0;
    }
  }
  if (!has_gate) throw InputError("discharge: the silo walls have no outlet gate (geometry.outlet_width = 0)");
  // A disc resting at the outlet falls clear of it (its top below the outlet plane: two radii)
  // in sqrt(2 d / g) (free fall, s = g t^2 / 2); the first sample after that sees it. A stall
  // time shorter than that plus one sample would read a flow that has not started as a jam.
  double d_max = 0.0;
  for (double r : eng.particles().r) d_max = std::max(d_max, 2.0 * r);
  const double g = eng.config().gravity;
  const double t_clear = g > 0.0 ? std::sqrt(2.0 * d_max / g) : std::numeric_limits<double>::infinity();
  if (!(o.stall_time >= o.sample_interval + t_clear))
    throw InputError(fmt::format(
        "dem.discharge.stall_time = {} s is too short (allowed: at least dem.discharge.sample_interval + "
        "sqrt(2 d_max / g) = {} + {:.4g} = {:.4g} s, the time a disc at the outlet takes to fall clear of it, "
        "plus one sample; else a flow that has not started reads as a jam)",
        o.stall_time, o.sample_interval, t_clear, o.sample_interval + t_clear));
  DischargeSummary sum;
  sum.initial = static_cast<std::int64_t>(eng.particles().size());
  DischargeSample smp;
  smp.in_silo = sum.initial;
  if (observer) observer(eng, smp);
  const double dt = eng.config().dt;
  const auto every = std::max<std::int64_t>(1, std::llround(o.sample_interval / dt));
  const double t0 = eng.time();
  std::vector<char> gone;
  // The flow has stopped when no disc has left and none is in flight below the outlet for
  // stall_time: a disc wholly below the outlet plane (y + r < 0, below every wall) is falling to
  // the removal line, which it reaches only sqrt(2 removal_depth / g) after passing the outlet.
  double last_flow_time = 0.0;
  while (true) {
    eng.run(every);
    smp.t = eng.time() - t0;
    const Particles& p = eng.particles();
    gone.assign(p.size(), 0);
    std::size_t nrem = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] < -o.removal_depth) {
        gone[i] = 1;
        ++nrem;
        smp.removed_mass += p.m[i];
        smp.removed_solid_area += kPi * p.r[i] * p.r[i];
      }
    if (nrem > 0) {
      eng.remove_particles(gone);
      smp.removed += static_cast<std::int64_t>(nrem);
      sum.last_exit_time = smp.t;
    }
    smp.in_silo = static_cast<std::int64_t>(eng.particles().size());
    if (observer) observer(eng, smp);
    if (smp.in_silo == 0) break;
    bool in_flight = nrem > 0;
    for (std::size_t i = 0; i < p.size() && !in_flight; ++i) in_flight = p.y[i] + p.r[i] < 0.0;
    if (in_flight) last_flow_time = smp.t;
    if (smp.t - last_flow_time >= o.stall_time) {
      sum.stalled = true;
      sum.arch_particles = particles_above_outlet(eng.particles(), o.outlet_width);
      sum.jammed = sum.arch_particles > 0;
      break;
    }
    if (smp.t >= o.max_time - 0.5 * dt) break;
  }
  sum.removed = smp.removed;
  sum.remaining = smp.in_silo;
  sum.removed_mass = smp.removed_mass;
  sum.removed_solid_area = smp.removed_solid_area;
  sum.end_time = smp.t;
  if (log) {
    if (sum.jammed)
      *log << fmt::format(
          "dem: JAMMED: no disc left for {} s (dem.discharge.stall_time) with the outlet open; an arch "
          "holds {} discs above the opening of {} m; {} of {} discs left before; stopped at t = {:.3f} s\n",
          o.stall_time, sum.arch_particles, o.outlet_width, sum.removed, sum.initial, sum.end_time);
    else if (sum.stalled)
      *log << fmt::format("dem: discharge drained at t = {:.3f} s: {} of {} discs left, {} remain in stagnant heaps\n",
                          sum.end_time, sum.removed, sum.initial, sum.remaining);
    else
      *log << fmt::format("dem: discharge stopped at t = {:.3f} s: {} of {} discs left, {} remain\n", sum.end_time,
                          sum.removed, sum.initial, sum.remaining);
  }
  return sum;
}

}  // namespace silo::dem

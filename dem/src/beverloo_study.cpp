#include "silo/dem/beverloo_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>

#include "silo/core/error.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/probes.hpp"

namespace silo::dem {

BeverlooStudyOptions soft_rod_beverloo_study() {
  BeverlooStudyOptions o;
  o.engine.pp.kn = 1e5;
  o.engine.pp.ks = 1e4;
  o.engine.pp.mu = 0.43;
  o.engine.pp.cn = 47.0;
  o.engine.pw.kn = 1.5e5;
  o.engine.pw.ks = 1.5e4;
  o.engine.pw.mu = 0.33;
  o.engine.pw.cn = 120.0;
  o.sizes = {0.01, 0.05, 2.0};
  o.density = 1190.0;
  const double m_min = o.density * std::numbers::pi * std::pow(o.sizes.min_diameter(), 2) / 4.0;
  o.engine.dt = 0.15 * critical_time_step(o.engine, m_min, 0.5 * o.sizes.min_diameter());
  o.engine.skin = 0.3 * o.sizes.mean_diameter;
  o.engine.threads = 1;
  o.width = 0.3;
  return o;
}

BeverlooStudyResult run_beverloo_study(const BeverlooStudyOptions& o, std::ostream* log) {
  if (o.outlets.empty()) throw InputError("beverloo study: no outlet widths");
  SiloGeometry closed;
  closed.width = o.width;
  closed.height = o.height;
  Engine filler(o.engine, build_silo_walls(closed));
  FillOptions f;
  f.slot_width = 0.3 * o.width;
  f.slot_height = o.height;
  f.band_height = 4.0 * o.sizes.max_diameter();
  f.inlet_speed = 1.0;
  f.density = o.density;
  f.diameters = sample_diameters(o.sizes, o.count, o.seed);
  f.seed = o.seed;
  f.min_settle_time = 0.3;
  f.max_time = 60.0;
  const FillSummary fs = fill_and_settle(filler, f, nullptr);
  if (!fs.settled) throw RunError("beverloo study: the small silo did not settle within 60 s");
  BeverlooStudyResult r;
  const Particles& p = filler.particles();
  r.particles = static_cast<std::int64_t>(p.size());
  const SurfaceProfile surf = surface_profile(p, o.width, 2.0 * o.sizes.mean_diameter);
  double solid = 0.0, mass = 0.0, dsum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    solid += 3.141592653589793 * p.r[i] * p.r[i];
    mass += p.m[i];
    dsum += 2.0 * p.r[i];
  }
  r.bulk_density = mass / (o.width * surf.mean_height);
  r.mean_diameter = dsum / static_cast<double>(p.size());
  r.fit_options.bulk_density = r.bulk_density;
  r.fit_options.diameter = r.mean_diameter;
  r.fit_options.gravity = o.engine.gravity;
  if (log)
    *log << fmt::format("beverloo: {} discs filled to {:.3f} m, bulk density {:.1f} kg/m^3 (solid fraction {:.3f})\n",
                        r.particles, surf.mean_height, r.bulk_density, solid / (o.width * surf.mean_height));
  for (double b : o.outlets) {
    SiloGeometry g = closed;
    g.outlet_width = b;
    Engine eng(o.engine, build_silo_walls(g));
    eng.reserve(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      eng.add_particle(p.x[i], p.y[i], 2.0 * p.r[i], o.density, p.vx[i], p.vy[i]);
    DischargeOptions d;
    d.outlet_width = b;
    d.removal_depth = o.removal_depth;
    d.max_time = o.max_time;
    d.stall_time = o.stall_time;
    d.sample_interval = o.sample_interval;
    std::vector<double> t, m;
    const DischargeSummary s = discharge(
        eng, d,
        [&](const Engine&, const DischargeSample& smp) {
          t.push_back(smp.t);
          m.push_back(smp.removed_mass);
        },
        nullptr);
    BeverlooPoint pt;
    pt.outlet = b;
    pt.jammed = s.jammed;
    pt.removed = s.removed;
    pt.rate = s.jammed ? 0.0 : steady_flow_rate(t, m, m);
    r.points.push_back(pt);
    if (log)
      *log << fmt::format("beverloo: B = {:.4f} m = {:.2f} d: Q = {:.4g} kg/s/m ({} discs out{})\n", b,
                          b / r.mean_diameter, pt.rate, s.removed, s.jammed ? ", JAMMED" : "");
  }
  return r;
}

BeverlooFitResult fit_study(const BeverlooStudyResult& s) {
  std::vector<double> b, q;
  for (const auto& p : s.points)
    if (!p.jammed && p.rate > 0) {
      b.push_back(p.outlet);
      q.push_back(p.rate);
    }
  return fit_beverloo(b, q, s.fit_options);
}

double beverloo_band_sd(const BeverlooFitResult& f, const BeverlooFitOptions& o, double b) {
  // Q = C A (B - k d)^1.5, A = rho_b sqrt(g): dQ/dC = Q/C, dQ/dk = -1.5 C A d (B - k d)^0.5.
  const double a = o.bulk_density * std::sqrt(o.gravity);
  const double e = std::max(0.0, b - f.k * o.diameter);
  const double q = f.c * a * std::pow(e, 1.5);
  const double dqdc = f.c > 0 ? q / f.c : 0.0;
  const double dqdk = -1.5 * f.c * a * o.diameter * std::sqrt(e);
  const double var_par = dqdc * dqdc * f.c_se * f.c_se + dqdk * dqdk * f.k_se * f.k_se +
                         2.0 * dqdc * dqdk * f.correlation * f.c_se * f.k_se;
  return std::sqrt(f.rms * f.rms + std::max(0.0, var_par));
}

}  // namespace silo::dem

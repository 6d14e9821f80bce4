// What a discharge records and reduces (discharge_run_options.hpp, discharge_record.hpp), on
// cases computed by hand: the keys through the real parser, the porosity of the discs above
// the outlet, flow rates of a constant discharge, and an instant of discs moving at known
// velocities in a silo at rest otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "silo/core/error.hpp"
#include "silo/core/scene.hpp"
#include "silo/dem/dem_schema.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/dem/discharge_run_options.hpp"

namespace silo::dem {
namespace {

const Schema& schema() {
  static const Schema s = [] {
    Schema x;
    add_core_schema(x);
    add_dem_schema(x);
    return x;
  }();
  return s;
}

Scene discharge_scene(const std::string& discharge_keys) {
  return Scene::from_text(
      "[scene]\nkind = \"dem\"\nname = \"t\"\n[geometry]\nwidth = 5.0\nheight = 25.0\n"
      "[dem.discharge]\n" +
          discharge_keys,
      "t.toml", schema());
}

TEST(DischargeRunOptions, KeysReadSortedAndChecked) {
  SiloGeometry g;
  g.outlet_width = 0.5;
  const DischargeRunOptions d =
      discharge_run_options(discharge_scene("enabled = true\ninstants = [1.0, 0.2]\nmax_time = 3.0\ncell = 0.25\n"), g);
  EXPECT_TRUE(d.enabled);
  ASSERT_EQ(d.instants.size(), 2u);
  EXPECT_DOUBLE_EQ(d.instants[0], 0.2);  // ascending, whatever the file's order
  EXPECT_DOUBLE_EQ(d.instants[1], 1.0);
  EXPECT_DOUBLE_EQ(d.process.max_time, 3.0);
  EXPECT_DOUBLE_EQ(d.process.outlet_width, 0.5);
  EXPECT_DOUBLE_EQ(d.cell, 0.25);
  EXPECT_DOUBLE_EQ(d.process.stall_time, 1.0);  // the default
  const DischargeRunOptions on = discharge_run_options(discharge_scene("enabled = true\nstop_on_jam = false\n"), g);
  EXPECT_EQ(on.process.stall_time, std::numeric_limits<double>::infinity());  // never stops on a jam

  SiloGeometry closed;  // no outlet
  EXPECT_THROW(discharge_run_options(discharge_scene("enabled = true\n"), closed), InputError);
  EXPECT_NO_THROW(discharge_run_options(discharge_scene("enabled = false\n"), closed));  // not run, not checked
  EXPECT_THROW(discharge_run_options(discharge_scene("enabled = true\ninstants = [-0.5, 1.0]\n"), g), InputError);
}

TEST(DischargeRecord, PorosityCountsOnlyTheDiscsAboveTheOutlet) {
  Particles p;
  p.add(0.0, 0.5, 0.2, 1000.0);   // above: pi 0.01
  p.add(0.3, 0.8, 0.4, 1000.0);   // above: pi 0.04
  p.add(0.0, -0.3, 0.2, 1000.0);  // falling below the outlet: left the silo
  FillExtent extent;
  extent.fill_area = 2.0;
  EXPECT_NEAR(porosity_above_outlet(p, extent), 1.0 - std::numbers::pi * 0.05 / 2.0, 1e-15);
  extent.fill_area = 0.0;
  EXPECT_DOUBLE_EQ(porosity_above_outlet(p, extent), 0.0);
  // With every disc above the outlet it is the filled state's porosity (fill_extent).
  Particles above;
  for (int k = 0; k < 30; ++k) above.add(-0.9 + 0.06 * k, 0.05 + 0.1 * (k % 3), 0.05, 1000.0);
  SiloGeometry g;
  g.width = 2.0;
  const FillExtent e = fill_extent(above, g, 0.2, 9.81);
  ASSERT_GT(e.fill_area, 0.0);
  EXPECT_DOUBLE_EQ(porosity_above_outlet(above, e), e.porosity);
}

TEST(DischargeRecord, FlowRatesOfAConstantDischarge) {
  // 250 kg/s/m and 0.2 m^2/s/m of disc area pass the outlet from t = 0, sampled every 0.05 s.
  DischargeSeries s;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    s.t.push_back(t);
    s.passed_mass.push_back(250.0 * t);
    s.passed_solid_area.push_back(0.2 * t);
  }
  const FlowRateSeries q = flow_rate_series(s, 0.2, 0.8);
  ASSERT_EQ(q.mass.size(), s.t.size());
  EXPECT_DOUBLE_EQ(q.mass[0], 0.0);  // no earlier sample
  for (std::size_t k = 1; k < s.t.size(); ++k) {
    EXPECT_NEAR(q.mass[k], 250.0, 1e-9);
    EXPECT_NEAR(q.solid_area[k], 0.2, 1e-12);
    EXPECT_NEAR(q.bulk_area[k], 0.25, 1e-12);  // solid area over the solid fraction 0.8
  }
  const SteadyFlowRate steady = steady_flow_rates(s, 0.8);
  EXPECT_NEAR(steady.mass, 250.0, 1e-9);
  EXPECT_NEAR(steady.solid_area, 0.2, 1e-12);
  EXPECT_NEAR(steady.bulk_area, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(flow_rate_series(s, 0.2, 0.0).bulk_area[5], 0.0);  // no solid fraction
}

TEST(DischargeRecord, InstantNamesForGroupsAndScalars) {
  EXPECT_EQ(instant_label(0.2), "t_0.2");
  EXPECT_EQ(instant_key(0.2), "t0p2");
  EXPECT_EQ(instant_label(1.0), "t_1");
  EXPECT_EQ(instant_key(1.0), "t1");
}

TEST(DischargeRecord, AnInstantOfDiscsAtKnownVelocities) {
  // A silo 2 m wide, 0.5 m outlet; one disc moving down at 1 m/s, one at rest, one falling
  // below the outlet; no force evaluated, so no wall contacts.
  DemOptions o;
  o.silo.width = 2.0;
  o.silo.height = 5.0;
  o.silo.outlet_width = 0.5;
  o.surface_bin = 0.2;
  Engine eng(o.engine, build_silo_walls(o.silo));
  eng.add_particle(0.1, 0.3, 0.1, 1000.0, 0.0, -1.0);
  eng.add_particle(-0.7, 0.3, 0.1, 1000.0);
  eng.add_particle(0.0, -0.4, 0.1, 1000.0, 0.0, -3.0);
  DischargeRunOptions d;
  d.cell = 0.2;
  d.flowing_speed = 0.05;
  d.profile_window = 0.1;
  d.instants = {0.05};
  DischargeRecorder rec(d, o, 1.0);
  for (int k = 0; k < 5; ++k) {  // samples at 0, 0.05, ..., 0.2 s with 0.1 kg/m removed
    DischargeSample smp;
    smp.t = 0.05 * k;
    smp.removed_mass = 0.1;
    smp.in_silo = 3;
    rec.record(eng, smp);
  }
  const DischargeSeries& s = rec.series();
  ASSERT_EQ(s.t.size(), 5u);
  const double disc_mass = 1000.0 * std::numbers::pi * 0.05 * 0.05;
  EXPECT_NEAR(s.passed_mass[0], 0.1 + disc_mass, 1e-12);  // removed, and falling below the outlet
  EXPECT_DOUBLE_EQ(s.particles[0], 3.0);
  EXPECT_DOUBLE_EQ(s.wall_normal_force[0], 0.0);
  // The instant 0.05 s averages the samples at 0.05 and 0.1 s (window [0.05, 0.15)).
  ASSERT_EQ(rec.windows().size(), 1u);
  const InstantWindow& w = rec.windows()[0];
  EXPECT_EQ(w.samples, 2);
  FilledReference filled;
  filled.surface_height = 1.0;
  const InstantReport r = reduce_instant(w, s, filled, d, o);
  ASSERT_TRUE(r.sample.has_value());
  EXPECT_EQ(*r.sample, 1u);  // the first sample at or after t
  // Grid: 10 cells across 2 m from x = -1, ceil(1.1 / 0.2) = 6 rows from z = 0.
  ASSERT_EQ(r.velocity.nx, 10);
  ASSERT_EQ(r.velocity.nz, 6);
  const std::size_t moving = 1 * 10 + 5, resting = 1 * 10 + 1;  // row z in [0.2, 0.4)
  EXPECT_DOUBLE_EQ(r.velocity.vz[moving], -1.0);
  EXPECT_DOUBLE_EQ(r.velocity.speed[moving], 1.0);
  EXPECT_DOUBLE_EQ(r.velocity.count[moving], 2.0);  // in both samples
  EXPECT_DOUBLE_EQ(r.zone[moving], 1.0);            // flowing
  EXPECT_DOUBLE_EQ(r.zone[resting], 0.0);           // stagnant
  EXPECT_DOUBLE_EQ(r.zone[0], -1.0);                // no discs
  // No wall contacts (a zero profile) and no filled profile: no change, no ratio.
  for (double p : r.walls.mean_cg.normal) EXPECT_DOUBLE_EQ(p, 0.0);
  ASSERT_EQ(r.mean_change.size(), r.walls.mean_cg.size());
  for (double c : r.mean_change) EXPECT_DOUBLE_EQ(c, 0.0);
  EXPECT_DOUBLE_EQ(r.mean_pressure_change, 0.0);
  EXPECT_DOUBLE_EQ(r.pressure_ratio, 0.0);
}

// One sample of both vertical walls, `length` long, loaded by a uniform normal pressure and no
// shear, in segments of 0.025 m.
void load_both_walls(InstantWindow& w, double length, double pressure) {
  const double ds = 0.025;
  for (auto* wall : {&w.walls.left, &w.walls.right}) {
    WallForces f;
    f.length = length;
    for (double z = 0.5 * ds; z < length; z += ds) {
      f.s.push_back(z);
      f.z.push_back(z);
      f.normal.push_back(pressure * ds);
      f.shear.push_back(0.0);
    }
    wall->push_back(f);
  }
}

// A velocity grid of one empty cell.
void leave_the_field_empty(InstantWindow& w) {
  w.last.nx = w.last.nz = 1;
  w.last.vx = w.last.vz = w.last.speed = w.last.count = w.last.solid_fraction = {0.0};
  w.vx_sum = w.vz_sum = w.samples_with_discs = {0.0};
}

TEST(DischargeRecord, PressureChangeFromTheFilledState) {
  // Both walls carry 1500 Pa at the instant, 2000 Pa when filled (surface 2 m): the change is
  // -500 Pa and the ratio 0.75 below the surface, whatever the kernel does to a uniform load.
  DemOptions o;
  o.kernel_width = 0.1;
  o.profile_spacing = 0.05;
  InstantWindow w;
  w.t = 1.0;
  w.samples = 1;
  const double L = 3.0;
  load_both_walls(w, L, 1500.0);
  leave_the_field_empty(w);
  FilledReference filled;
  filled.surface_height = 2.0;
  filled.mean_cg.z = {0.0, L};
  filled.mean_cg.normal = {2000.0, 2000.0};
  DischargeRunOptions d;
  const InstantReport r = reduce_instant(w, DischargeSeries{}, filled, d, o);
  EXPECT_NEAR(r.mean_pressure_change, -500.0, 0.01 * 1500.0);
  EXPECT_NEAR(r.pressure_ratio, 0.75, 0.01);
  for (std::size_t k = 0; k < r.mean_change.size(); ++k)
    if (r.walls.mean_cg.z[k] > 0.3 && r.walls.mean_cg.z[k] < L - 0.3) {
      EXPECT_NEAR(r.mean_change[k], -500.0, 5.0);
    }
  for (double c : r.left_change) EXPECT_DOUBLE_EQ(c, 0.0);  // no filled profile of the left wall
  EXPECT_FALSE(r.sample.has_value());                       // an empty series
  EXPECT_DOUBLE_EQ(r.zone[0], -1.0);
}

TEST(DischargeRecord, AnInstantsVerticalStressIsTheSliceEquilibriumOfItsDiscs) {
  // Walls 3 m long carrying 1500 Pa and no shear; 10 discs per row, a row every 0.1 m from
  // z = 0.05 to 2.95 m, in a silo 2 m wide: the slice's vertical stress at z is the weight of the
  // discs above z over the width (no wall support without shear), and K = p_h / sigma_v.
  DemOptions o;
  o.kernel_width = 0.1;
  o.profile_spacing = 0.05;
  o.silo.width = 2.0;
  o.janssen_fit = true;
  InstantWindow w;
  w.t = 1.0;
  w.samples = 1;
  const double L = 3.0;
  load_both_walls(w, L, 1500.0);
  for (int row = 0; row < 30; ++row)
    for (int i = 0; i < 10; ++i) w.discs.add(-0.9 + 0.2 * i, 0.05 + 0.1 * row, 0.04, 1000.0);
  const double disc_weight = 1000.0 * std::numbers::pi * 0.02 * 0.02 * o.engine.gravity;  // add() takes the diameter
  w.extent.bulk_unit_weight = 300.0 * disc_weight / (2.0 * 3.0);
  w.extent.surface.mean_height = 3.0;
  leave_the_field_empty(w);
  const InstantReport r = reduce_instant(w, DischargeSeries{}, FilledReference{}, DischargeRunOptions{}, o);
  const WallPressureProfile& mean = r.walls.mean_cg;
  ASSERT_EQ(mean.vertical.size(), mean.size());
  ASSERT_EQ(r.lateral_ratio.size(), mean.size());
  int checked = 0;
  for (std::size_t k = 0; k < mean.size(); ++k) {
    const double z = mean.z[k];
    const double to_row = std::abs(std::fmod(z - 0.05, 0.1));
    if (z < 0.3 || z > L - 0.3 || std::min(to_row, 0.1 - to_row) < 0.01) continue;
    const int rows_above = 30 - static_cast<int>(std::ceil((z - 0.05) / 0.1));
    const double sigma_v = rows_above * 10 * disc_weight / 2.0;
    EXPECT_NEAR(mean.vertical[k], sigma_v, 1e-9 * sigma_v) << z;
    EXPECT_NEAR(r.lateral_ratio[k], mean.normal[k] / sigma_v, 1e-9) << z;
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // The Janssen curve is refitted to the instant's profile when the scene asks for the fit.
  ASSERT_TRUE(r.janssen.has_value());
  o.janssen_fit = false;
  EXPECT_FALSE(reduce_instant(w, DischargeSeries{}, FilledReference{}, DischargeRunOptions{}, o).janssen.has_value());
}

}  // namespace
}  // namespace silo::dem

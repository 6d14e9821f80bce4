// The LAMMPS input of a DEM silo scene (dem/lammps_input.hpp, lammps_feed.hpp, lammps_dump.hpp):
// the damping mapping against the linear spring's closed form, the feed against the built-in
// fill's own placement, the refusals, and the dump reader's signs and wall attachment.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/lammps_dump.hpp"
#include "silo/dem/lammps_feed.hpp"
#include "silo/dem/lammps_input.hpp"
#include "silo/dem/pair_properties.hpp"
#include "silo/dem/size_distribution.hpp"
#include "small_silo_fixture.hpp"

namespace silo::dem {
namespace {

// Tsuji et al.'s polynomial as LAMMPS' `damping tsuji` evaluates it (pair_style granular).
double tsuji_alpha(double e) {
  const double c[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double a = 0.0, p = 1.0;
  for (double k : c) {
    a += k * p;
    p *= e;
  }
  return a;
}

// LAMMPS' eta_n = alpha(e') sqrt(m_eff k_n) must equal the linear spring's 2 zeta sqrt(m_eff k_n)
// for the restitution e (docs/models.md): alpha(e') = 2 zeta(e), to the bisection's 1e-15 in e'
// times |alpha'| <= 10.
TEST(LammpsInput, TsujiRestitutionGivesTheLinearSpringsDamping) {
  for (double e : {0.1, 0.3, 0.5, 0.9, 0.99}) {
    const double zeta = damping_ratio_from_restitution(e);
    const double ep = tsuji_restitution_for_damping_ratio(zeta, "k");
    EXPECT_NEAR(tsuji_alpha(ep), 2.0 * zeta, 1e-12) << e;
  }
  // The bench's mapping (bench/dem_vs_lammps.sh): e = 0.3 is damp 0.2026 in LAMMPS' terms.
  EXPECT_NEAR(tsuji_restitution_for_damping_ratio(damping_ratio_from_restitution(0.3), "k"), 0.2026, 5e-4);
  // Below e ~ 0.075 the polynomial cannot reach the damping: refused, naming the key.
  try {
    tsuji_restitution_for_damping_ratio(damping_ratio_from_restitution(0.05), "dem.contact.pp.restitution");
    FAIL() << "no refusal";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("dem.contact.pp.restitution"), std::string::npos) << err.what();
  }
}

TEST(LammpsInput, ConstantDampingIsVelocityDampingWithTheTangentialRatio) {
  PairProperties p;
  p.kn = 1e7;
  p.ks = 1e6;
  p.cn = 8600;
  p.cs = 860;
  p.mu = 1.0;
  EXPECT_EQ(lammps_contact_model(p, "dem.contact.pp"),
            "hooke 10000000 8600 tangential linear_history 1000000 0.10000000000000001 1 damping velocity "
            "limit_damping");
}

DemOptions small_options() {
  DemOptions o;
  o.silo.width = 0.12;
  o.silo.height = 0.5;
  o.engine = testing::table2_rod_config();
  o.fill.slot_width = 0.036;
  o.fill.slot_height = 0.5;
  o.fill.band_height = 0.04;
  o.fill.inlet_speed = 1.0;
  o.fill.density = 1190.0;
  o.density = 1190.0;
  o.fill.diameters = sample_diameters({0.01, 0.05, 2.0}, 120, 7);
  o.fill.seed = 7;
  return o;
}

// A free stream: the schedule's first batches are the discs fill_and_settle places, same x and
// diameter bit for bit (the first discs fall together in free flight, so x does not change).
TEST(LammpsFeed, ScheduleIsTheBuiltInFillsPlacement) {
  DemOptions o = small_options();
  const FeedSchedule s = feed_schedule(o.fill, o.engine.dt);
  ASSERT_GE(s.batches.size(), 2u);
  EXPECT_EQ(s.placed, 120);
  Engine eng(o.engine, build_silo_walls(o.silo));
  std::vector<double> x_after_first;
  std::size_t first_count = 0;
  o.fill.observer = [&](const Engine& e) {
    if (first_count == 0) {
      first_count = e.particles().size();
      x_after_first = e.particles().x;
    }
  };
  fill_and_settle(eng, o.fill, nullptr);
  ASSERT_EQ(first_count, s.batches[0].size());
  for (std::size_t i = 0; i < first_count; ++i) {
    EXPECT_EQ(x_after_first[i], s.batches[0][i].x) << i;
    EXPECT_EQ(2.0 * eng.particles().r[i], s.batches[0][i].d) << i;
  }
}

TEST(LammpsInput, RefusesWhatItCannotExpressNamingTheKey) {
  auto refused = [](DemOptions o, DischargeRunOptions d, const std::string& key) {
    try {
      check_lammps_scene(o, d);
      ADD_FAILURE() << "no refusal for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  const DemOptions base = small_options();
  const DischargeRunOptions none;
  EXPECT_NO_THROW(check_lammps_scene(base, none));
  DemOptions o = base;
  o.engine.law = ContactLaw::kHertzMindlin;
  refused(o, none, "dem.contact.law");
  o = base;
  o.engine.pp.mu_roll = 0.1;
  refused(o, none, "dem.contact.pp.rolling_friction");
  o = base;
  o.source = FillSource::kCheckpoint;
  refused(o, none, "dem.fill.source");
  o = base;
  o.snapshot_interval = 0.1;
  refused(o, none, "dem.output.snapshot_interval");
  DischargeRunOptions d;
  d.enabled = true;
  refused(base, d, "geometry.outlet_width");  // a discharge needs an outlet
  o = base;
  o.silo.outlet_width = 0.04;
  EXPECT_NO_THROW(check_lammps_scene(o, d));
  o.silo.hopper_height = 0.1;  // the hopper's walls are prisms
  EXPECT_NO_THROW(check_lammps_scene(o, d));
}

// The discharge's samples: the stall and end counted in samples of the built-in cadence, the
// series every half rate window (so that flow_rate_series differences exactly one rate window,
// 20 samples here), every sample from a rate window before each instant to its profile window's end.
TEST(LammpsInput, DischargePlanSamplesAsTheBuiltInRecorderNeeds) {
  DischargeRunOptions d;
  d.enabled = true;
  d.process.sample_interval = 0.01;
  d.process.max_time = 120.0;
  d.process.stall_time = 1.0;
  d.rate_window = 0.2;
  d.profile_window = 0.1;
  d.instants = {0.1, 1.0};
  const LammpsDischargePlan p = lammps_discharge_plan(d, 1e-4);
  EXPECT_EQ(p.sample_steps, 100);
  EXPECT_EQ(p.max_samples, 12000);
  EXPECT_EQ(p.stall_samples, 100);
  EXPECT_EQ(p.stride, 10);
  ASSERT_EQ(p.windows.size(), 2u);
  EXPECT_EQ(p.windows[0], (std::pair<std::int64_t, std::int64_t>{1, 20}));  // from the first sample
  EXPECT_EQ(p.windows[1], (std::pair<std::int64_t, std::int64_t>{80, 110}));
}

// The 1 m x 1 m silo with a 0.4 m outlet that the dump tests' rows are written for.
SiloGeometry dump_test_silo() {
  SiloGeometry g;
  g.width = 1.0;
  g.height = 1.0;
  g.outlet_width = 0.4;
  return g;
}

// A dump row's wall columns are the wall's force on the disc; the probes want the disc's on the
// wall, attached to the gate inside |x| < B/2 and to the base outside.
TEST(LammpsDump, ContactsAreTheDiscsForceOnTheRightSegment) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "silo_lammps_dump_test.dump";
  {
    std::ofstream out(f);
    out << "ITEM: TIMESTEP\n42\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff pp\n-1 1\n0 1\n-0.5 0.5\n"
        << "ITEM: ATOMS id x y vx vy omegaz fx fy radius mass f_left[1] f_left[2] f_left[3] f_left[5] f_left[6] "
           "f_right[1] f_right[2] f_right[3] f_right[5] f_right[6] f_base[1] f_base[2] f_base[3] f_base[5] f_base[6]\n"
        << "1 0.1 0.05 0 0 0 0 0 0.05 7.85 0 0 0 0 0 0 0 0 0 0 1 0.5 77 0.1 0\n"
        << "2 -0.45 0.05 0 0 0 0 0 0.05 7.85 1 30 2 -0.5 0.05 0 0 0 0 0 1 0 70 -0.45 0\n";
  }
  const SiloGeometry g = dump_test_silo();
  const auto walls = build_silo_walls(g);
  const LammpsSnapshot s = read_lammps_dump(f, walls, g.outlet_width);
  std::filesystem::remove(f);
  EXPECT_EQ(s.step, 42);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.particles.m[0], 7.85);
  ASSERT_EQ(s.contacts.size(), 3u);
  EXPECT_EQ(walls[s.contacts[0].segment].tag, WallTag::kGate);
  EXPECT_DOUBLE_EQ(s.contacts[0].fy, -77.0);
  EXPECT_EQ(walls[s.contacts[1].segment].tag, WallTag::kLeft);
  EXPECT_DOUBLE_EQ(s.contacts[1].fx, -30.0);
  EXPECT_EQ(walls[s.contacts[2].segment].tag, WallTag::kBase);
  EXPECT_LT(walls[s.contacts[2].segment].ax + walls[s.contacts[2].segment].bx, 0.0);  // the left base part
}

// A dump cut short (a run killed while writing, a full disc) holds fewer rows than it declares:
// it must not read as a silo with fewer discs.
TEST(LammpsDump, ADumpWithFewerRowsThanItDeclaresIsAnError) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "silo_lammps_short_dump_test.dump";
  {
    std::ofstream out(f);
    out << "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff pp\n-1 1\n0 1\n-0.5 0.5\n"
        << "ITEM: ATOMS id x y vx vy omegaz fx fy radius mass\n"
        << "1 0.1 0.05 0 0 0 0 0 0.05 7.85\n"
        << "2 -0.2 0.05 0 0 0 0 0 0.05 7.85\n";
  }
  const SiloGeometry g = dump_test_silo();
  const auto walls = build_silo_walls(g);
  try {
    read_lammps_dump(f, walls, g.outlet_width);
    ADD_FAILURE() << "a dump declaring 3 atoms with 2 rows was read";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 3 atoms and holds 2 rows"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace silo::dem

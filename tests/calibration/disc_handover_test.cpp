// The hand-over of the micro parameters from the calibration to the DEM silo: the disc material
// of the lab at a calibrated point, written to a file and read by a DEM scene through
// dem.discs_file, gives the silo the lab's contacts, particles and time-step rule exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "silo/calibration/calibration_run.hpp"
#include "silo/calibration/dem_virtual_lab.hpp"
#include "silo/core/error.hpp"
#include "silo/core/schema.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/dem_schema.hpp"
#include "silo/dem/disc_material.hpp"

namespace silo::calibration {
namespace {

// A scene keeps a pointer to its schema: one that lives as long as the tests.
const Schema& dem_schema() {
  static const Schema s = [] {
    Schema t;
    add_core_schema(t);
    dem::add_dem_schema(t);
    return t;
  }();
  return s;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("silo_disc_handover_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void expect_same_pair(const dem::PairProperties& a, const dem::PairProperties& b) {
  EXPECT_EQ(a.kn, b.kn);
  EXPECT_EQ(a.ks, b.ks);
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.zeta, b.zeta);
  EXPECT_EQ(a.cs_over_cn, b.cs_over_cn);
  EXPECT_EQ(a.mu_roll, b.mu_roll);
  EXPECT_EQ(a.roll_k_factor, b.roll_k_factor);
  EXPECT_EQ(a.roll_eta, b.roll_eta);
  EXPECT_EQ(a.cn, b.cn);
  EXPECT_EQ(a.cs, b.cs);
}

TEST(DiscHandover, TheSiloRunsTheLabsDiscs) {
  DemLabOptions lab;
  lab.sizes = {0.12, 0.15, 2.0};
  lab.density = 2650.0;
  lab.restitution = 0.45;
  lab.ks_over_kn = 0.25;
  lab.cs_over_cn = 0.2;
  lab.wall_stiffness_ratio = 2.0;
  lab.roll_k_factor = 1.5;
  lab.dt_fraction = 0.12;
  // A calibrated point: friction, wall friction, rolling resistance, stiffness.
  const std::vector<double> point = {0.8, 0.324, 0.846, 7.11e6};
  const dem::DiscMaterial d = lab_disc_material(lab, point);
  const auto dir = temp_dir("silo");
  const auto file = discs_file_beside(dir / "sand_material.toml");
  EXPECT_EQ(file.filename(), "sand_material.discs.toml");
  dem::write_disc_material_toml(file, d, "test");
  {
    std::ofstream scene(dir / "silo.toml");
    scene << "[scene]\nkind = \"dem\"\nname = \"handover\"\n[geometry]\nwidth = 2.0\nheight = 6.0\n"
             "bottom = \"flat\"\noutlet_width = 0.5\n"
             // The scene's own particles and contacts, all of them different: the file replaces them.
             "[dem.particles]\ncount = 100\ndensity = 1190.0\ndiameter = 0.01\ncov = 0.05\n"
             "[dem.contact.pp]\nkn = 1e6\nks = 1e5\nmu = 0.43\ncn = 150\n"
             "[dem.contact.pw]\nkn = 1.5e6\nks = 1.5e5\nmu = 0.33\ncn = 150\n"
             "[dem.time_step]\nfraction = 0.2\n"
             "[dem]\ndiscs_file = \"sand_material.discs.toml\"\n";
  }
  const Scene sc = Scene::from_file(dir / "silo.toml", dem_schema());
  const dem::DemOptions o = dem::dem_options(sc);
  EXPECT_EQ(o.density, 2650.0);
  EXPECT_EQ(o.sizes.mean_diameter, 0.12);
  EXPECT_EQ(o.sizes.cov, 0.15);
  EXPECT_EQ(o.dt_fraction, 0.12);
  EXPECT_EQ(o.engine.law, dem::ContactLaw::kLinear);
  // The round trip through the file keeps every value (17 significant digits).
  const dem::DiscMaterial back = dem::read_disc_material_toml(file);
  for (const auto& k : dem::disc_material_keys()) EXPECT_EQ(back.*(k.field), d.*(k.field)) << k.key;
  expect_same_pair(o.engine.pp, dem::particle_pair(d));
  expect_same_pair(o.engine.pw, dem::wall_pair(d));
  // The micro parameters where the lab puts them.
  EXPECT_EQ(o.engine.pp.mu, 0.8);
  EXPECT_EQ(o.engine.pw.mu, 0.324);
  EXPECT_EQ(o.engine.pp.mu_roll, 0.846);
  EXPECT_EQ(o.engine.pw.mu_roll, 0.0);
  EXPECT_EQ(o.engine.pp.kn, 7.11e6);
  EXPECT_EQ(o.engine.pw.kn, 2.0 * 7.11e6);
  EXPECT_EQ(o.engine.pp.ks, 0.25 * 7.11e6);
  EXPECT_NEAR(o.pp_restitution, 0.45, 1e-15);
  // Per-pair damping of restitution e: zeta = -ln e / sqrt(pi^2 + ln^2 e).
  const double le = std::log(0.45);
  EXPECT_NEAR(o.engine.pp.zeta, -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le), 1e-15);
  // The time step follows the lab's rule on the lab's smallest disc.
  const double d_min = 0.12 * (1.0 - 2.0 * 0.15);
  EXPECT_NEAR(o.dt_critical, dem::critical_time_step(o.engine, dem::disc_mass(2650.0, d_min), 0.5 * d_min), 1e-18);
  EXPECT_NEAR(o.engine.dt, 0.12 * o.dt_critical, 1e-18);
  std::filesystem::remove_all(dir);
}

TEST(DiscHandover, ASceneWithADiscsFileNeedsNoContactKeysOfItsOwn) {
  // The discs file replaces every contact key, so a scene that gives no damping (which a scene
  // of its own must) is complete with it.
  const auto dir = temp_dir("bare");
  dem::write_disc_material_toml(dir / "d.discs.toml", lab_disc_material(DemLabOptions{}, {0.5, 0.3, 0.1, 1e7}));
  std::ofstream(dir / "silo.toml") << "[scene]\nkind = \"dem\"\nname = \"x\"\n[geometry]\nwidth = 2.0\n"
                                      "height = 6.0\nbottom = \"flat\"\noutlet_width = 0.5\n"
                                      "[dem]\ndiscs_file = \"d.discs.toml\"\n";
  const Scene sc = Scene::from_file(dir / "silo.toml", dem_schema());
  const dem::DemOptions o = dem::dem_options(sc);
  EXPECT_EQ(o.engine.pp.mu, 0.5);
  EXPECT_EQ(o.engine.pw.mu, 0.3);
  EXPECT_GT(o.engine.pp.zeta, 0.0);
  std::filesystem::remove_all(dir);
}

TEST(DiscHandover, BadDiscFilesAreRefusedNamingTheKey) {
  const auto dir = temp_dir("bad");
  auto refused = [&](const std::string& body, const std::string& must_mention) {
    std::ofstream(dir / "d.toml") << body;
    try {
      dem::read_disc_material_toml(dir / "d.toml");
      ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
    }
  };
  refused("[discs]\nfricton = 0.5\n", "discs.fricton");
  refused("[discs]\nrestitution = 0.0\n", "allowed: 0 < value <= 1");
  refused("[discs]\ncov = 0.4\ntruncation = 3\n", "discs.cov * discs.truncation");
  refused("[material]\nphi_i = 30\n", "no [discs] table");
  refused("[discs]\nkn = \"stiff\"\n", "discs.kn must be a number");
  // A scene naming a file that does not exist: the key and the path.
  std::ofstream(dir / "silo.toml") << "[scene]\nkind = \"dem\"\nname = \"x\"\n[geometry]\nwidth = 2.0\n"
                                      "height = 6.0\nbottom = \"flat\"\noutlet_width = 0.5\n"
                                      "[dem.contact.pp]\ncn = 1.0\n[dem.contact.pw]\ncn = 1.0\n"
                                      "[dem]\ndiscs_file = \"missing.discs.toml\"\n";
  const Scene sc = Scene::from_file(dir / "silo.toml", dem_schema());
  try {
    dem::dem_options(sc);
    ADD_FAILURE() << "a missing discs file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dem.discs_file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing.discs.toml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo::calibration

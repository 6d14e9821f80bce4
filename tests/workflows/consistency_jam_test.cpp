// The FEM at flow initiation is compared only with DEM members still flowing at the instant: a
// member whose outlet an arch had closed before it is a static silo (pipeline_links.cpp). Seven
// synthetic members, two jammed at 0.5 s: at t = 0.2 s all seven are compared, at t = 1 s five,
// and the comparison's name says which were left out.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pipeline_links.hpp"
#include "silo/core/result_store.hpp"
#include "silo_process.hpp"

namespace silo::cli {
namespace {

namespace fs = std::filesystem;

// A wall pressure profile p(z) = scale * 1 kPa/m * (20 - z) on 0..18 m.
void write_profile(ResultWriter& w, const std::string& group, double scale) {
  std::vector<double> z, p;
  for (int k = 0; k <= 36; ++k) {
    z.push_back(0.5 * k);
    p.push_back(scale * 1e3 * (20.0 - 0.5 * k));
  }
  w.write_vector(group + "/z", z, "m");
  w.write_vector(group + "/normal", p, "Pa");
}

// The FEM filling (its wall at `scale` 1) and a discharge file holding the filled profile and
// `discharge` (group -> scale) states.
void write_fem_results(const fs::path& dir, const std::vector<std::pair<std::string, double>>& discharge) {
  ResultWriter fem(dir / "fem_fill.h5");
  write_profile(fem, "/profiles/filled/fem_right", 1.0);
  fem.commit();
  ResultWriter fd(dir / "fem_discharge.h5");
  write_profile(fd, "/profiles/filled/fem_right", 1.0);
  for (const auto& [group, scale] : discharge) write_profile(fd, group, scale);
  fd.commit();
}

// The DEM fill's solid as read_dem_solid wants it: a 20 m surface, no repose.
void write_dem_solid(ResultWriter& df) {
  df.write_scalar("surface_height_mean", {20.0, "m", ""});
  df.write_scalar("bulk_unit_weight", {15e3, "N/m^3", ""});
  df.write_scalar("repose_angle_deg", {0.0, "deg", ""});
}

TEST(ConsistencyJam, MembersJammedBeforeAnInstantAreLeftOutOfItsComparison) {
  const fs::path dir = silo::test::scratch_folder("consistency_jam");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int members = 7;
  {
    write_fem_results(dir, {{"/profiles/discharge/fem_right", 1.0}});
    ResultWriter df(dir / "dem_fill.h5");
    write_dem_solid(df);
    ResultWriter dd(dir / "dem_discharge.h5");
    for (int k = 0; k < members; ++k) {
      const std::string m = "/members/" + std::to_string(k);
      // Flowing members scatter by +-4% about the FEM; the jammed ones stand at half of it.
      const bool jammed = k >= 5;
      const double scale = jammed ? 0.5 : 1.0 + 0.02 * (k - 2);
      write_profile(df, m + "/profiles/filled/dem_mean_cg", 1.0 + 0.02 * (k - 3));
      write_profile(dd, m + "/profiles/filled/dem_mean_cg", 1.0 + 0.02 * (k - 3));
      write_profile(dd, m + "/profiles/t_0.2/dem_mean_cg", 1.0 + 0.02 * (k - 3));
      write_profile(dd, m + "/profiles/t_1/dem_mean_cg", scale);
      dd.write_vector(m + "/scalars/jammed", {jammed ? 1.0 : 0.0});
      dd.write_vector(m + "/scalars/jam_time", {jammed ? 0.5 : -1.0}, "s");
    }
    df.commit();
    dd.commit();
  }
  std::ostringstream log;
  write_consistency({dir / "fem_fill.h5", dir / "fem_discharge.h5", dir / "dem_fill.h5", dir / "dem_discharge.h5"},
                    dir / "consistency.h5", log);
  const ResultReader r(dir / "consistency.h5");
  EXPECT_EQ(r.number_attribute("/consistency/discharge_t0p2", "members"), members) << log.str();
  EXPECT_EQ(r.number_attribute("/consistency/discharge_t1", "members"), 5) << log.str();
  EXPECT_EQ(r.number_attribute("/consistency/discharge_ratio_t1", "members"), 5) << log.str();
  EXPECT_NE(
      r.string_attribute("/consistency/discharge_t1", "what").find("2 DEM members jammed before t = 1 s left out"),
      std::string::npos);
  EXPECT_EQ(r.string_attribute("/consistency/discharge_t0p2", "what").find("jammed"), std::string::npos);
  // The five flowing members hold the FEM inside their band; the jammed ones would have pulled
  // the mean to 0.86 of it, outside.
  EXPECT_EQ(r.string_attribute("/consistency/discharge_t1", "verdict"), "consistent") << log.str();
  fs::remove_all(dir);
}

// A dynamic FEM discharge has a state at each instant (/profiles/t_<t>): it is compared with
// the DEM at that instant, not its t = 1 s state (/profiles/discharge) with every instant. Here
// the FEM's t = 0.2 s state matches the DEM's at 0.2 s while its discharge state lies 30 % off:
// consistent only if the instant's own state is the one compared.
TEST(ConsistencyJam, ADynamicDischargeIsComparedAtEachInstant) {
  const fs::path dir = silo::test::scratch_folder("consistency_dynamic");
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    write_fem_results(dir, {{"/profiles/discharge/fem_right", 1.3}, {"/profiles/t_0.2/fem_right", 1.0}});
    ResultWriter df(dir / "dem_fill.h5");
    write_dem_solid(df);
    ResultWriter dd(dir / "dem_discharge.h5");
    for (int k = 0; k < 5; ++k) {
      const std::string m = "/members/" + std::to_string(k);
      write_profile(df, m + "/profiles/filled/dem_mean_cg", 1.0 + 0.02 * (k - 2));
      write_profile(dd, m + "/profiles/filled/dem_mean_cg", 1.0 + 0.02 * (k - 2));
      write_profile(dd, m + "/profiles/t_0.2/dem_mean_cg", 1.0 + 0.02 * (k - 2));
      write_profile(dd, m + "/profiles/t_1/dem_mean_cg", 1.0 + 0.02 * (k - 2));
      dd.write_vector(m + "/scalars/jammed", {0.0});
      dd.write_vector(m + "/scalars/jam_time", {-1.0}, "s");
    }
    df.commit();
    dd.commit();
  }
  std::ostringstream log;
  write_consistency({dir / "fem_fill.h5", dir / "fem_discharge.h5", dir / "dem_fill.h5", dir / "dem_discharge.h5"},
                    dir / "consistency.h5", log);
  const ResultReader r(dir / "consistency.h5");
  EXPECT_EQ(r.string_attribute("/consistency/discharge_t0p2", "verdict"), "consistent") << log.str();
  EXPECT_NE(r.string_attribute("/consistency/discharge_t0p2", "what").find("FEM (dynamic) at t = 0.2 s"),
            std::string::npos);
  // No t = 1 s state: the discharge state stands for it, 30 % above the DEM, and says so.
  EXPECT_EQ(r.string_attribute("/consistency/discharge_t1", "verdict"), "inconsistent") << log.str();
  EXPECT_NE(r.string_attribute("/consistency/discharge_t1", "what").find("FEM at flow initiation"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo::cli

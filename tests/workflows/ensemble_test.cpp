#include "ensemble.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include "silo/core/random.hpp"

namespace fs = std::filesystem;

namespace silo::cli {
namespace {

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silo_ensemble_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Ensemble, QuantileIsTypeSeven) {
  // Reference values of numpy.quantile (linear, type 7).
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.3), 7.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3}, 0.5), 2.0);
}

TEST(Ensemble, StatisticsMatchADirectComputation) {
  const fs::path dir = scratch_dir("direct");
  Random rng(7);
  const int members = 6, points = 11;
  std::vector<fs::path> files;
  std::vector<std::vector<double>> normals;
  std::vector<double> ks;
  for (int m = 0; m < members; ++m) {
    std::vector<double> z(points), p(points);
    for (int i = 0; i < points; ++i) {
      z[i] = 10.0 - i;  // top first, as profiles are written
      p[i] = 1000.0 * i + 50.0 * rng.normal();
    }
    normals.push_back(p);
    ks.push_back(0.45 + 0.01 * rng.normal());
    files.push_back(dir / ("m" + std::to_string(m) + ".h5"));
    ResultWriter w(files.back());
    w.write_vector("/profiles/filled/dem/z", z, "m");
    w.write_vector("/profiles/filled/dem/normal", p, "Pa");
    w.write_scalar("janssen_k", {ks.back(), "", "fitted k"});
    w.commit();
  }
  const fs::path out_path = dir / "ensemble.h5";
  {
    ResultWriter out(out_path);
    aggregate_members(files, out);
    out.commit();
  }
  const ResultReader r(out_path);
  const auto mean = r.read_vector("/profiles/filled/dem/normal");
  const auto lo = r.read_vector("/profiles/filled/dem/normal_p05");
  const auto hi = r.read_vector("/profiles/filled/dem/normal_p95");
  const auto sd = r.read_vector("/profiles/filled/dem/normal_std");
  ASSERT_EQ(mean.size(), static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    std::vector<double> col;
    double sum = 0.0;
    for (const auto& p : normals) {
      col.push_back(p[i]);
      sum += p[i];
    }
    const double m = sum / members;
    double ss = 0.0;
    for (double c : col) ss += (c - m) * (c - m);
    std::sort(col.begin(), col.end());
    // type 7 at q = 0.05 over 6 values: h = 0.25 between the two smallest
    EXPECT_NEAR(mean[i], m, 1e-9);
    EXPECT_NEAR(sd[i], std::sqrt(ss / (members - 1)), 1e-9);
    EXPECT_NEAR(lo[i], col[0] + 0.25 * (col[1] - col[0]), 1e-9);
    EXPECT_NEAR(hi[i], col[4] + 0.75 * (col[5] - col[4]), 1e-9);
  }
  double ksum = 0.0;
  for (double k : ks) ksum += k;
  EXPECT_NEAR(r.scalars().at("janssen_k").value, ksum / members, 1e-12);
  EXPECT_EQ(r.read_vector("/ensemble/scalars/janssen_k"), ks);
  for (int m = 0; m < members; ++m)
    EXPECT_EQ(r.read_vector("/members/" + std::to_string(m) + "/profiles/filled/dem/normal"), normals[m]);
  fs::remove_all(dir);
}

TEST(Ensemble, MembersOnDifferentGridsAreInterpolatedOverTheCommonRange) {
  const fs::path dir = scratch_dir("grids");
  std::vector<fs::path> files;
  for (int m = 0; m < 3; ++m) {
    // Linear profiles p = 2 z on grids that cover different ranges: the mean is exact.
    std::vector<double> z, p;
    for (double v = 0.1 * m; v <= 10.0 - 0.2 * m + 1e-12; v += 0.5 + 0.1 * m) {
      z.push_back(v);
      p.push_back(2.0 * v);
    }
    files.push_back(dir / ("m" + std::to_string(m) + ".h5"));
    ResultWriter w(files.back());
    w.write_vector("/profiles/filled/dem/z", z, "m");
    w.write_vector("/profiles/filled/dem/normal", p, "Pa");
    w.commit();
  }
  {
    ResultWriter out(dir / "e.h5");
    aggregate_members(files, out);
    out.commit();
  }
  const ResultReader r(dir / "e.h5");
  const auto z = r.read_vector("/profiles/filled/dem/z");
  const auto p = r.read_vector("/profiles/filled/dem/normal");
  const auto band = r.read_vector("/profiles/filled/dem/normal_std");
  ASSERT_GE(z.size(), 2u);
  EXPECT_GE(z.front(), 0.2 - 1e-12);  // the range every member covers
  for (std::size_t i = 0; i < z.size(); ++i) {
    EXPECT_NEAR(p[i], 2.0 * z[i], 1e-9);
    EXPECT_NEAR(band[i], 0.0, 1e-9);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo::cli

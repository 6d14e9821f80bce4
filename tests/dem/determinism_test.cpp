// Determinism apart from physics: a state hash after N steps, repeated, for one and two
// threads: the same seed and thread count give the same state. Across thread counts the order
// of a few force sums at chunk boundaries differs, so the states may differ in the last bits;
// that is not promised. A golden hash is stored for one thread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "silo/core/random.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/size_distribution.hpp"

namespace silo::dem {
namespace {

std::uint64_t run_box(int threads, bool rolling, int min_particles_per_thread = 0) {
  EngineConfig c;
  c.pp.kn = 1e6;
  c.pp.ks = 1e5;
  c.pp.mu = 0.43;
  c.pw = c.pp;
  c.pw.mu = 0.33;
  const double d = 0.01, m_min = 1190.0 * std::numbers::pi * 0.009 * 0.009 / 4.0;
  c.pp.cn = damping_from_restitution(0.6, 0.5 * m_min, 1e6);
  c.pw.cn = damping_from_restitution(0.6, m_min, 1e6);
  if (rolling) {
    c.pp.mu_roll = 0.1;
    c.pw.mu_roll = 0.1;
  }
  c.skin = 0.2 * d;
  c.dt = 0.15 * std::sqrt(m_min / 1e6);
  c.threads = threads;
  c.min_particles_per_thread = min_particles_per_thread;
  const double hw = 0.1;
  Engine eng(c, polyline({{-hw, 1.0}, {-hw, 0.0}, {hw, 0.0}, {hw, 1.0}}, WallTag::kOther));
  SizeDistribution sd{d, 0.05, 2.0};
  const auto diam = sample_diameters(sd, 400, 42);
  Random rng(43);
  for (int i = 0; i < 400; ++i)
    eng.add_particle(-hw + 0.008 + 0.0115 * (i % 17), 0.01 + 0.012 * (i / 17) + 0.001 * rng.uniform(), diam[i], 1190.0,
                     rng.uniform(-0.2, 0.2), 0.0);
  eng.run(1500);  // about 40 rebuilds and a few hundred contacts made and broken
  return eng.state_hash();
}

TEST(Determinism, SameHashForRepeatsAndThreadCounts) {
  for (bool rolling : {false, true}) {
    const auto a1 = run_box(1, rolling), b1 = run_box(1, rolling);
    const auto a2 = run_box(2, rolling), b2 = run_box(2, rolling);
    EXPECT_EQ(a1, b1);
    EXPECT_EQ(a2, b2);
  }
}

// The golden state: the box's hash after its 1500 steps on one thread, stored here, so that a
// change to the kernel, the neighbour list, the integration or the random draws shows up even
// when every run still agrees with itself (the test above cannot see it). The values are this
// project's Release build with GCC on x86-64 (.ci/setup); another compiler or architecture may
// round differently and fail it. Changing the physics on purpose: run the test with
// SILO_PRINT_GOLDEN=1, check the change's bench/ figures, and store the printed values with the
// commit that changes dem::kModelVersion.
TEST(Determinism, GoldenStateHashOnOneThread) {
  const std::uint64_t plain = run_box(1, false), rolling = run_box(1, true);
  if (std::getenv("SILO_PRINT_GOLDEN"))
    std::printf("golden: plain 0x%016llxULL rolling 0x%016llxULL\n", static_cast<unsigned long long>(plain),
                static_cast<unsigned long long>(rolling));
  EXPECT_EQ(plain, 0x374ce2e6d982e5ebULL);
  EXPECT_EQ(rolling, 0x090ad9e4c2b73332ULL);
}

// Threads chosen by particle count: 400 discs with at most two threads and one thread per 1000
// discs run on one thread, bit for bit the one-thread state; one per 100 gives two threads, the
// two-thread state.
TEST(Determinism, ThreadsChosenByParticleCount) {
  EXPECT_EQ(run_box(2, false, 1000), run_box(1, false));
  EXPECT_EQ(run_box(2, false, 100), run_box(2, false));
  EngineConfig c;
  c.threads = 4;
  c.min_particles_per_thread = 1000;
  Engine eng(c, {});
  EXPECT_EQ(eng.threads_for(0), 1);
  EXPECT_EQ(eng.threads_for(1999), 1);
  EXPECT_EQ(eng.threads_for(2000), 2);
  EXPECT_EQ(eng.threads_for(100000), 4);
}

TEST(SizeDistribution, TruncatedNormalMomentsAndBounds) {
  SizeDistribution sd{0.1, 0.2, 2.0};
  const auto d = sample_diameters(sd, 20000, 1);
  double mean = 0, var = 0;
  for (double v : d) {
    EXPECT_GE(v, sd.min_diameter());
    EXPECT_LE(v, sd.max_diameter());
    mean += v;
  }
  mean /= static_cast<double>(d.size());
  for (double v : d) var += (v - mean) * (v - mean);
  var /= static_cast<double>(d.size() - 1);
  // A normal truncated at +-2 sigma keeps its mean and has variance sigma^2 (1 - 2*2 phi(2)/
  // (2 Phi(2) - 1)) = 0.774 sigma^2. Standard errors with 20 000 samples: 0.14% of the mean,
  // about 1% of the variance; 4 standard errors allowed.
  EXPECT_NEAR(mean, 0.1, 4 * 0.02 * 0.88 / std::sqrt(20000.0));
  const double sigma2 = 0.02 * 0.02 * 0.7737;
  EXPECT_NEAR(var, sigma2, 4 * sigma2 * std::sqrt(2.0 / 20000.0));
  EXPECT_EQ(sample_diameters(sd, 50, 9), sample_diameters(sd, 50, 9));
}

}  // namespace
}  // namespace silo::dem

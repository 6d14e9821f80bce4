// The Verlet list holds exactly the pairs closer than r_i + r_j + skin, each once with j > i, and
// the wall candidates within r_i + skin, for one and two threads; contact history follows its
// pair across a rebuild; without rolling resistance no rolling history is kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "silo/core/random.hpp"
#include "silo/dem/neighbor_list.hpp"

namespace silo::dem {
namespace {

Particles cloud(int n, std::uint64_t seed) {
  Particles p;
  Random rng(seed);
  for (int i = 0; i < n; ++i) p.add(rng.uniform(-0.5, 0.5), rng.uniform(0.0, 0.8), rng.uniform(0.02, 0.06), 1000.0);
  return p;
}

std::vector<WallSegment> box() { return polyline({{-0.5, 1.0}, {-0.5, 0.0}, {0.5, 0.0}, {0.5, 1.0}}, WallTag::kOther); }

TEST(NeighborList, HoldsExactlyThePairsWithinTheSkinByBruteForce) {
  const Particles p = cloud(600, 7);
  const auto walls = box();
  const double skin = 0.01;
  std::set<std::pair<int, int>> want;
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    for (int k = i + 1; k < static_cast<int>(p.size()); ++k) {
      const double dx = p.x[k] - p.x[i], dy = p.y[k] - p.y[i], cut = p.r[i] + p.r[k] + skin;
      if (dx * dx + dy * dy < cut * cut) want.insert({i, k});
    }
  for (int threads : {1, 2}) {
    NeighborList nl;
    nl.build(p, walls, skin, threads);
    std::set<std::pair<int, int>> got;
    for (int i = 0; i < static_cast<int>(p.size()); ++i)
      for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        EXPECT_GT(nl.j[k], i);
        got.insert({i, nl.j[k]});
      }
    EXPECT_EQ(nl.j.size(), got.size()) << "a pair listed twice";
    EXPECT_EQ(got, want) << threads << " threads";
    std::size_t wall_pairs = 0;
    for (int i = 0; i < static_cast<int>(p.size()); ++i)
      for (int s = 0; s < static_cast<int>(walls.size()); ++s) {
        double nx, ny, ov, cx, cy;
        if (wall_contact(walls[s], p.x[i], p.y[i], p.r[i] + skin, nx, ny, ov, cx, cy)) ++wall_pairs;
      }
    EXPECT_EQ(nl.wseg.size(), wall_pairs);
    // Cross pairs of chunk c: j in chunk c, ascending.
    for (int c = 0; c < nl.chunks; ++c)
      for (int q = nl.cross_start[c]; q < nl.cross_start[c + 1]; ++q) {
        EXPECT_GE(nl.cross_j[q], nl.bound[c]);
        EXPECT_LT(nl.cross_j[q], nl.bound[c + 1]);
        if (q > nl.cross_start[c]) {
          EXPECT_LE(nl.cross_j[q - 1], nl.cross_j[q]);
        }
      }
  }
}

TEST(NeighborList, HistoryFollowsItsPairAcrossARebuild) {
  Particles p = cloud(300, 11);
  NeighborList nl;
  nl.build(p, box(), 0.01, 1);
  ASSERT_FALSE(nl.j.empty());
  // Mark every pair's history with a value that names the pair.
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      nl.xi[k] = 1000.0 * i + nl.j[k];
      nl.roll[k] = -nl.xi[k];
    }
  for (double& x : p.x) x += 1e-4;  // a small shift: the same pairs, other cells possibly
  nl.build(p, box(), 0.01, 2);
  std::size_t carried = 0;
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      EXPECT_EQ(nl.xi[k], 1000.0 * i + nl.j[k]);
      EXPECT_EQ(nl.roll[k], -nl.xi[k]);
      ++carried;
    }
  EXPECT_GT(carried, 100u);
  nl.build(p, box(), 0.01, 1, /*track_roll=*/false);
  EXPECT_TRUE(nl.roll.empty());
  EXPECT_TRUE(nl.wroll.empty());
  for (int i = 0; i < static_cast<int>(p.size()); ++i)  // the tangential history stays
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) EXPECT_EQ(nl.xi[k], 1000.0 * i + nl.j[k]);
}

}  // namespace
}  // namespace silo::dem

// The per-particle reach of the Verlet list (NeighborList, adaptive): the fast discs of a stream
// get a wider skin, and no contact is ever missed. Checked against brute force over all pairs:
// the list holds exactly the pairs within r_i + r_j + s_i + s_j, and during a fast stream
// falling onto a bed every touching pair is listed and the force on every disc equals the
// all-pairs sum at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

#include "silo/core/random.hpp"
#include "silo/dem/checkpoint.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/linear_spring_dashpot.hpp"
#include "silo/dem/neighbor_list.hpp"

namespace silo::dem {
namespace {

constexpr double kRho = 1190.0, kD = 0.01;
constexpr int kBed = 160;  // discs of the bed; the stream follows

std::vector<WallSegment> tall_box(double hw) {
  return polyline({{-hw, 0.6}, {-hw, 0.0}, {hw, 0.0}, {hw, 0.6}}, WallTag::kOther);
}

TEST(AdaptiveSkin, ListHoldsExactlyThePairsWithinTheSumOfTheReaches) {
  // 500 discs at 0.1-1 m/s, 25 of them at 5-20 m/s: those get reaches above skin/2.
  Particles p;
  Random rng(11);
  for (int i = 0; i < 525; ++i) {
    const double v = i % 21 == 0 ? rng.uniform(5.0, 20.0) : rng.uniform(0.1, 1.0);
    const double a = rng.uniform(0.0, 6.28);
    p.add(rng.uniform(-0.5, 0.5), rng.uniform(0.0, 0.8), rng.uniform(0.02, 0.06), 1000.0, v * std::cos(a),
          v * std::sin(a));
  }
  const auto walls = tall_box(0.5);
  const double skin = 0.01;
  for (int threads : {1, 2}) {
    NeighborList nl;
    nl.build(p, walls, skin, threads, true, /*adaptive=*/true);
    ASSERT_EQ(nl.reach2.size(), p.size());
    EXPECT_GT(nl.wide, 0) << "no particle got a reach above skin/2: the test would prove nothing";
    std::set<std::pair<int, int>> want, got;
    for (int i = 0; i < static_cast<int>(p.size()); ++i) {
      EXPECT_GE(nl.reach2[i], 0.25 * skin * skin);
      EXPECT_LE(nl.reach2[i], 4.0 * skin * skin * (1 + 1e-12));
      for (int k = i + 1; k < static_cast<int>(p.size()); ++k) {
        const double dx = p.x[k] - p.x[i], dy = p.y[k] - p.y[i];
        const double cut = p.r[i] + p.r[k] + std::sqrt(nl.reach2[i]) + std::sqrt(nl.reach2[k]);
        const double d2 = dx * dx + dy * dy;
        // Pairs within rounding of the cut-off may go either way.
        if (std::fabs(d2 - cut * cut) < 1e-12 * cut * cut) continue;
        if (d2 < cut * cut) want.insert({i, k});
      }
      for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        EXPECT_GT(nl.j[k], i);
        got.insert({i, nl.j[k]});
      }
    }
    EXPECT_EQ(nl.j.size(), got.size()) << "a pair listed twice";
    for (const auto& q : want) EXPECT_TRUE(got.count(q)) << "missing pair " << q.first << "-" << q.second;
    for (const auto& q : got) {
      const int i = q.first, k = q.second;
      const double dx = p.x[k] - p.x[i], dy = p.y[k] - p.y[i];
      const double cut = p.r[i] + p.r[k] + std::sqrt(nl.reach2[i]) + std::sqrt(nl.reach2[k]);
      EXPECT_LT(dx * dx + dy * dy, cut * cut * (1 + 1e-12)) << "pair beyond the reaches";
    }
  }
}

// Frictionless, undamped discs: the force on each disc is then a function of the positions
// alone (linear spring f_n = k_n overlap, linear_spring_dashpot.hpp).
EngineConfig stream_config(bool adaptive, int threads) {
  EngineConfig c;
  c.pp.kn = 1e7;
  c.pp.ks = 1e6;
  c.pp.mu = 0.0;
  c.pp.cn = 0.0;
  c.pp.cs = 0.0;
  c.pw = c.pp;
  c.skin = 0.2 * kD;
  const double m_min = kRho * 3.14159 * 0.81 * kD * kD / 4.0;
  c.dt = 0.05 * std::sqrt(m_min / c.pp.kn);
  c.adaptive_skin = adaptive;
  c.threads = threads;
  return c;
}

constexpr double kHw = 0.1;

// A bed of 160 discs at rest and a stream of 40 at 4-10 m/s aimed at it.
std::unique_ptr<Engine> stream_onto_bed(bool adaptive, int threads = 1) {
  auto eng = std::make_unique<Engine>(stream_config(adaptive, threads), tall_box(kHw));
  Random rng(5);
  for (int row = 0; row < 10; ++row)
    for (int col = 0; col < 16; ++col)
      eng->add_particle(-kHw + 0.0065 + 0.0124 * col, 0.0062 + 0.0124 * row, kD * rng.uniform(0.9, 1.1), kRho);
  for (int q = 0; q < 40; ++q)
    eng->add_particle(rng.uniform(-0.06, 0.06), 0.14 + 0.005 * q, kD * rng.uniform(0.9, 1.1), kRho,
                      rng.uniform(-0.5, 0.5), -rng.uniform(4.0, 10.0));
  return eng;
}

TEST(AdaptiveSkin, FastStreamOntoABedMissesNoContactByBruteForce) {
  // After every step the force on each disc must equal the all-pairs sum up to rounding (1e-9
  // of the largest contact force on the disc).
  const EngineConfig c = stream_config(true, 1);
  const auto walls = tall_box(kHw);
  auto make = [](bool adaptive) { return stream_onto_bed(adaptive); };
  auto eng = make(true);
  const Particles& p = eng->particles();
  const int n = static_cast<int>(p.size());
  std::vector<double> bx(n), by(n), scale(n);
  std::int64_t stream_contacts = 0;  // contact-steps of a stream disc
  const int steps = 6000;
  for (int s = 0; s < steps; ++s) {
    eng->run(1);
    std::size_t touching = 0;
    for (int i = 0; i < n; ++i) {
      bx[i] = 0.0;
      by[i] = -p.m[i] * c.gravity;
      scale[i] = p.m[i] * c.gravity;
    }
    for (int i = 0; i < n; ++i) {
      for (int k = i + 1; k < n; ++k) {
        const double dx = p.x[k] - p.x[i], dy = p.y[k] - p.y[i], rs = p.r[i] + p.r[k];
        const double d2 = dx * dx + dy * dy;
        if (d2 >= rs * rs) continue;
        ++touching;
        if (k >= kBed) ++stream_contacts;
        const double d = std::sqrt(d2), fn = c.pp.kn * (rs - d);
        bx[i] -= fn * dx / d;
        by[i] -= fn * dy / d;
        bx[k] += fn * dx / d;
        by[k] += fn * dy / d;
        scale[i] = std::max(scale[i], fn);
        scale[k] = std::max(scale[k], fn);
      }
      for (const WallSegment& w : walls) {
        double nx, ny, ov, qx, qy;
        if (!wall_contact(w, p.x[i], p.y[i], p.r[i], nx, ny, ov, qx, qy)) continue;
        const double fn = c.pw.kn * ov;
        bx[i] -= fn * nx;
        by[i] -= fn * ny;
        scale[i] = std::max(scale[i], fn);
      }
    }
    ASSERT_EQ(eng->contact_count(), touching) << "a touching pair is not in the list at step " << s + 1;
    for (int i = 0; i < n; ++i) {
      ASSERT_NEAR(p.fx[i], bx[i], 1e-9 * scale[i]) << "disc " << i << " at step " << s + 1;
      ASSERT_NEAR(p.fy[i], by[i], 1e-9 * scale[i]) << "disc " << i << " at step " << s + 1;
    }
  }
  // A contact lasts about pi sqrt(m_eff / k_n) = 50 steps: at least 20 impacts of the stream.
  EXPECT_GT(stream_contacts, 20 * 50) << "the stream hardly reached the bed";
  // The point of the wider reaches: the stream no longer sets the rebuild rate.
  auto plain = make(false);
  plain->run(steps);
  EXPECT_LT(eng->rebuilds(), plain->rebuilds());
  std::cout << "stream contact-steps " << stream_contacts << ", rebuilds " << eng->rebuilds()
            << " (textbook skin/2 criterion: " << plain->rebuilds() << ")\n";
}

TEST(AdaptiveSkin, SameStateForRepeatsAndAcrossACheckpoint) {
  // The reaches depend only on the state, and they travel in the checkpoint: for one thread
  // count, a repeat and a run resumed halfway give the same state bit for bit (across thread
  // counts the order of a few force sums differs, as for the plain lists: not promised).
  for (int threads : {1, 2}) {
    auto whole = stream_onto_bed(true, threads);
    whole->run(3000);
    auto again = stream_onto_bed(true, threads);
    again->run(3000);
    EXPECT_EQ(whole->state_hash(), again->state_hash()) << threads << " threads";
    auto first = stream_onto_bed(true, threads);
    first->run(1500);
    std::stringstream buf;
    save_checkpoint(*first, buf);
    Engine resumed(stream_config(true, threads), tall_box(kHw));
    load_checkpoint(resumed, buf);
    resumed.run(1500);
    EXPECT_EQ(resumed.state_hash(), whole->state_hash()) << threads << " threads";
    EXPECT_EQ(resumed.rebuilds(), whole->rebuilds()) << threads << " threads";
  }
}

}  // namespace
}  // namespace silo::dem

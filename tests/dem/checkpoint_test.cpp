// A run resumed from a checkpoint reproduces the uninterrupted run exactly (state hash), also
// across list rebuilds, for one and for two threads; another thread count is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "silo/dem/checkpoint.hpp"
#include "silo/dem/engine.hpp"

namespace silo::dem {
namespace {

EngineConfig config(int threads) {
  EngineConfig c;
  c.pp.kn = 1e6;
  c.pp.ks = 1e5;
  c.pp.mu = 0.43;
  c.pp.cn = 150;
  c.pp.mu_roll = 0.05;
  c.pw = c.pp;
  c.skin = 0.002;
  c.dt = 0.15 * std::sqrt(1190.0 * std::numbers::pi * 0.009 * 0.009 / 4.0 / 1e6);
  c.threads = threads;
  return c;
}

std::vector<WallSegment> box() { return build_silo_walls({0.1, 1.0, 0.0, 0.0}); }

void populate(Engine& e) {
  Random rng(5);
  for (int i = 0; i < 300; ++i)
    e.add_particle(-0.045 + 0.0095 * (i % 10), 0.01 + 0.011 * (i / 10), 0.009 + 0.002 * rng.uniform(), 1190.0,
                   rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
}

TEST(Checkpoint, ResumedRunEqualsUninterruptedRun) {
  for (int threads : {1, 2}) {
    Engine whole(config(threads), box());
    populate(whole);
    whole.run(1200);
    Engine first(config(threads), box());
    populate(first);
    first.run(600);
    std::stringstream buf;
    save_checkpoint(first, buf);
    Engine resumed(config(threads), box());
    load_checkpoint(resumed, buf);
    EXPECT_EQ(resumed.step(), 600);
    resumed.run(600);
    EXPECT_EQ(resumed.state_hash(), whole.state_hash()) << threads << " threads";
    EXPECT_EQ(resumed.rebuilds(), whole.rebuilds());
    EXPECT_GT(whole.rebuilds(), 2);  // the resumed part crossed list rebuilds
    std::stringstream again;
    save_checkpoint(first, again);
    Engine other(config(3 - threads), box());
    EXPECT_THROW(load_checkpoint(other, again), InputError);
  }
}

TEST(Checkpoint, RefusesAForeignFileAndAnotherTimeStep) {
  Engine e(config(1), box());
  std::stringstream junk("not a checkpoint at all");
  EXPECT_THROW(load_checkpoint(e, junk), InputError);
  std::stringstream buf;
  save_checkpoint(e, buf);
  EngineConfig other = config(1);
  other.dt *= 0.5;
  Engine f(other, box());
  EXPECT_THROW(load_checkpoint(f, buf), InputError);
}

}  // namespace
}  // namespace silo::dem

// Conservation laws and closed forms through the engine: energy without damping, a sliding disc
// that ends rolling, a block on an incline below and above the friction angle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silo/core/error.hpp"
#include "silo/core/random.hpp"
#include "silo/dem/engine.hpp"

namespace silo::dem {
namespace {

constexpr double kRho = 1190.0, kD = 0.01;
double disc_mass(double d) { return kRho * std::numbers::pi * d * d / 4.0; }

TEST(Energy, ConservedWithoutDamping) {
  // 200 frictionless, undamped discs bouncing in a closed box under gravity. Velocity Verlet is
  // symplectic: the energy error stays bounded, of order (w dt)^2/8 of the contact energy, with
  // w dt = 0.05 sqrt(2) (dt = 0.05 sqrt(m/k), m_eff = m/2): 1e-3 of it. We allow 2e-3 of the
  // total mechanical energy measured from the box floor.
  EngineConfig c;
  c.pp.kn = 1e6;
  c.pp.ks = 1e5;
  c.pp.mu = 0.0;
  c.pp.cn = 0.0;
  c.pw = c.pp;
  c.skin = 0.2 * kD;
  c.dt = 0.05 * std::sqrt(disc_mass(0.9 * kD) / 1e6);
  const double hw = 0.1;
  std::vector<WallSegment> walls;
  for (auto s : polyline({{-hw, 0.5}, {-hw, 0.0}, {hw, 0.0}, {hw, 0.5}}, WallTag::kOther)) walls.push_back(s);
  Engine eng(c, walls);
  Random rng(7);
  for (int i = 0; i < 200; ++i) {
    const int row = i / 10, col = i % 10;
    eng.add_particle(-hw + 0.01 + 0.02 * col, 0.02 + 0.015 * row, kD * (0.9 + 0.2 * rng.uniform()), kRho,
                     rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
  }
  eng.run(1);
  auto energy = [&] { return eng.kinetic_energy() + eng.gravitational_energy() + eng.elastic_energy(); };
  const double e0 = energy();
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    eng.run(500);
    worst = std::max(worst, std::fabs(energy() - e0));
  }
  EXPECT_LT(worst, 2e-3 * e0) << "after " << eng.step() << " steps";
}

// A disc on a flat wall, mu = 0.3, restitution 0.3 (the sliding-disc tests below).
EngineConfig sliding_disc_config() {
  EngineConfig c;
  c.pp.kn = 1e6;
  c.pp.ks = 1e5;
  c.pp.mu = 0.3;
  c.pw = c.pp;
  const double m = disc_mass(kD);
  c.pw.cn = damping_from_restitution(0.3, m, c.pw.kn);
  c.pw.cs = 0.2 * c.pw.cn;  // damps the stick oscillation; no effect once rolling (v_t = 0)
  c.skin = 0.2 * kD;
  c.dt = 0.1 * std::sqrt(m / c.pw.kn);
  return c;
}

TEST(SlidingDisc, EndsRollingAtTwoThirdsOfTheInitialSpeed) {
  // A disc thrown without spin slides on a flat wall until it rolls. Angular momentum about the
  // contact point is conserved (friction and the normal force act through it, gravity balances
  // the normal force), so m v0 r = m v r + I v / r: v = v0 / (1 + I/(m r^2)) = 2/3 v0 (I = m r^2/2).
  const EngineConfig c = sliding_disc_config();
  const double m = disc_mass(kD);
  Engine eng(c, {WallSegment{-10, 0, 10, 0, true, true, WallTag::kBase, true}});
  const double v0 = 1.0;
  eng.add_particle(0.0, 0.5 * kD - m * 9.81 / c.pw.kn, kD, kRho, v0, 0.0);
  // Slip ends at t = v0/(3 mu g) = 0.11 s; run 0.3 s.
  eng.run(static_cast<std::int64_t>(0.3 / c.dt));
  const auto& p = eng.particles();
  EXPECT_NEAR(p.vx[0], 2.0 / 3.0 * v0, 1e-3 * v0);
  EXPECT_NEAR(p.w[0] * p.r[0], -p.vx[0], 1e-3 * v0);  // rolling: v = -w r (clockwise)
}

TEST(SlidingDisc, OnABeltEndsRollingAtAThirdOfTheBeltSpeed) {
  // A disc at rest on a belt (a wall whose surface moves at u, Engine::set_wall_velocity) is the
  // disc above thrown at -u in the belt's frame: it ends rolling on the belt at -2/3 u relative
  // to it, i.e. at u/3 (Galilean invariance of the contact law, which sees relative velocities
  // only). A wall seen at rest would leave the disc at rest.
  const EngineConfig c = sliding_disc_config();
  const double m = disc_mass(kD);
  Engine eng(c, {WallSegment{-10, 0, 10, 0, true, true, WallTag::kBase, true}});
  const double u = 1.0;
  eng.set_wall_velocity(0, u, 0.0);
  eng.add_particle(0.0, 0.5 * kD - m * 9.81 / c.pw.kn, kD, kRho, 0.0, 0.0);
  eng.run(static_cast<std::int64_t>(0.3 / c.dt));  // slip ends at u / (3 mu g) = 0.11 s
  const auto& p = eng.particles();
  EXPECT_NEAR(p.vx[0], u / 3.0, 1e-3 * u);
  EXPECT_NEAR(p.w[0] * p.r[0], u - p.vx[0], 1e-3 * u);  // rolling on the belt: v - u = -w r
  EXPECT_THROW(eng.set_wall_velocity(1, u, 0.0), InputError);
}

TEST(SlidingDisc, OnAFrictionlessWallOfItsOwnKeepsSliding) {
  // The disc above on a wall given friction 0 (Engine::set_wall_friction) while pw.mu = 0.3: no
  // tangential force, so it keeps v0 and no spin; an engine that used pw.mu would end it rolling at
  // 2/3 v0.
  const EngineConfig c = sliding_disc_config();
  const double m = disc_mass(kD);
  Engine eng(c, {WallSegment{-10, 0, 10, 0, true, true, WallTag::kBase, true}});
  eng.set_wall_friction(0, 0.0);
  const double v0 = 1.0;
  eng.add_particle(0.0, 0.5 * kD - m * 9.81 / c.pw.kn, kD, kRho, v0, 0.0);
  eng.run(static_cast<std::int64_t>(0.3 / c.dt));
  const auto& p = eng.particles();
  EXPECT_NEAR(p.vx[0], v0, 1e-9 * v0);
  EXPECT_NEAR(p.w[0], 0.0, 1e-9);
  EXPECT_THROW(eng.set_wall_friction(0, -0.1), InputError);
}

struct InclineResult {
  double displacement = 0.0;  // along the slope, m
  double speed_late = 0.0, accel = 0.0;
};

InclineResult slide_on_incline(double theta, double mu) {
  EngineConfig c;
  c.pp.kn = 1e6;
  c.pp.ks = 1e5;
  c.pp.mu = mu;
  c.pw = c.pp;
  const double m = disc_mass(kD);
  c.pw.cn = damping_from_restitution(0.3, m, c.pw.kn);
  c.pw.cs = 0.2 * c.pw.cn;
  c.lock_rotation = true;
  c.skin = 0.2 * kD;
  c.dt = 0.1 * std::sqrt(m / c.pw.kn);
  const double L = 5.0, s = std::sin(theta), co = std::cos(theta);
  // Slope falling to the right: direction down the slope (co, -s), outward normal (s, co).
  Engine eng(c, {WallSegment{-L * co, L * s, L * co, -L * s, true, true, WallTag::kOther, true}});
  const double r = 0.5 * kD, rest = r - m * 9.81 * co / c.pw.kn;
  eng.add_particle(rest * s, rest * co, kD, kRho, 0.0, 0.0);
  const auto& p = eng.particles();
  auto along = [&] { return p.x[0] * co - p.y[0] * s; };
  auto speed = [&] { return p.vx[0] * co - p.vy[0] * s; };
  const double x0 = along();
  const std::int64_t n = static_cast<std::int64_t>(0.1 / c.dt);
  eng.run(n);
  const double v1 = speed(), t1 = eng.time();
  eng.run(n);
  InclineResult out;
  out.speed_late = speed();
  out.accel = (out.speed_late - v1) / (eng.time() - t1);
  out.displacement = along() - x0;
  return out;
}

TEST(Incline, StaysBelowAndSlidesAboveTheFrictionAngle) {
  const double mu = 0.4, g = 9.81;
  const double m = disc_mass(kD);
  {
    const double theta = std::atan(0.8 * mu);
    const InclineResult r = slide_on_incline(theta, mu);
    // At rest: only the tangential spring's static elongation m g sin(theta)/k_s, which the
    // first bounce can at most double.
    EXPECT_LT(std::fabs(r.displacement), 2.0 * m * g * std::sin(theta) / 1e5);
    EXPECT_LT(std::fabs(r.speed_late), 1e-6);
  }
  {
    const double theta = std::atan(1.25 * mu);
    const InclineResult r = slide_on_incline(theta, mu);
    const double a = g * (std::sin(theta) - mu * std::cos(theta));
    EXPECT_NEAR(r.accel, a, 1e-3 * a);  // steady sliding: exact up to round-off
  }
}

}  // namespace
}  // namespace silo::dem

// Discharge verification (docs/benchmark.md "FEM discharge"): equilibrium at every converged step, the gate reaction
// falling monotonically to a residual, a stagnant zone beside the outlet of the flat-bottomed
// silo, mass flow in the 14 deg hopper as Jenike's criterion predicts, and the Jenike limit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sand_silo_fixture.hpp"
#include "silo/core/error.hpp"
#include "silo/fem/silo_discharge.hpp"

namespace silo::fem {
namespace {

FillOptions sand(bool hopper) { return test::table1_sand_silo(hopper); }

// One run of each, shared by the tests (each is under a second in Release).
const DischargeResult& flat() {
  static const DischargeResult r = run_discharge(sand(false), DischargeOptions{}, nullptr);
  return r;
}
const DischargeResult& hopper() {
  static const DischargeResult r = run_discharge(sand(true), DischargeOptions{}, nullptr);
  return r;
}

void expect_equilibrium_at_every_step(const DischargeResult& r) {
  ASSERT_TRUE(r.filled.converged) << r.message;
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_GE(r.steps.size(), 2u);
  // Each converged step has |residual| <= tol * force scale, the force scale being at most
  // the weight times the square root of the number of loaded dofs; the imbalance of the
  // vertical forces summed over the nodes is bounded by that times sqrt(dofs) again.
  const double dofs = r.filled.degrees_of_freedom;
  const double bound = sand(false).solver.tolerance * dofs;
  for (const auto& st : r.steps) EXPECT_LT(st.equilibrium_error, bound) << "gate at " << st.displacement << " m";
}

TEST(SiloDischarge, EquilibriumAtEveryConvergedStepFlatBottom) { expect_equilibrium_at_every_step(flat()); }
TEST(SiloDischarge, EquilibriumAtEveryConvergedStepHopper) { expect_equilibrium_at_every_step(hopper()); }

void expect_reaction_falls_to_residual(const DischargeResult& r) {
  ASSERT_TRUE(r.converged) << r.message;
  const double r0 = r.steps.front().reaction;
  ASSERT_GT(r0, 0.0);
  std::size_t k_min = 0;
  for (std::size_t k = 1; k < r.steps.size(); ++k)
    if (r.steps[k].reaction < r.steps[k_min].reaction) k_min = k;
  // Falls monotonically to its minimum ...
  for (std::size_t k = 1; k <= k_min; ++k) EXPECT_LT(r.steps[k].reaction, r.steps[k - 1].reaction) << "step " << k;
  // ... which is reached within the elastic settlement range (a few mm, not the end). It lies
  // below the residual (measured: -3% of the filled load on this mesh, the held gate pulling
  // at its edge, then a rise to +3.5%), the trapdoor's minimum (Terzaghi 1936; Vardoulakis,
  // Graf & Gudehus 1981, Int. J. Numer. Anal. Meth. Geomech. 5:57-78), so "monotonic" holds up
  // to the minimum. From there the gate stays relieved by an order of magnitude, and over the
  // last quarter the reaction is stationary within the flow-initiation tolerance.
  EXPECT_LT(r.steps[k_min].displacement, 0.1 * r.steps.back().displacement);
  const double residual = r.steps.back().reaction;
  for (std::size_t k = k_min; k < r.steps.size(); ++k)
    EXPECT_LT(std::abs(r.steps[k].reaction), 0.1 * r0) << "step " << k;
  EXPECT_TRUE(r.flow_initiated);
  // The residual is a small part of the filled load: the walls and base carry the rest.
  EXPECT_LT(std::abs(residual), 0.1 * r0);
}

TEST(SiloDischarge, GateReactionFallsToResidualFlatBottom) { expect_reaction_falls_to_residual(flat()); }
TEST(SiloDischarge, GateReactionFallsToResidualHopper) { expect_reaction_falls_to_residual(hopper()); }

TEST(SiloDischarge, JenikeLimitClosedForm) {
  // delta = 35 deg, phi_w = 18 deg: (1 - sin 35)/(2 sin 35) = 0.37170, arccos = 68.178 deg,
  // theta_c = 90 - 34.089 - 18 = 37.911 deg (hand calculation); plane adds 8 deg.
  EXPECT_NEAR(jenike_mass_flow_limit(35 * kDeg, 18 * kDeg, false) / kDeg, 37.911, 0.01);
  EXPECT_NEAR(jenike_mass_flow_limit(35 * kDeg, 18 * kDeg, true) / kDeg, 45.911, 0.01);
}

TEST(SiloDischarge, FlatBottomFormsStagnantZoneBesideOutlet) {
  const DischargeResult& r = flat();
  ASSERT_TRUE(r.converged) << r.message;
  // Jenike: a flat bottom (half-angle 90 deg) is far beyond the mass-flow limit: funnel flow.
  EXPECT_GT(90.0 * kDeg, jenike_mass_flow_limit(35 * kDeg, 18 * kDeg, true));
  EXPECT_FALSE(r.mass_flow);
  const auto& m = r.discharged.mesh;
  const int ny = m.node_rows - 1, nxe = m.node_columns - 1;
  // Above the gate the solid flows; on the base at the wall (beside the outlet) it is stagnant.
  EXPECT_TRUE(r.flowing[0]);
  EXPECT_FALSE(r.flowing[(nxe - 1) * ny]);
  EXPECT_GT(r.stagnant_area, 0.0);
  // The stagnant zone is in the corner: every non-flowing element lies beside the base,
  // outside the outlet, below the effective transition.
  ASSERT_FALSE(std::isnan(r.effective_transition_height));
  EXPECT_GT(r.effective_transition_height, 0.0);
  for (std::size_t e = 0; e < r.flowing.size(); ++e) {
    if (r.flowing[e]) continue;
    const Eigen::Vector2d c = m.centroid(static_cast<int>(e));
    EXPECT_GT(c.x(), 0.5 * sand(false).mesh.outlet_width) << "element " << e;
    EXPECT_LT(c.y(), r.effective_transition_height) << "element " << e;
  }
  // The solid at the lowest wall node is (nearly) at rest, it slides above the transition.
  ASSERT_FALSE(r.wall_flow.empty());
  EXPECT_FALSE(r.wall_flow.front().sliding);
  EXPECT_TRUE(r.wall_flow.back().sliding);
}

TEST(SiloDischarge, HopperOf14DegreesFlowsInMassFlow) {
  const FillOptions o = sand(true);
  const double half_angle = std::atan(0.5 * (o.mesh.width - o.mesh.outlet_width) / o.mesh.hopper_height);
  EXPECT_NEAR(half_angle / kDeg, 14.04, 0.01);
  // Jenike predicts mass flow: 14 deg is well inside the plane-flow limit (46 deg for
  // delta = phi_i = 35 deg; the effective angle delta >= phi_i only raises it).
  EXPECT_LT(half_angle, jenike_mass_flow_limit(o.phi, std::atan(o.wall_mu), true));
  const DischargeResult& r = hopper();
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.mass_flow);
  int hopper_nodes = 0;
  for (const auto& w : r.wall_flow)
    if (w.kind == WallKind::kHopper && w.z < o.mesh.hopper_height - 1e-9) {  // transition: see mass_flow
      ++hopper_nodes;
      EXPECT_TRUE(w.sliding) << "hopper wall at z = " << w.z;
    }
  EXPECT_GT(hopper_nodes, 3);
}

TEST(SiloDischarge, RefinedHopperConvergesInMassFlow) {
  // 16 x 48 (a quarter of the columns across the outlet, 4 gate nodes): the mesh from which
  // the backtracking-only Newton stalled at the first gate increment; with the watchdog every
  // increment converges, in equilibrium, and the hopper still flows in mass flow.
  FillOptions o = sand(true);
  o.mesh.nx = 16;
  o.mesh.ny = 48;
  const DischargeResult r = run_discharge(o, DischargeOptions{}, nullptr);
  expect_equilibrium_at_every_step(r);
  EXPECT_TRUE(r.mass_flow);
  EXPECT_TRUE(r.flow_initiated);
}

// The extremes suite's FEM discharge base (data/extremes/fem_discharge_base.toml): the sand of
// sand(false) on the coarse 6 x 60 half mesh with the schema's column grading of 3.
FillOptions extremes_base() {
  FillOptions o = sand(false);
  o.mesh.nx = 6;
  o.mesh.ny = 60;
  o.mesh.grading = 3.0;
  return o;
}

TEST(SiloDischarge, RefusesAnElementRowOverTheGateTallerThanTheOutlet) {
  // 12 rows over a fill of about 19.5 m: rows of 1.6 m over a 1 m outlet (the suite's 6 x 18
  // case, rows of 1.08 m, pulled 1.03e4 N/m on the solid).
  FillOptions o = sand(false);
  o.mesh.ny = 12;
  try {
    (void)run_discharge(o, DischargeOptions{}, nullptr);
    FAIL() << "a 12-row mesh over a 1 m outlet ran";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fem.mesh.ny = 12"), std::string::npos) << m;
    EXPECT_NE(m.find("fem.mesh.ny >= "), std::string::npos) << m;
  }
}

TEST(SiloDischarge, HeldGateNeverPullsBeyondTheTensileStrength) {
  // phi = 60 deg, c = 1 kPa: the solid carries at most c cot(phi) = 577.4 Pa in tension, over
  // the half gate B/2 = 0.5 m: 288.7 N/m (closed form). On the base mesh in 40 gate steps the
  // held gate used to pull 1490 N/m along its path (bench/extremes_report.md); the discharge
  // now stops at the first step beyond the limit and says so, and no step it reports pulls more.
  FillOptions o = extremes_base();
  o.phi = o.psi = 60.0 * kDeg;
  DischargeOptions d;
  d.steps = 40;
  d.stop_on_gate_tension = true;
  const DischargeResult r = run_discharge(o, d, nullptr);
  ASSERT_TRUE(r.filled.converged) << r.message;
  EXPECT_NEAR(r.gate_pull_limit, 1000.0 / std::tan(60.0 * kDeg) * 0.5, 1e-9);
  EXPECT_TRUE(r.gate_tension_exceeded) << r.message;
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("tensile strength"), std::string::npos) << r.message;
  ASSERT_GE(r.steps.size(), 2u);
  for (std::size_t k = 0; k + 1 < r.steps.size(); ++k)
    EXPECT_GE(r.steps[k].reaction, -r.gate_pull_limit) << "step " << k;
  EXPECT_LT(r.steps.back().reaction, -r.gate_pull_limit);  // the step it stopped at
  // Without the stop the same run goes on and flags the pull.
  d.stop_on_gate_tension = false;
  const DischargeResult warned = run_discharge(o, d, nullptr);
  EXPECT_TRUE(warned.gate_tension_exceeded);
  EXPECT_GT(warned.steps.size(), r.steps.size());
}

TEST(SiloDischarge, SandOnTheBaseMeshConvergesWithinItsTensileStrength) {
  // The same mesh with phi = 35 deg and a gate lowered 0.01 m in 10 steps: with the watchdog
  // Newton alone it stopped after 6 cut-backs at 6 mm; retried with backtracking, every
  // increment converges, in equilibrium, and the gate stays within c cot(phi) B/2 = 714 N/m.
  DischargeOptions d;
  d.steps = 10;
  d.outlet_displacement = 0.01;
  const DischargeResult r = run_discharge(extremes_base(), d, nullptr);
  expect_equilibrium_at_every_step(r);
  EXPECT_NEAR(r.gate_pull_limit, 1000.0 / std::tan(35.0 * kDeg) * 0.5, 1e-9);
  for (const auto& st : r.steps) EXPECT_GE(st.reaction, -r.gate_pull_limit) << "gate at " << st.displacement << " m";
  EXPECT_FALSE(r.gate_tension_exceeded);
}

TEST(SiloDischarge, OneGateStepConvergesThroughThePseudoTransientFallback) {
  // 0.05 m of the gate in one increment on the base mesh: the increment is cut back to 0.0125 m
  // and then doubled, and at 0.05 m neither the watchdog Newton nor backtracking converges
  // (measured: both stall at a residual far above the tolerance). Before the pseudo-transient
  // fallback the same run with 0.1 m stopped there after 6 cut-backs (bench/extremes_report.md,
  // "1 gate step"); it must now reach the end, in equilibrium at every step, with the fallback
  // named in the step that needed it. (0.05 m rather than 0.1 m: the same hard increment, and a
  // quarter less time.)
  DischargeOptions d;
  d.steps = 1;
  d.outlet_displacement = 0.05;
  std::ostringstream log;
  const DischargeResult r = run_discharge(extremes_base(), d, &log);
  expect_equilibrium_at_every_step(r);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_NEAR(r.steps.back().displacement, 0.05, 1e-12);
  // fallback 2: the watchdog Newton and backtracking (tried first) both failed on an increment.
  EXPECT_EQ(r.steps.back().fallback, 2);
  EXPECT_NE(log.str().find("converged by the fallback pseudo-transient continuation"), std::string::npos) << log.str();
  // The held gate is relieved by an order of magnitude, as on the 20-step path
  // (GateReactionFallsToResidual); the residual itself may differ, a one-step path being
  // another loading history of a path-dependent solid.
  EXPECT_LT(std::abs(r.steps.back().reaction), 0.1 * r.steps.front().reaction);
}

// The ex3 hopper as its scene meshes it (20 x 60 there; graded towards the outlet, 10 gravity steps).
FillOptions ex3_hopper(int nx = 20, int ny = 60) {
  FillOptions o = sand(true);
  o.mesh.nx = nx;
  o.mesh.ny = ny;
  o.mesh.grading = 3.0;
  o.gravity_steps = 10;
  return o;
}
TEST(SiloDischarge, CyclingIncrementStopsEarlyAndSaysWhy) {
  // The psi = 0 hopper on the scene's 20 x 60 mesh (bench/fem_discharge_results.md): at the
  // first gate increment the Newton iterates cycle at the re-entrant corner and their residual
  // halves with the increment, so the 6 cut-backs cannot reach the tolerance (15 more halvings
  // needed, measured). The discharge must stop at the second halving that shows it,
  // naming the cycle, instead of spending all cut-backs (each with its Newton variants). The
  // pseudo-transient fallback is off to keep the test short; it does not pass this increment
  // either (measured: 400 iterations at each of the 7 increments).
  FillOptions o = ex3_hopper();
  o.solver.fallback_iterations = 0;
  DischargeOptions d;
  d.psi = 0.0;
  const DischargeResult r = run_discharge(o, d, nullptr);
  ASSERT_TRUE(r.filled.converged) << r.filled.message;
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.cycle_detected) << r.message;
  EXPECT_NE(r.message.find("in proportion to the increment"), std::string::npos) << r.message;
  // Three increments (the first, its half and its quarter: two halvings that each halved the
  // residual), each with the watchdog Newton and backtracking; the 6 cut-backs would take 7.
  const int its = r.newton_iterations - r.filled.newton_iterations;
  EXPECT_LE(its, 3 * 2 * o.solver.max_iterations);
}

TEST(SiloDischarge, CompressionOnlyGateNeverPullsWhereTheHeldGateDoes) {
  // The ex3 scene (psi = 5 deg during the discharge) on its 20 x 60 mesh: the held gate ends
  // pulling on the solid (measured -1153 N/m, bench/fem_discharge_results.md); the
  // compression-only gate never pulls at any step, still flows in mass flow, and the solid
  // does not hang over the outlet.
  FillOptions o = ex3_hopper();
  DischargeOptions d;
  d.psi = 5.0 * kDeg;
  const DischargeResult held = run_discharge(o, d, nullptr);
  ASSERT_TRUE(held.converged) << held.message;
  EXPECT_LT(held.steps.back().reaction, 0.0);
  d.unilateral_gate = true;
  const DischargeResult r = run_discharge(o, d, nullptr);
  expect_equilibrium_at_every_step(r);
  for (const auto& st : r.steps) EXPECT_GE(st.reaction, 0.0) << "gate at " << st.displacement << " m";
  for (const auto& w : r.discharged.wall) {
    if (w.kind == WallKind::kBase) {
      EXPECT_GE(w.pressure, 0.0) << "gate node at x = " << w.x;
    }
  }
  EXPECT_TRUE(r.mass_flow);
  EXPECT_FALSE(r.solid_hangs);
  EXPECT_TRUE(r.flow_initiated);
}

TEST(SiloDischarge, CompressionOnlyGateEqualsTheHeldGateWhileEveryGateNodePushes) {
  // The first 0.2 mm of the gate's travel on the flat bottom, where every gate node still
  // pushes on the solid (checked below: all compression-only contacts closed): the two gates
  // are the same support but for the penalty's compliance. The compression-only gate starts
  // unloaded at the filled state and takes the gate load by a penetration p / k_n, an extra
  // lowering that moves its reaction along the reaction's slope dR/d(delta) (measured from the
  // held gate's first step); the difference is bounded by twice that estimate (measured: 1.1
  // times the estimate).
  FillOptions o = sand(false);
  DischargeOptions d;
  d.outlet_displacement = 2e-4;
  d.steps = 2;
  const DischargeResult held = run_discharge(o, d, nullptr);
  d.unilateral_gate = true;
  const DischargeResult r = run_discharge(o, d, nullptr);
  ASSERT_TRUE(held.converged && r.converged) << held.message << r.message;
  ASSERT_EQ(held.steps.size(), r.steps.size());
  int gate_nodes = 0;
  for (const auto& w : r.discharged.wall)
    if (w.kind == WallKind::kBase) {
      ++gate_nodes;
      EXPECT_GT(w.pressure, 0.0) << "gate node at x = " << w.x;
    }
  EXPECT_EQ(gate_nodes, static_cast<int>(r.outlet_nodes.size()));
  const double slope = (held.steps[0].reaction - held.steps[1].reaction) / held.steps[1].displacement;  // N/m per m
  const double half_b = 0.5 * o.mesh.outlet_width;
  for (std::size_t k = 1; k < r.steps.size(); ++k) {
    const double p_mean = held.steps[k].reaction / half_b;          // mean gate pressure, Pa
    const double penetration = p_mean / r.filled.normal_stiffness;  // m
    EXPECT_NEAR(r.steps[k].reaction, held.steps[k].reaction, 2.0 * slope * penetration) << "step " << k;
  }
}

TEST(SiloDischarge, CompressionOnlyGateFlagsASolidHangingOverTheOutlet) {
  // The ex3 scene on 12 x 36 with the compression-only gate: the solid separates from the gate
  // and hangs as an arch in the bottom element row (bench/fem_discharge_results.md: the gate
  // reaction falls to 0 and nothing flows); the result says so instead of reading as a flow.
  const FillOptions o = ex3_hopper(12, 36);
  DischargeOptions d;
  d.psi = 5.0 * kDeg;
  d.unilateral_gate = true;
  const DischargeResult r = run_discharge(o, d, nullptr);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.solid_hangs);
  EXPECT_FALSE(r.mass_flow);
  EXPECT_LT(std::abs(r.steps.back().reaction), 1e-3 * r.steps.front().reaction);  // the gate carries nothing
  EXPECT_FALSE(r.flow_initiated);  // the reaction fell because the solid hangs, not because it flows
}

}  // namespace
}  // namespace silo::fem

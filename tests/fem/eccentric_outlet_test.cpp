// An off-centre outlet (geometry.outlet_offset, fem/include/silo/fem/mesh.hpp): the mesh and its
// asymmetric hopper against their geometry, the filling with the outlet closed against the
// centred silo and Janssen on both walls, the full model's discharge against the half model's
// (a mirror check), and an eccentric hopper's discharge against Jenike's criterion per wall.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sand_silo_fixture.hpp"
#include "silo/core/error.hpp"
#include "silo/fem/discharge_flow.hpp"
#include "silo/fem/silo_discharge.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::fem {
namespace {

SiloMeshOptions eccentric_hopper_mesh() {
  SiloMeshOptions m;
  m.width = 5.0;
  m.hopper = true;
  m.hopper_height = 8.0;
  m.outlet_width = 1.0;
  m.outlet_offset = 1.25;
  m.half = false;
  m.nx = 20;
  m.ny = 30;
  m.mean_fill_height = 19.0;
  m.grading = 2.0;
  return m;
}

bool has_bottom_node_at(const Mesh& mesh, double x) {
  for (int i = 0; i < mesh.node_columns; ++i)
    if (std::abs(mesh.nodes[mesh.node(i, 0)].x() - x) < 1e-12) return true;
  return false;
}

TEST(EccentricOutlet, MeshFollowsTheAsymmetricHopper) {
  const SiloMeshOptions m = eccentric_hopper_mesh();
  const Mesh mesh = make_silo_mesh(m);
  // Outlet edges e_o -+ B/2 and centre e_o on nodes (the gate, the hopper walls' feet, the flow channel's start).
  EXPECT_TRUE(has_bottom_node_at(mesh, 0.75));
  EXPECT_TRUE(has_bottom_node_at(mesh, 1.75));
  EXPECT_TRUE(has_bottom_node_at(mesh, 1.25));
  // Each wall is straight from its outlet edge to its foot (+-W/2, h_t): half-way up at the
  // middle of its run, the left run 0.75 + 2.5 = 3.25 m, the right 2.5 - 1.75 = 0.75 m.
  EXPECT_DOUBLE_EQ(silo_bottom(m, 2.5), 8.0);
  EXPECT_DOUBLE_EQ(silo_bottom(m, -2.5), 8.0);
  EXPECT_NEAR(silo_bottom(m, 1.75 + 0.375), 4.0, 1e-12);
  EXPECT_NEAR(silo_bottom(m, 0.75 - 1.625), 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(silo_bottom(m, 1.0), 0.0);
  // Area: the hopper walls cut two triangles of height h_t whose runs sum to W - B whatever
  // e_o is, so the fill is W h_mean - h_t (W - B)/2 = 95 - 16 = 79 m^2; the bottom nodes lie on
  // the straight walls, so the quads tile it exactly (round-off only).
  double area = 0.0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) area += mesh.signed_area(e);
  EXPECT_NEAR(area, 79.0, 1e-10 * 79.0);
  // mirrored(): the left wall of e_o is the right wall of -e_o.
  EXPECT_DOUBLE_EQ(silo_bottom(mirrored(m), 0.875), silo_bottom(m, -0.875));
}

TEST(EccentricOutlet, FlowContinuityUsesTheSectionBetweenTheTwoWalls) {
  // Half-way up the asymmetric hopper of MeshFollowsTheAsymmetricHopper the walls stand at
  // x = 1.75 + 0.75/2 = 2.125 m and x = 0.75 - 3.25/2 = -0.875 m: a section 3 m wide, through
  // which the outlet's flux B per unit gate speed passes at the mean speed 1/3; on the vertical
  // wall the section is W = 5 m (speed 0.2), as for the centred outlet (0.5 B / 2.5 m).
  const SiloMeshOptions m = eccentric_hopper_mesh();
  EXPECT_NEAR(wall_abscissa(m, 4.0, 1), 2.125, 1e-12);
  EXPECT_NEAR(wall_abscissa(m, 4.0, -1), -0.875, 1e-12);
  EXPECT_NEAR(continuity_mean_speed(m, 4.0), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(continuity_mean_speed(m, 12.0), 0.2, 1e-12);
  SiloMeshOptions centred = m;
  centred.outlet_offset = 0.0;
  EXPECT_NEAR(continuity_mean_speed(centred, 12.0), 0.2, 1e-12);
}

TEST(EccentricOutlet, MeshRefusesAHalfModelAndAnOutletPastTheWall) {
  SiloMeshOptions m = eccentric_hopper_mesh();
  m.half = true;
  EXPECT_THROW(make_silo_mesh(m), InputError);
  m = eccentric_hopper_mesh();
  m.outlet_offset = 2.01;  // the outlet's right edge beyond W/2
  EXPECT_THROW(make_silo_mesh(m), InputError);
}

TEST(EccentricOutlet, FlatBottomTakesAnOutletBesideTheWall) {
  // e_o = (W - B)/2: the outlet's right edge at the wall, the base still tiled by the quads.
  SiloMeshOptions m = eccentric_hopper_mesh();
  m.hopper = false;
  m.outlet_offset = 2.0;
  const Mesh mesh = make_silo_mesh(m);
  EXPECT_TRUE(has_bottom_node_at(mesh, 1.5));
  EXPECT_TRUE(has_bottom_node_at(mesh, 2.0));
  double area = 0.0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) area += mesh.signed_area(e);
  EXPECT_NEAR(area, 5.0 * 19.0, 1e-10 * 95.0);
}

// A slender elastic fill on a smooth base (tests/fem/silo_fill_test.cpp's Janssen case): its
// wall slips over the middle 80% of the height.
FillOptions slender_elastic(double outlet_offset) {
  FillOptions o;
  o.mesh.width = 2.0;
  o.mesh.mean_fill_height = 30.0;
  o.mesh.outlet_width = 0.5;
  o.mesh.outlet_offset = outlet_offset;
  o.mesh.half = outlet_offset == 0.0;
  o.mesh.nx = o.mesh.half ? 8 : 16;
  o.mesh.ny = 90;
  o.elastic.young = 2e7;
  o.elastic.poisson = 0.3;
  o.unit_weight = 14e3;
  o.gravity_steps = 1;
  o.model = MaterialModel::kElastic;
  o.base = BaseCondition::kSmooth;
  return o;
}

TEST(EccentricOutlet, ClosedOutletFillsAsTheCentredSiloOnBothWalls) {
  // The outlet is closed while the silo fills, so its position changes only the mesh: both
  // walls of the eccentric silo (e_o = 0.5 m, the outlet's edge 0.25 m from the right wall)
  // carry the centred silo's pressure. Tolerance 2%: the FEM's verified error against plane
  // Janssen on this fill (SiloFill.SlippingWallFollowsJanssenWithItsOwnK), each wall checked
  // against Janssen with the model's own k too.
  const FillOptions oc = slender_elastic(0.0), oe = slender_elastic(0.5);
  const FillResult c = run_fill(oc), e = run_fill(oe);
  ASSERT_TRUE(c.converged && e.converged) << c.message << e.message;
  const double h = oc.mesh.mean_fill_height, w = oc.mesh.width, mu = oc.wall_mu;
  const auto centred = wall_profile(c, 1);
  for (int side : {1, -1}) {
    const auto prof = wall_profile(e, side);
    ASSERT_EQ(prof.size(), centred.size());
    double ksum = 0.0;
    int count = 0;
    for (const auto& s : prof)
      if (s.z >= 0.1 * h && s.z <= 0.9 * h) {
        ksum += s.pressure / mean_vertical_stress(e, s.z);
        ++count;
      }
    ASSERT_GT(count, 10);
    const double k = ksum / count;
    for (std::size_t i = 0; i < prof.size(); ++i) {
      const auto& s = prof[i];
      if (s.z < 0.1 * h || s.z > 0.9 * h) continue;
      EXPECT_NEAR(s.z, centred[i].z, 1e-9 * h);
      EXPECT_NEAR(s.pressure, centred[i].pressure, 0.02 * centred[i].pressure) << "side " << side << ", z = " << s.z;
      const double janssen = oe.unit_weight * w / (2 * mu) * (1 - std::exp(-2 * mu * k * (h - s.z) / w));
      EXPECT_NEAR(s.pressure, janssen, 0.02 * janssen) << "side " << side << ", z = " << s.z << ", k = " << k;
    }
  }
  // The whole width is modelled: twice the centred half model's weight.
  EXPECT_NEAR(e.weight, 2.0 * c.weight, 1e-12 * e.weight);
}

TEST(EccentricOutlet, AsymmetricHopperFillIsInEquilibriumWithBothHopperWallsLoaded) {
  FillOptions o = test::table1_sand_silo(true);
  o.mesh = eccentric_hopper_mesh();
  o.mesh.repose = 35.0 * kDeg;
  const FillResult r = run_fill(o);
  ASSERT_TRUE(r.converged) << r.message;
  // Weight: gamma times the area of MeshFollowsTheAsymmetricHopper (the heap's mean height is the same).
  EXPECT_NEAR(r.weight, o.unit_weight * 79.0, 1e-9 * r.weight);
  // Vertical equilibrium to the solver's tolerance (the bound of silo_fill_test.cpp's expect_equilibrium).
  const double bound =
      std::sqrt(static_cast<double>(r.degrees_of_freedom)) * o.solver.tolerance * r.stages.back().summary.force_scale;
  EXPECT_LT(std::abs(r.weight - r.base_force - r.wall_force), bound);
  for (int side : {1, -1}) {
    int loaded = 0;
    for (const auto& s : wall_profile(r, side))
      if (s.kind == WallKind::kHopper && s.pressure > 0.0) ++loaded;
    EXPECT_GE(loaded, 2) << "side " << side;  // the right wall's run is 0.75 m: a few columns
  }
}

TEST(EccentricOutlet, FullModelDischargeMirrorsTheHalfModel) {
  // A centred outlet on the full model (the half mesh mirrored): the same discrete problem as
  // the half model up to the nonlinear tolerance, the gate carrying twice the load, both walls
  // the half model's wall and the same flow pattern. 1e-6 of the largest pressure: the
  // tolerance of SiloFill.HalfAndFullModelsAgree at the solver tolerance 1e-11.
  FillOptions half = test::table1_sand_silo(true);
  half.solver.tolerance = 1e-11;
  FillOptions full = half;
  full.mesh.half = false;
  full.mesh.nx = 2 * half.mesh.nx;
  DischargeOptions d;
  d.outlet_displacement = 0.02;
  d.steps = 4;
  const DischargeResult a = run_discharge(half, d), b = run_discharge(full, d);
  ASSERT_TRUE(a.converged && b.converged) << a.message << " / " << b.message;
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k)
    EXPECT_NEAR(b.steps[k].reaction, 2.0 * a.steps[k].reaction, 1e-6 * std::abs(2.0 * a.steps.front().reaction))
        << "step " << k;
  const auto pa = wall_profile(a.discharged, 1), pr = wall_profile(b.discharged, 1),
             pl = wall_profile(b.discharged, -1);
  ASSERT_EQ(pa.size(), pr.size());
  ASSERT_EQ(pa.size(), pl.size());
  double pmax = 0.0;
  for (const auto& s : pa) pmax = std::max(pmax, s.pressure);
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_NEAR(pr[k].pressure, pa[k].pressure, 1e-6 * pmax) << "right, z = " << pa[k].z;
    EXPECT_NEAR(pl[k].pressure, pa[k].pressure, 1e-6 * pmax) << "left, z = " << pa[k].z;
  }
  EXPECT_EQ(a.mass_flow, b.mass_flow);
  // The left wall's window means equal the right wall's (the mirror in discharge_pressures).
  const DischargePressures right = discharge_pressures(b, full.mesh, 1), left = discharge_pressures(b, full.mesh, -1);
  ASSERT_EQ(right.windows_discharge.size(), left.windows_discharge.size());
  ASSERT_FALSE(right.windows_discharge.empty());
  for (std::size_t k = 0; k < right.windows_discharge.size(); ++k)
    EXPECT_NEAR(left.windows_discharge[k].pressure(), right.windows_discharge[k].pressure(), 1e-6 * pmax);
}

TEST(EccentricOutlet, EccentricHopperDischargesInMassFlowOnBothWalls) {
  // e_o = 0.75 m in the 5 m silo with B = 1 m: hopper walls of atan(2.75/8) = 19.0 deg (left)
  // and atan(1.25/8) = 8.9 deg (right), both well inside Jenike's plane-flow limit of the sand
  // (46 deg, SiloDischarge.HopperOf14DegreesFlowsInMassFlow): the solid must slide along both.
  FillOptions o = test::table1_sand_silo(true);
  o.mesh.half = false;
  o.mesh.nx = 20;
  o.mesh.outlet_offset = 0.75;
  const double limit = jenike_mass_flow_limit(o.phi, std::atan(o.wall_mu), true);
  EXPECT_LT(std::atan(2.75 / 8.0), limit);
  const DischargeResult r = run_discharge(o, DischargeOptions{});
  ASSERT_TRUE(r.converged) << r.message;
  for (int nd : r.outlet_nodes)
    EXPECT_LT(std::abs(r.filled.mesh.nodes[nd].x() - 0.75), 0.5) << "gate node at x = " << r.filled.mesh.nodes[nd].x();
  const double bound = o.solver.tolerance * r.filled.degrees_of_freedom;  // silo_discharge_test.cpp's bound
  for (const auto& st : r.steps) EXPECT_LT(st.equilibrium_error, bound) << "gate at " << st.displacement << " m";
  EXPECT_TRUE(r.mass_flow);
  ASSERT_FALSE(r.left_wall_flow.empty());
  for (const auto* wall : {&r.wall_flow, &r.left_wall_flow})
    for (const auto& w : *wall) {
      if (w.kind == WallKind::kHopper && w.z < o.mesh.hopper_height - 1e-9) {
        EXPECT_TRUE(w.sliding) << "z = " << w.z;
      }
    }
}

// The other side of the rule: mass flow needs both hopper walls sliding. e_o = 1.5 m over a 2 m
// hopper in the 5 m silo with B = 1 m: the right wall at atan(0.5/2) = 14 deg from the vertical,
// inside Jenike's plane-flow limit of the sand (46 deg), the left at atan(3.5/2) = 60 deg, past
// it. The solid must stand on the shallow wall (not sliding at its foot) and the whole be funnel
// flow, which a classification that looked at the steep wall alone would call mass flow.
TEST(EccentricOutlet, AShallowWallPastJenikesLimitMakesTheEccentricHopperFunnelFlow) {
  FillOptions o = test::table1_sand_silo(true);
  o.mesh.half = false;
  o.mesh.nx = 20;
  o.mesh.hopper_height = 2.0;
  o.mesh.mean_fill_height = 10.0;
  o.mesh.outlet_offset = 1.5;
  // The default watchdog: the first gravity step of this squat eccentric hopper does not
  // converge under it and is converged by the filling's fallback to backtracking.
  const double limit = jenike_mass_flow_limit(o.phi, std::atan(o.wall_mu), true);
  EXPECT_LT(std::atan(0.5 / 2.0), limit);
  EXPECT_GT(std::atan(3.5 / 2.0), limit);
  DischargeOptions d;
  d.psi = 5.0 * kDeg;  // the exercise hopper's choice (ex3_discharge_fem.toml): at psi = 0 the rate problem cycles
  const DischargeResult r = run_discharge(o, d);
  ASSERT_TRUE(r.converged) << r.message;
  int fallbacks = 0;
  for (const auto& st : r.filled.stages) fallbacks += st.backtracking_fallbacks;
  EXPECT_GT(fallbacks, 0) << "the filling no longer needs its fallback: the test no longer exercises it";
  EXPECT_FALSE(r.mass_flow);
  ASSERT_FALSE(r.left_wall_flow.empty());
  bool left_stands = false;
  for (const auto& w : r.left_wall_flow)
    if (w.kind == WallKind::kHopper && w.z < 0.5 * o.mesh.hopper_height && !w.sliding) left_stands = true;
  EXPECT_TRUE(left_stands) << "the shallow wall's lower half slides everywhere";
  // The steep wall slides: a classification that read it alone would say mass flow, so the
  // funnel flow above comes from the shallow wall.
  for (const auto& w : r.wall_flow)
    if (w.kind == WallKind::kHopper && w.z < o.mesh.hopper_height - 1e-9) {
      EXPECT_TRUE(w.sliding) << "z = " << w.z;
    }
}

}  // namespace
}  // namespace silo::fem

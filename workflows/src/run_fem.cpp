// `silo run` for scenes of kind "fem": plane-strain filling (fem/silo_fill.hpp), and with
// fem.analysis = "fill_discharge" the discharge (fem/silo_discharge.hpp, or with
// fem.discharge.mode = "dynamic" fem/dynamic_discharge.hpp), written as wall
// pressure profiles with a Janssen fit, the figures of fem/fill_figures.hpp and
// fem/discharge_pressures.hpp, the vertical-equilibrium check, solver statistics and the mesh
// fields (with an XDMF file beside the result for ParaView). Every number comes from fem/ or
// core/; this file reads options, calls them and writes.
#include <malloc.h>

#include <fstream>
#include <ostream>
#include <sstream>

#include <fmt/format.h>

#include "runners.hpp"
#include "silo/core/janssen_fit.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/wall_profile.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/fem/discharge_pressures.hpp"
#include "silo/fem/dynamic_discharge.hpp"
#include "silo/fem/fem_scene.hpp"
#include "silo/fem/fill_figures.hpp"
#include "silo/fem/silo_discharge.hpp"
#include "silo/fem/silo_fill.hpp"

namespace silo::cli {
namespace {

// XDMF 2 description of /fields (Quadrilateral topology, XY geometry, cell and node data).
void write_xdmf(const std::filesystem::path& xmf, const std::string& h5_name, std::size_t nodes, std::size_t elements,
                bool discharge) {
  std::ofstream f(xmf);
  const auto item = [&](const std::string& dims, const std::string& type, const std::string& path) {
    return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>",
                       dims, type, h5_name, path);
  };
  f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n <Domain>\n  <Grid Name=\"fill\" GridType=\"Uniform\">\n";
  f << fmt::format("   <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{}\">{}</Topology>\n", elements,
                   item(std::to_string(4 * elements), "Int", "/fields/mesh/elements"));
  f << fmt::format("   <Geometry GeometryType=\"XY\">{}</Geometry>\n",
                   item(fmt::format("{} 2", nodes), "Float", "/fields/mesh/nodes"));
  f << fmt::format("   <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
                   item(fmt::format("{} 2", nodes), "Float", "/fields/displacement"));
  for (const char* name : {"sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "plastic_status", "active"})
    f << fmt::format("   <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Cell\">{}</Attribute>\n", name,
                     item(std::to_string(elements), "Float", std::string("/fields/") + name));
  if (discharge) {
    f << fmt::format(
        "   <Attribute Name=\"discharge_displacement\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
        item(fmt::format("{} 2", nodes), "Float", "/fields/discharge_displacement"));
    for (const char* name : {"flow_ratio", "flowing", "plastic_rate"})
      f << fmt::format("   <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Cell\">{}</Attribute>\n", name,
                       item(std::to_string(elements), "Float", std::string("/fields/") + name));
  }
  f << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

WallPressureProfile profile_of(const std::vector<fem::WallSample>& samples, const fem::FillResult& r,
                               const std::string& label) {
  WallPressureProfile p;
  p.label = label;
  for (const auto& s : samples) {
    p.z.push_back(s.z);
    p.normal.push_back(s.pressure);
    p.shear.push_back(s.shear);
    p.vertical.push_back(s.kind == fem::WallKind::kVertical ? fem::mean_vertical_stress(r, s.z) : 0.0);
  }
  return p;
}

// ---- the fill run -------------------------------------------------------------------------

// The filling's options from the scene (fem/fem_scene.hpp), on the run's threads.
fem::FillOptions fill_options_of(const Scene& scene, const RunContext& ctx) {
  fem::FillOptions o = fem::fill_options(scene);
  o.threads = ctx.threads;
  return o;
}

// A filling alone, or with fem.analysis = "fill_discharge" the discharge, which runs the
// filling itself and keeps its model.
struct FemRun {
  bool discharge = false;
  bool dynamic = false;               ///< the discharge integrated in time (fem.discharge.mode)
  fem::DischargeResult discharged;    ///< with discharge (dynamic: the instant at 1 s, or the last)
  fem::DynamicDischargeResult timed;  ///< with a dynamic discharge: instants and series (its .discharge moved out)
  fem::FillResult filled_only;        ///< without
  const fem::FillResult& filled() const { return discharge ? discharged.filled : filled_only; }
};

FemRun run_fem(const Scene& scene, const fem::FillOptions& o, std::ostream& log) {
  FemRun run;
  run.discharge = fem::discharge_requested(scene);
  run.dynamic = fem::dynamic_discharge_requested(scene);
  const fem::DischargeOptions dopt = fem::discharge_options(scene);
  const fem::DynamicDischargeOptions ddopt = fem::dynamic_discharge_options(scene);
  if (run.dynamic) {
    run.timed = fem::run_dynamic_discharge(o, dopt, ddopt, &log);
    run.discharged = std::move(run.timed.discharge);
  } else if (run.discharge) {
    run.discharged = fem::run_discharge(o, dopt, &log);
  } else {
    run.filled_only = fem::run_fill(o, &log);
  }
  return run;
}

// The sparse LU allocates its factors afresh at every Newton iteration; taking large blocks
// from the heap instead of new mmap pages saved about 40% of the CPU time (perf, bench/fem_bench).
void keep_large_blocks_on_the_heap() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

Provenance start_provenance(const Scene& scene, const RunContext& ctx) {
  Provenance prov = Provenance::start();
  prov.seed = ctx.seed.value_or(static_cast<std::uint64_t>(scene.integer("scene.seed")));
  prov.threads = ctx.threads;
  prov.command = ctx.command;
  return prov;
}

// ---- the filled state ---------------------------------------------------------------------

void write_fill_scalars(ResultWriter& out, const fem::FillOptions& o, const fem::FillResult& r) {
  out.write_scalar("converged", {r.converged ? 1.0 : 0.0, "", "1: every load step converged"});
  out.write_scalar("unit_weight", {o.unit_weight, "N/m^3",
                                   "the solid's unit weight gamma (solid.unit_weight, or "
                                   "solid.density x g)"});
  out.write_scalar("equilibrium_error", {r.equilibrium_error, "", "|weight - base force - wall support| / weight"});
  const bool ring = r.section == fem::Section::kAxisymmetric;  // a circular silo: whole-ring forces
  const char* force = fem::force_unit(r.section);
  out.write_scalar("weight", {r.weight, force,
                              ring     ? "weight of the fill (circular silo)"
                              : r.half ? "weight of the modelled half"
                                       : "weight of the fill"});
  out.write_scalar("base_force", {r.base_force, force, "vertical force on the base (modelled part)"});
  out.write_scalar("wall_force", {r.wall_force, force, "vertical support by the walls and hopper (modelled part)"});
  out.write_scalar("newton_iterations",
                   {static_cast<double>(r.newton_iterations), "", "nonlinear iterations, all steps"});
  out.write_scalar("factorizations", {static_cast<double>(r.factorizations), "", "sparse LU factorisations"});
  out.write_scalar("load_steps", {static_cast<double>(r.stages.size()), "", "gravity increments or layers solved"});
  out.write_scalar("elements", {static_cast<double>(r.mesh.elements.size()), "", "B-bar Q4 elements"});
  out.write_scalar("dofs", {static_cast<double>(r.degrees_of_freedom), "", "degrees of freedom"});
  out.write_scalar("wall_penalty", {r.normal_stiffness, "Pa/m", "wall contact penalty k_n"});
  out.write_scalar("solve_time_s", {r.wall_time_s, "s", "time in the FEM solve"});
  out.set_attribute("/scalars", "half_model", static_cast<std::int64_t>(r.half ? 1 : 0));
  if (!r.converged) out.set_attribute("/scalars", "message", r.message);
}

// Profiles: right wall (vertical + hopper), left wall for a full model; the layer ripple of a
// layered filling.
void write_fill_profiles(ResultWriter& out, const fem::FillOptions& o, const fem::FillResult& r, std::ostream& log) {
  const auto right = fem::wall_profile(r, 1);
  profile_of(right, r, "FEM right wall").write(out, "/profiles/filled/fem_right");
  if (o.method == fem::FillMethod::kLayers) {
    const fem::LayerRipple ripple = fem::vertical_wall_layer_ripple(right, o);
    out.write_scalar("wall_pressure_layer_ripple", {ripple.rms, "Pa",
                                                    "rms of the vertical wall's pressure about its running "
                                                    "mean over one layer height (fem/layer_ripple.hpp)"});
    log << fmt::format(
        "fem: layer ripple of the wall pressure {:.3g} kPa rms (layers of {:.3g} m; one element row "
        "per layer removes it)\n",
        ripple.rms / 1e3, ripple.layer_height);
  }
  if (!r.half) profile_of(fem::wall_profile(r, -1), r, "FEM left wall").write(out, "/profiles/filled/fem_left");
}

// The residual history of every load step.
void write_step_series(ResultWriter& out, const fem::FillResult& r) {
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    const std::string g = fmt::format("/series/steps/{:04d}", k);
    out.write_vector(g + "/residual", r.stages[k].summary.history, fem::force_unit(r.section));
    out.set_attribute(g, "name", r.stages[k].name);
    out.set_attribute(g, "iterations", static_cast<std::int64_t>(r.stages[k].summary.iterations));
    out.set_attribute(g, "converged", static_cast<std::int64_t>(r.stages[k].summary.converged ? 1 : 0));
  }
}

void write_fill_figures(ResultWriter& out, const fem::FillWallFigures& f) {
  if (f.wall_friction_mobilised)
    out.write_scalar("wall_friction_mobilised",
                     {*f.wall_friction_mobilised, "", "sum of wall shear / sum of wall pressure (vertical wall)"});
  if (f.base_wall_force_ratio)
    out.write_scalar("base_wall_force_ratio",
                     {*f.base_wall_force_ratio, "", "vertical base force / vertical wall support"});
  if (f.k_global)
    out.write_scalar("k_global", {*f.k_global, "", "sum p_wall / sum mean sigma_v, vertical wall, middle 80%"});
  out.write_scalar("p_max", {f.p_max, "Pa", "largest normal pressure on the vertical wall"});
  if (f.hopper_transition_pressure)
    out.write_scalar(
        "hopper_transition_pressure",
        {*f.hopper_transition_pressure, "Pa",
         "normal pressure on the hopper wall at the transition node (a re-entrant corner: mesh dependent)"});
  if (f.vertical_transition_pressure)
    out.write_scalar("vertical_transition_pressure",
                     {*f.vertical_transition_pressure, "Pa", "normal pressure on the vertical wall at the transition"});
}

// The Janssen fit (core/janssen_fit.hpp) over the vertical wall and its curve.
void write_janssen_fit(ResultWriter& out, const fem::FillOptions& o, const fem::FillWallFigures& f, std::ostream& log) {
  if (f.z.size() < 3) return;
  const JanssenFitOptions jo = fem::janssen_fit_options(o);
  try {
    const JanssenFitResult fit = fit_janssen(f.z, f.pressure, jo);
    out.write_scalar("janssen_k", {fit.k, "", "fitted Janssen lateral pressure ratio"});
    out.write_scalar("janssen_mu", {fit.mu, "", "fitted Janssen wall friction"});
    out.write_scalar("janssen_k_se", {fit.k_se, "", "standard error of janssen_k"});
    out.write_scalar("janssen_mu_se", {fit.mu_se, "", "standard error of janssen_mu"});
    out.write_scalar("janssen_rms", {fit.rms_pa, "Pa", "rms residual of the Janssen fit"});
    WallPressureProfile jp;
    jp.label = "Janssen fit to FEM";
    for (double z : f.z) {
      jp.z.push_back(z);
      jp.normal.push_back(janssen_fit_curve(fit, jo, z));
    }
    jp.write(out, "/profiles/filled/fem_janssen_fit");
    log << fmt::format("fem: Janssen fit k = {:.3f} +- {:.3f}, mu = {:.3f} +- {:.3f} ({})\n", fit.k, fit.k_se, fit.mu,
                       fit.mu_se, fit.ok ? "ok" : fit.message);
  } catch (const InputError& e) {
    log << "fem: no Janssen fit: " << e.what() << "\n";
  }
}

// The mesh, the displacement and the element fields of the filled state.
void write_fields(ResultWriter& out, const fem::FillResult& r) {
  const std::size_t nn = r.mesh.nodes.size(), ne = r.mesh.elements.size();
  std::vector<double> xy(2 * nn), disp(2 * nn);
  for (std::size_t i = 0; i < nn; ++i) {
    xy[2 * i] = r.mesh.nodes[i].x();
    xy[2 * i + 1] = r.mesh.nodes[i].y();
    disp[2 * i] = r.displacement(2 * static_cast<Eigen::Index>(i));
    disp[2 * i + 1] = r.displacement(2 * static_cast<Eigen::Index>(i) + 1);
  }
  std::vector<std::int64_t> conn(4 * ne);
  std::vector<double> sxx(ne), syy(ne), szz(ne), sxy(ne), status(ne), active(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    for (int a = 0; a < 4; ++a) conn[4 * e + a] = r.mesh.elements[e][a];
    sxx[e] = r.element_stress[e](0);
    syy[e] = r.element_stress[e](1);
    szz[e] = r.element_stress[e](2);
    sxy[e] = r.element_stress[e](3);
    status[e] = r.element_status[e];
    active[e] = r.active[e];
  }
  out.write_matrix("/fields/mesh/nodes", nn, 2, xy, "m");
  out.write_int_vector("/fields/mesh/elements", conn);
  out.write_matrix("/fields/displacement", nn, 2, disp, "m");
  out.write_vector("/fields/sigma_xx", sxx, "Pa");
  out.write_vector("/fields/sigma_yy", syy, "Pa");
  out.write_vector("/fields/sigma_zz", szz, "Pa");
  out.write_vector("/fields/sigma_xy", sxy, "Pa");
  out.write_vector("/fields/plastic_status", status);
  out.write_vector("/fields/active", active);
  out.set_attribute("/fields", "plastic_status_codes", "0 elastic, 1 plastic (plane), 2 edge, 3 apex");
}

// ---- the discharge ------------------------------------------------------------------------

void write_discharge_scalars(ResultWriter& out, const fem::DischargeResult& dr) {
  out.write_scalar("discharge_converged", {dr.converged ? 1.0 : 0.0, "", "1: every gate increment converged"});
  out.write_scalar("gate_tension_exceeded", {dr.gate_tension_exceeded ? 1.0 : 0.0, "",
                                             "1: the held gate pulled beyond c cot(phi) over the gate"});
  out.write_scalar(
      "discharge_solid_hangs",
      {dr.solid_hangs ? 1.0 : 0.0, "",
       "1: compression-only gate, the solid hangs over the outlet (the two element rows over it do not both flow)"});
  out.write_scalar("flow_initiated", {dr.flow_initiated ? 1.0 : 0.0, "", "1: the gate reaction reached its residual"});
  out.write_scalar("mass_flow", {dr.mass_flow ? 1.0 : 0.0, "",
                                 "1: the solid slides along the whole hopper wall (both walls on a full model)"});
  out.write_scalar("effective_transition_height",
                   {dr.effective_transition_height, "m",
                    "height where the flow channel meets the wall (0: mass flow, NaN: flow does not reach the wall)"});
  out.write_scalar("stagnant_area", {dr.stagnant_area, "m^2", "area of the non-flowing solid (modelled part)"});
  out.write_scalar("gate_reaction_filled", {dr.steps.front().reaction, fem::force_unit(dr.filled.section),
                                            "outlet gate load in the filled state (modelled part)"});
  out.write_scalar("gate_reaction_residual", {dr.steps.back().reaction, fem::force_unit(dr.filled.section),
                                              "outlet gate reaction at the last step"});
  out.write_scalar("discharge_equilibrium_error",
                   {dr.discharged.equilibrium_error, "", "|weight - base - gate - walls| / weight at the last step"});
  out.write_scalar("discharge_time_s", {dr.discharge_time_s, "s", "time in the discharge stages"});
  out.write_scalar(
      "discharge_newton_iterations",
      {static_cast<double>(dr.newton_iterations - dr.filled.newton_iterations), "", "iterations of the discharge"});
  if (!dr.converged) out.set_attribute("/scalars", "discharge_message", dr.message);
}

// Discharge minus filled at the same points: the change of the normal pressure (and of the
// friction when given) and the ratio of the pressures.
void write_pressure_change(ResultWriter& out, const std::string& g, const fem::WallPressureChange& c,
                           const std::string& label) {
  out.write_vector(g + "/z", c.z, "m");
  out.write_vector(g + "/normal_change", c.normal_change, "Pa");
  if (!c.shear_change.empty()) out.write_vector(g + "/shear_change", c.shear_change, "Pa");
  out.write_vector(g + "/ratio", c.ratio);
  out.set_attribute(g, "label", label);
}

// The right wall's profile in the discharge state (`state` names it in the labels: flow
// initiation, or a dynamic discharge's instant) and its change from the filled state.
void write_discharge_profiles(ResultWriter& out, const fem::DischargeResult& dr, const std::string& state) {
  const auto pf = fem::wall_profile(dr.filled, 1), pd = fem::wall_profile(dr.discharged, 1);
  profile_of(pd, dr.discharged, "FEM right wall, " + state).write(out, "/profiles/discharge/fem_right");
  if (pf.size() == pd.size())
    write_pressure_change(out, "/profiles/discharge/fem_right_change", fem::wall_pressure_change(pf, pd),
                          "discharge - filled, right wall");
}

// A figure read twice, in the filled state and at flow initiation: <stem>_filled and
// <stem>_discharge.
void write_state_pair(ResultWriter& out, const std::string& stem, double filled, double discharge, const char* unit,
                      const std::string& what) {
  out.write_scalar(stem + "_filled", {filled, unit, what + ", filled"});
  out.write_scalar(stem + "_discharge", {discharge, unit, what + ", flow initiated"});
}

// Pointwise figures (nodal values: mesh dependent next to a singularity), kept for old readers.
void write_pointwise_pressures(ResultWriter& out, const fem::DischargePressures& dp, bool hopper) {
  out.write_scalar("discharge_pressure_ratio_max",
                   {dp.ratio_max, "", "largest p_discharge / p_filled on the vertical wall"});
  out.write_scalar("discharge_pressure_ratio_max_z", {dp.ratio_max_z, "m", "where it occurs"});
  out.write_scalar("discharge_pressure_change_max",
                   {dp.change_max, "Pa",
                    "largest rise of the wall pressure (right wall), pointwise: mesh dependent next to a singularity"});
  out.write_scalar("discharge_pressure_change_max_z", {dp.change_max_z, "m", "where it occurs"});
  if (!hopper) return;
  write_state_pair(out, "transition_peak", dp.transition_peak_filled, dp.transition_peak_discharge, "Pa",
                   "largest wall pressure within h_t/4 of the transition");
  write_state_pair(out, "outlet_pressure", dp.outlet_pressure_filled, dp.outlet_pressure_discharge, "Pa",
                   "mean hopper pressure over the lowest h_t/4");
  if (dp.outlet_pressure_filled > 0.0)
    out.write_scalar("outlet_pressure_drop", {1.0 - dp.outlet_pressure_discharge / dp.outlet_pressure_filled, "",
                                              "1 - p_discharge / p_filled near the outlet"});
}

void write_windows(ResultWriter& out, const std::string& g, const std::vector<fem::WallWindow>& ws,
                   const std::string& label) {
  std::vector<double> z, z0, z1, cov, pn, ps, fn, kind;
  for (const auto& w : ws) {
    z.push_back(0.5 * (w.z0 + w.z1));
    z0.push_back(w.z0);
    z1.push_back(w.z1);
    cov.push_back(w.covered);
    pn.push_back(w.pressure());
    ps.push_back(w.shear());
    fn.push_back(w.normal_force);
    kind.push_back(w.kind == fem::WallKind::kHopper ? 1.0 : 0.0);
  }
  out.write_vector(g + "/z", z, "m");
  out.write_vector(g + "/normal", pn, "Pa");
  out.write_vector(g + "/shear", ps, "Pa");
  out.write_vector(g + "/z0", z0, "m");
  out.write_vector(g + "/z1", z1, "m");
  out.write_vector(g + "/covered", cov, "m");
  out.write_vector(g + "/normal_force", fn, "N/m");
  out.write_vector(g + "/hopper", kind);
  out.set_attribute(g, "label", label);
}

// The largest rise and ratio of a wall's window means on its vertical part; `prefix` "" and
// `wall` "" for the right wall, "left_" and "left " for the left one of a full model.
void write_window_extremes(ResultWriter& out, const fem::DischargePressures& dp, const std::string& prefix,
                           const std::string& wall) {
  out.write_scalar(
      prefix + "discharge_window_pressure_change_max",
      {dp.window_change_max, "Pa",
       fmt::format("largest rise of a window-mean wall pressure, {}vertical wall (mesh-objective)", wall)});
  out.write_scalar(prefix + "discharge_window_pressure_change_z0",
                   {dp.window_change_z0, "m", "its window's lower end"});
  out.write_scalar(prefix + "discharge_window_pressure_change_z1",
                   {dp.window_change_z1, "m", "its window's upper end"});
  out.write_scalar(
      prefix + "discharge_window_pressure_ratio_max",
      {dp.window_ratio_max, "",
       fmt::format("largest ratio of window-mean wall pressures, discharge / filled, {}vertical wall", wall)});
  out.write_scalar(prefix + "discharge_window_pressure_ratio_z0", {dp.window_ratio_z0, "m", "its window's lower end"});
}

// A hopper wall's window means at the transition and the outlet, filled and at flow initiation.
void write_hopper_windows(ResultWriter& out, const fem::DischargePressures& dp, const std::string& prefix,
                          const std::string& wall) {
  write_state_pair(out, prefix + "transition_window_vertical", dp.transition_vertical_filled,
                   dp.transition_vertical_discharge, "Pa",
                   fmt::format("window mean on the {}vertical wall just above the transition", wall));
  write_state_pair(out, prefix + "transition_window_hopper", dp.transition_hopper_filled,
                   dp.transition_hopper_discharge, "Pa",
                   fmt::format("window mean on the {}hopper wall just below the transition", wall));
  write_state_pair(out, prefix + "outlet_window_pressure", dp.outlet_window_filled, dp.outlet_window_discharge, "Pa",
                   fmt::format("window mean on the {}hopper wall at the outlet", wall));
}

// Mesh-objective figures (fem/wall_windows.hpp): window means of the wall pressure, filled and
// at flow initiation, and their change.
void write_window_pressures(ResultWriter& out, const fem::DischargePressures& dp, bool hopper,
                            const std::string& state) {
  out.write_scalar("pressure_window",
                   {dp.window, "m", "length of the wall windows of the window means (fem.discharge.pressure_window)"});
  const std::string wl = fmt::format("FEM right wall, {:g} m window means", dp.window);
  write_windows(out, "/profiles/filled/fem_right_windows", dp.windows_filled, wl);
  write_windows(out, "/profiles/discharge/fem_right_windows", dp.windows_discharge, wl + ", " + state);
  if (dp.windows_filled.size() == dp.windows_discharge.size())
    write_pressure_change(out, "/profiles/discharge/fem_right_windows_change",
                          fem::window_pressure_change(dp.windows_filled, dp.windows_discharge),
                          "discharge - filled, right wall, window means");
  write_window_extremes(out, dp, "", "");
  if (hopper) write_hopper_windows(out, dp, "", "");
}

// The resultants per wall part (fem/wall_windows.hpp) of one state ("filled", "discharge"), of
// the right wall (wall_resultant_<part>_...) or the left one (wall_resultant_left_<part>_...).
void write_resultants(ResultWriter& out, const std::vector<fem::WallResultant>& rs, const char* state,
                      bool left = false) {
  for (const auto& w : rs) {
    const std::string part = w.kind == fem::WallKind::kHopper ? "hopper" : "vertical";
    const std::string k = fmt::format("wall_resultant_{}{}_", left ? "left_" : "", part),
                      what = fmt::format("{} {} wall, {}", left ? "left" : "right", part, state);
    out.write_scalar(k + "normal_" + state, {w.normal_force, "N/m", "normal force on the " + what});
    out.write_scalar(k + "shear_" + state,
                     {w.shear_force, "N/m", "friction force along the wall on the solid, upward, " + what});
    out.write_scalar(k + "vertical_" + state,
                     {w.vertical_force, "N/m", "vertical support of the solid by the " + what});
    out.write_scalar(k + "normal_height_" + state,
                     {w.normal_height, "m", "height of the normal force's line of action, " + what});
  }
}

// Gate reaction against the imposed gate displacement. The abscissa is named "t" for the
// ensemble and report tools; it is the displacement (a pseudo-time), not a time. A dynamic
// discharge's steps are time steps, each with the outlet's mean drop and the opening gate's force.
void write_gate_series(ResultWriter& out, const fem::DischargeResult& dr, bool dynamic) {
  std::vector<double> t, reaction, eq, iters;
  for (const auto& s : dr.steps) {
    t.push_back(s.displacement);
    reaction.push_back(s.reaction);
    eq.push_back(s.equilibrium_error);
    iters.push_back(s.iterations);
  }
  out.write_vector("/series/outlet/t", t, "m");
  out.write_vector("/series/outlet/u", t, "m");
  out.write_vector("/series/outlet/reaction", reaction, fem::force_unit(dr.filled.section));
  out.write_vector("/series/outlet/equilibrium_error", eq);
  out.write_vector("/series/outlet/iterations", iters);
  out.set_attribute("/series/outlet", "abscissa",
                    dynamic ? "t is the mean downward displacement of the outlet's nodes in m at each time step of the "
                              "dynamic discharge (the times are /series/dynamic/t)"
                            : "t is the downward gate displacement in m (a pseudo-time of the quasi-static analysis), "
                              "not a time");
}

// The flow field of the last increment (fem/discharge_flow.hpp): the channel boundary, the
// per-element flow fields and the displacement at the last step.
void write_flow_field(ResultWriter& out, const fem::DischargeResult& dr) {
  std::vector<double> cx, cz;
  for (const auto& c : dr.channel_boundary) {
    cx.push_back(c.x());
    cz.push_back(c.y());
  }
  out.write_vector("/profiles/discharge/channel_boundary/z", cz, "m");
  out.write_vector("/profiles/discharge/channel_boundary/x", cx, "m");
  out.set_attribute("/profiles/discharge/channel_boundary", "label",
                    "flow-channel boundary (x where the flow ends, per element row)");
  std::vector<double> ratio(dr.flow_ratio), flowing(dr.flowing.begin(), dr.flowing.end()),
      plastic(dr.plastic_rate.begin(), dr.plastic_rate.end());
  out.write_vector("/fields/flow_ratio", ratio);
  out.write_vector("/fields/flowing", flowing);
  out.write_vector("/fields/plastic_rate", plastic);
  const fem::FillResult& d = dr.discharged;
  std::vector<double> disp(d.displacement.data(), d.displacement.data() + d.displacement.size());
  out.write_matrix("/fields/discharge_displacement", d.displacement.size() / 2, 2, disp, "m");
  out.set_attribute("/fields", "flow_ratio",
                    "speed of the last gate increment per unit gate speed / continuity mean speed");
}

// The left wall of a full model (two walls that differ when the outlet is off-centre): its
// profile at flow initiation and the change, its window means and resultants.
void write_left_wall_discharge(ResultWriter& out, const fem::FillOptions& o, const fem::DischargeResult& dr,
                               const std::string& state) {
  const auto pf = fem::wall_profile(dr.filled, -1), pd = fem::wall_profile(dr.discharged, -1);
  profile_of(pd, dr.discharged, "FEM left wall, " + state).write(out, "/profiles/discharge/fem_left");
  if (pf.size() == pd.size())
    write_pressure_change(out, "/profiles/discharge/fem_left_change", fem::wall_pressure_change(pf, pd),
                          "discharge - filled, left wall");
  const fem::DischargePressures dp = fem::discharge_pressures(dr, o.mesh, -1);
  const std::string wl = fmt::format("FEM left wall, {:g} m window means", dp.window);
  write_windows(out, "/profiles/filled/fem_left_windows", dp.windows_filled, wl);
  write_windows(out, "/profiles/discharge/fem_left_windows", dp.windows_discharge, wl + ", " + state);
  write_resultants(out, dp.resultants_filled, "filled", true);
  write_resultants(out, dp.resultants_discharge, "discharge", true);
  write_window_extremes(out, dp, "left_", "left ");
  if (o.mesh.hopper) write_hopper_windows(out, dp, "left_", "left ");
  out.write_scalar("left_effective_transition_height",
                   {dr.left_effective_transition_height, "m",
                    "height where the flow channel meets the left wall (0: mass flow, NaN: flow does not reach it)"});
}

// Discharge outputs (fem/silo_discharge.hpp): profiles at flow initiation and their change from
// the filled state, the gate reaction series, the flow field, the channel boundary and the
// effective transition; for a hopper the transition peak and the pressure drop near the outlet.
void write_discharge(ResultWriter& out, const fem::FillOptions& o, const fem::DischargeResult& dr, bool dynamic,
                     double dynamic_instant) {
  const std::string state =
      dynamic ? fmt::format("dynamic discharge, t = {:g} s", dynamic_instant) : std::string("flow initiated");
  if (dr.steps.empty()) {
    // The filling did not converge, so the gate was never lowered: nothing of a discharge to write
    // but that (the filling's own outputs say where it failed).
    out.write_scalar("discharge_converged", {0.0, "", "1: every gate increment converged"});
    out.set_attribute("/scalars", "discharge_message", dr.message.empty() ? "the discharge did not start" : dr.message);
    return;
  }
  write_discharge_scalars(out, dr);
  write_discharge_profiles(out, dr, state);
  const fem::DischargePressures dp = fem::discharge_pressures(dr, o.mesh);
  write_pointwise_pressures(out, dp, o.mesh.hopper);
  write_window_pressures(out, dp, o.mesh.hopper, state);
  write_resultants(out, dp.resultants_filled, "filled");
  write_resultants(out, dp.resultants_discharge, "discharge");
  if (!o.mesh.half) write_left_wall_discharge(out, o, dr, state);
  write_gate_series(out, dr, dynamic);
  write_flow_field(out, dr);
}

// ---- the dynamic discharge ----------------------------------------------------------------

// The time series of a dynamic discharge (fem/dynamic_discharge.hpp), one entry per time step.
void write_dynamic_series(ResultWriter& out, const fem::DynamicSeries& s, const char* force) {
  const std::string g = "/series/dynamic";
  out.write_vector(g + "/t", s.time, "s");
  out.write_vector(g + "/gate_force", s.gate_force, force);
  out.write_vector(g + "/outlet_drop", s.outlet_drop, "m");
  out.write_vector(g + "/outlet_speed", s.outlet_speed, "m/s");
  out.write_vector(g + "/kinetic_energy", s.kinetic, "J/m");
  out.write_vector(g + "/internal_work", s.internal_work, "J/m");
  out.write_vector(g + "/gravity_work", s.body_work, "J/m");
  out.write_vector(g + "/gate_work", s.gate_work, "J/m");
  out.write_vector(g + "/damping_work", s.damping_work, "J/m");
  out.write_vector(g + "/energy_error", s.energy_error, "J/m");
  out.write_vector(g + "/energy_error_bound", s.energy_error_bound, "J/m");
  out.write_vector(g + "/wall_normal_force", s.wall_normal_force, force);
  out.write_vector(g + "/wall_shear_force", s.wall_shear_force, force);
  out.write_vector(g + "/inertia_share", s.inertia_share);
  out.write_vector(g + "/iterations", std::vector<double>(s.iterations.begin(), s.iterations.end()));
  out.set_attribute(g, "energy_balance",
                    "energy_error = kinetic - kinetic(0) + internal_work + damping_work - gravity_work - gate_work "
                    "(trapezoidal works); 0 with alpha = 0 up to energy_error_bound, what the Newton tolerance "
                    "allows; negative with alpha < 0 (HHT's numerical dissipation)");
}

// The wall pressures at one report time under /profiles/t_<t>/ (the DEM's instants' layout):
// the right wall's profile, its window means and their changes from the filled state, and the
// left wall's on a full model.
void write_dynamic_instant(ResultWriter& out, const fem::FillOptions& o, const fem::DischargeResult& dr,
                           const fem::DynamicInstant& ins) {
  const std::string g = "/profiles/" + dem::instant_label(ins.time);
  const std::string when = fmt::format("t = {:g} s", ins.time);
  for (int side : o.mesh.half ? std::vector<int>{1} : std::vector<int>{1, -1}) {
    const std::string wall = side == 1 ? "right" : "left";
    const auto pf = fem::wall_profile(dr.filled, side), pt = fem::wall_profile(ins.state, side);
    profile_of(pt, ins.state, "FEM " + wall + " wall, dynamic discharge, " + when).write(out, g + "/fem_" + wall);
    if (pf.size() == pt.size())
      write_pressure_change(out, g + "/fem_" + wall + "_change", fem::wall_pressure_change(pf, pt),
                            when + " - filled, " + wall + " wall");
    const fem::DischargePressures dp = fem::discharge_pressures(dr.filled, ins.state, o.mesh, dr.pressure_window, side);
    write_windows(out, g + "/fem_" + wall + "_windows", dp.windows_discharge,
                  fmt::format("FEM {} wall, {:g} m window means, {}", wall, dp.window, when));
    if (dp.windows_filled.size() == dp.windows_discharge.size())
      write_pressure_change(out, g + "/fem_" + wall + "_windows_change",
                            fem::window_pressure_change(dp.windows_filled, dp.windows_discharge),
                            when + " - filled, " + wall + " wall, window means");
  }
  out.set_attribute(g, "outlet_drop_m", fmt::format("{:g}", ins.outlet_drop));
  out.set_attribute(g, "window_s", fmt::format("{:g}", ins.window));
  out.set_attribute(g, "samples", std::to_string(ins.samples));
}

void write_dynamic_scalars(ResultWriter& out, const fem::DynamicDischargeResult& t) {
  out.write_scalar("dynamic_discharge", {1.0, "", "1: the discharge was integrated in time (fem.discharge.mode)"});
  out.write_scalar("dynamic_time_reached", {t.time_reached, "s", "time the dynamic discharge reached"});
  out.write_scalar("dynamic_discharge_instant",
                   {t.discharged_time, "s", "time of the state written as /profiles/discharge (1 s, or the last)"});
  out.write_scalar("dynamic_time_steps", {static_cast<double>(t.time_steps), "", "converged time steps"});
  out.write_scalar("dynamic_cutbacks", {static_cast<double>(t.cutbacks), "", "halvings of time steps"});
  out.write_scalar("dynamic_alpha", {t.alpha, "", "HHT alpha (0: trapezoidal rule)"});
  out.write_scalar("dynamic_energy_error", {t.energy.error, "J/m", "energy balance error at the end"});
  out.write_scalar("dynamic_energy_error_bound",
                   {t.energy.error_bound, "J/m", "what the Newton tolerance allows it with alpha = 0"});
  out.write_scalar("dynamic_energy_error_relative",
                   {t.energy.body_work > 0.0 ? t.energy.error / t.energy.body_work : 0.0, "",
                    "energy balance error / work of gravity, at the end"});
  out.write_scalar("dynamic_small_strain_exceeded",
                   {t.small_strain_exceeded ? 1.0 : 0.0, "",
                    "1: the outlet's mean drop passed fem.discharge.dynamic.max_outlet_drop times the fill height"});
  out.write_scalar("dynamic_small_strain_exceeded_time", {t.small_strain_exceeded_time, "s", "when (NaN: never)"});
  out.write_scalar("dynamic_outlet_drop_limit", {t.drop_limit, "m", "that drop, m"});
  out.write_scalar("dynamic_stopped_on_drop",
                   {t.stopped_on_drop ? 1.0 : 0.0, "", "1: fem.discharge.dynamic.stop_on_large_drop ended the run"});
}

// A dynamic discharge's own outputs beside the quasi-static layout write_discharge wrote.
void write_dynamic_discharge(ResultWriter& out, const fem::FillOptions& o, const fem::DischargeResult& dr,
                             const fem::DynamicDischargeResult& t) {
  if (dr.steps.empty()) return;  // the filling failed
  write_dynamic_scalars(out, t);
  write_dynamic_series(out, t.series, fem::force_unit(dr.filled.section));
  for (const auto& ins : t.instants) write_dynamic_instant(out, o, dr, ins);
}

// ---- the run's end ------------------------------------------------------------------------

// The XDMF description beside the result and, unless --no-plot, the profile plot.
void write_companions(const RunContext& ctx, const fem::FillResult& r, bool discharge, std::ostream& log) {
  std::filesystem::path xmf = ctx.output;
  xmf.replace_extension(".xmf");
  write_xdmf(xmf, ctx.output.filename().string(), r.mesh.nodes.size(), r.mesh.elements.size(), discharge);
  log << "wrote " << ctx.output.string() << " and " << xmf.string() << "\n";
  if (!ctx.no_plot) {
    std::filesystem::path png = ctx.output;
    png.replace_extension(".png");
    if (plot_profiles(ctx.output, png, log)) log << "wrote " << png.string() << "\n";
  }
}

// Exit status 1, with the limit to change, for a filling or discharge that did not converge.
int exit_status(const Scene& scene, const fem::FillOptions& o, const FemRun& run, std::ostream& log) {
  const fem::FillResult& r = run.filled();
  const fem::DischargeResult& dr = run.discharged;
  if (!r.converged) {
    log << "fem: the run did not converge: " << r.message << " (result written with converged = 0)\n";
    return 1;
  }
  if (run.discharge && dr.gate_tension_exceeded && !dr.converged) {
    log << "fem: the discharge stopped: " << dr.message << " (result written with discharge_converged = 0); limit: "
        << "the gate may pull at most c cot(phi_i) over the gate = " << dr.gate_pull_limit << " "
        << fem::force_unit(dr.filled.section) << " (phi_i = " << o.phi / kDeg
        << " deg, the friction angle the run used: solid.phi_i or the material file's; fem.material.cohesion); the "
           "held "
           "gate "
        << "of fem/silo_discharge.hpp is not valid for this solid\n";
    return 1;
  }
  if (run.dynamic && !dr.converged) {
    log << "fem: the dynamic discharge did not converge: " << dr.message
        << " (result written with discharge_converged = 0); limit: lower fem.discharge.dynamic.dt = "
        << scene.number("fem.discharge.dynamic.dt") << " s (allowed (0, 1]) or fem.discharge.dynamic.end_time; with "
        << "fem.discharge.dynamic.alpha = " << scene.number("fem.discharge.dynamic.alpha")
        << " (0 has no numerical damping: measured on exercise 2, its kinetic energy grows without bound from about "
           "1.4 s, bench/fem_dynamic_results.md) a negative alpha such as -0.05\n";
    return 1;
  }
  if (run.discharge && !dr.converged) {
    // The gate increments grow as k^2 (fem/silo_discharge.hpp): the last ones, and the first of
    // a run with few steps, are the largest; smaller ones are the usual cure.
    log << "fem: the discharge did not converge: " << dr.message << " (result written with discharge_converged = 0); "
        << "limit: raise fem.discharge.steps = " << scene.integer("fem.discharge.steps")
        << " (allowed up to 100000) for smaller gate increments\n";
    return 1;
  }
  return 0;
}

}  // namespace

int run_fem_scene(const Scene& scene, const RunContext& ctx) {
  std::ostringstream null_log;
  std::ostream& log = ctx.log ? *ctx.log : null_log;
  const fem::FillOptions o = fill_options_of(scene, ctx);
  if (ctx.check_only) {
    fem::dynamic_discharge_options(scene);  // cross-key checks of a dynamic discharge
    fem::make_silo_mesh(o.mesh);            // mesh errors are input errors too
    return 0;
  }
  fem::check_fill_test_source(scene, o);
  keep_large_blocks_on_the_heap();
  WallClock clock;
  Provenance prov = start_provenance(scene, ctx);
  const FemRun run = run_fem(scene, o, log);
  const fem::FillResult& r = run.filled();

  ResultWriter out(ctx.output);
  write_scene_group(out, scene);
  write_fill_scalars(out, o, r);
  write_fill_profiles(out, o, r, log);
  write_step_series(out, r);
  const fem::FillWallFigures figures = fem::fill_wall_figures(r, o.mesh);
  write_fill_figures(out, figures);
  write_janssen_fit(out, o, figures, log);
  write_fields(out, r);
  if (run.discharge) write_discharge(out, o, run.discharged, run.dynamic, run.timed.discharged_time);
  if (run.dynamic) write_dynamic_discharge(out, o, run.discharged, run.timed);

  prov.wall_time_s = clock.seconds();
  prov.write(out);
  out.write_scalar("wall_time_s", {prov.wall_time_s, "s", "wall time of the run"});
  out.commit();
  write_companions(ctx, r, run.discharge, log);
  return exit_status(scene, o, run, log);
}

}  // namespace silo::cli

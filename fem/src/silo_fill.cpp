#include "silo/fem/silo_fill.hpp"

#include "silo/fem/agitated_depth.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <ostream>
#include <string>

#include <omp.h>

#include "fill_session.hpp"
#include "silo/core/error.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {
namespace {

std::shared_ptr<const Material> make_material(const FillOptions& o) {
  switch (o.model) {
    case MaterialModel::kElastic:
      return make_elastic(o.elastic);
    case MaterialModel::kMohrCoulomb:
      return make_mohr_coulomb(o.elastic, o.phi, o.psi, o.cohesion);
    case MaterialModel::kDruckerPrager:
      return make_drucker_prager(o.elastic, o.phi, o.psi, o.cohesion);
    case MaterialModel::kLade:
      return make_lade(o.elastic, o.lade);
  }
  return nullptr;
}

// Tributary length of node k on a polyline of nodes (half of each adjacent segment).
std::vector<double> tributary(const Mesh& m, const std::vector<int>& line) {
  std::vector<double> w(line.size(), 0.0);
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const double len = (m.nodes[line[k + 1]] - m.nodes[line[k]]).norm();
    w[k] += 0.5 * len;
    w[k + 1] += 0.5 * len;
  }
  return w;
}

// Penalty from the modulus at a representative mid-depth stress and the wall element size.
double wall_penalty(const FillOptions& o, const Mesh& mesh) {
  const int cols = mesh.node_columns;
  Vec4 ref_stress = Vec4::Constant(-0.5 * 0.4 * o.unit_weight * o.mesh.mean_fill_height);
  const double e_ref = o.elastic.modulus(ref_stress);
  const double h_wall = std::abs(mesh.nodes[mesh.node(cols - 1, 0)].x() - mesh.nodes[mesh.node(cols - 2, 0)].x());
  return o.penalty_factor * e_ref / h_wall;
}

// One wall line of the model: a penalty contact per node of `line`, weighted by its tributary length.
struct WallLine {
  Eigen::Vector2d normal, tangent;
  double mu = 0.0;
  WallKind kind = WallKind::kVertical;
  int side = 0;
  double elastic_slip = 0.0;  ///< m; 0: rigid stick
};

// Axisymmetric, a node stands for the ring of radius r: its weight is 2 pi r times its length.
void add_wall_line(SolidModel& model, const Mesh& mesh, const std::vector<int>& line, const WallLine& wall, double kn) {
  const auto w = tributary(mesh, line);
  const bool ring = model.section() == Section::kAxisymmetric;
  for (std::size_t k = 0; k < line.size(); ++k) {
    WallContact c;
    c.node = line[k];
    c.normal = wall.normal;
    c.tangent = wall.tangent;
    c.length = w[k];
    c.weight = ring ? 2.0 * M_PI * mesh.nodes[line[k]].x() * w[k] : w[k];
    c.mu = wall.mu;
    c.normal_stiffness = kn;
    c.tangential_stiffness = kn;
    c.elastic_slip = wall.elastic_slip;
    c.kind = wall.kind;
    c.side = wall.side;
    model.add_contact(c);
  }
}

// Vertical walls (for a hopper they start at the transition, the top of the bottom row); a
// half model holds u_x = 0 on its symmetry line instead of a left wall (in a circular silo the
// axis, where u_r = 0 by symmetry).
void add_vertical_walls(SolidModel& model, const Mesh& mesh, const FillOptions& o, double kn) {
  const int cols = mesh.node_columns, rows = mesh.node_rows;
  std::vector<int> right, left;
  for (int j = 0; j < rows; ++j) right.push_back(mesh.node(cols - 1, j));
  add_wall_line(model, mesh, right, {{1.0, 0.0}, {0.0, 1.0}, o.wall_mu, WallKind::kVertical, 1, o.wall_elastic_slip},
                kn);
  if (o.mesh.half) {
    for (int j = 0; j < rows; ++j) model.hold(2 * mesh.node(0, j));  // symmetry: u_x = 0
  } else {
    for (int j = 0; j < rows; ++j) left.push_back(mesh.node(0, j));
    add_wall_line(model, mesh, left, {{-1.0, 0.0}, {0.0, 1.0}, o.wall_mu, WallKind::kVertical, -1, o.wall_elastic_slip},
                  kn);
  }
}

// Bottom row: the hopper walls and the base (flat bottom or closed outlet) with its condition.
// Returns the base nodes (the discharge opens the outlet among them).
std::vector<int> add_bottom(SolidModel& model, const Mesh& mesh, const FillOptions& o, double kn) {
  const int cols = mesh.node_columns;
  const double half_w = 0.5 * o.mesh.width, tol = 1e-9 * half_w;
  const double right_edge = outlet_edge(o.mesh, 1), left_edge = outlet_edge(o.mesh, -1);
  std::vector<int> base, hopper_r, hopper_l;
  for (int i = 0; i < cols; ++i) {
    const int nd = mesh.node(i, 0);
    const double x = mesh.nodes[nd].x();
    const bool on_base = !o.mesh.hopper || (x >= left_edge - tol && x <= right_edge + tol);
    if (on_base) base.push_back(nd);
    if (o.mesh.hopper && x >= right_edge - tol) hopper_r.push_back(nd);
    if (o.mesh.hopper && x <= left_edge + tol) hopper_l.push_back(nd);
  }
  if (o.mesh.hopper) {
    // Each wall from its outlet edge up to its wall's foot: two slopes when the outlet is off-centre.
    const Eigen::Vector2d along = Eigen::Vector2d(half_w - right_edge, o.mesh.hopper_height).normalized();
    add_wall_line(model, mesh, hopper_r,
                  {{along.y(), -along.x()}, along, o.wall_mu, WallKind::kHopper, 1, o.wall_elastic_slip}, kn);
    if (!o.mesh.half) {
      const Eigen::Vector2d left = Eigen::Vector2d(left_edge + half_w, o.mesh.hopper_height).normalized();
      std::reverse(hopper_l.begin(), hopper_l.end());
      add_wall_line(
          model, mesh, hopper_l,
          {{-left.y(), -left.x()}, {-left.x(), left.y()}, o.wall_mu, WallKind::kHopper, -1, o.wall_elastic_slip}, kn);
    }
  }
  switch (o.base) {
    case BaseCondition::kRough:
      for (int nd : base) {
        model.hold(2 * nd);
        model.hold(2 * nd + 1);
      }
      break;
    case BaseCondition::kSmooth:
      for (int nd : base) model.hold(2 * nd + 1);
      break;
    case BaseCondition::kFrictional:
      add_wall_line(model, mesh, base, {{0.0, -1.0}, {1.0, 0.0}, o.base_mu, WallKind::kBase, 0}, kn);
      break;
  }
  return base;
}

// The top of a layer is a staircase of element rows; a step stands if it is below the
// critical height of a vertical cut, 4 c / gamma tan(45 deg + phi/2) (Terzaghi 1943).
void warn_if_layer_steps_may_fall(const FillOptions& o, std::ostream& log) {
  if (o.method != FillMethod::kLayers || o.model == MaterialModel::kElastic) return;
  const double row = (silo_top(o.mesh, 0.0) - silo_bottom(o.mesh, 0.0)) / o.mesh.ny;
  const double critical = 4.0 * o.cohesion / o.unit_weight * std::tan(0.25 * M_PI + 0.5 * o.phi);
  if (row > critical)
    log << "fem: warning: element rows of " << row << " m exceed the critical height " << critical
        << " m of a vertical cut with c = " << o.cohesion
        << " Pa: the staircase top of a layer may not stand and its step may not converge\n";
}

// A stage applies its load as lambda goes from 0 to 1: in one solve if it converges, else in
// halved sub-steps (cut-back); a converged sub-step is committed and the step grows again.
// Predictor: the previous stage's displacement increment on the dofs that were free then
// (extrapolation; stages add similar loads), of the same node or of the node set_predictor_source
// names, tried only on the first solve of a stage.
class StageRunner {
 public:
  StageRunner(SolidModel& model, SparseDirectSolver& lin, const FillOptions& o, FillResult& res, std::ostream* log)
      : model_(model),
        lin_(lin),
        o_(o),
        res_(res),
        log_(log),
        previous_increment_(Eigen::VectorXd::Zero(model.dof_count())) {}

  // The node whose increment in the previous stage predicts node n's in the next (empty: n itself).
  void set_predictor_source(std::vector<int> source) { predictor_source_ = std::move(source); }

  // Runs one stage, `apply(lambda)` setting its load at the fraction lambda; appends its report
  // to the result and returns whether it converged (else the load is left at the last converged lambda).
  template <class Apply>
  bool run(const std::string& name, const Apply& apply) {
    StageReport st;
    st.name = name;
    double done = 0.0, step = 1.0;
    int iterations = 0;
    bool ok = true;
    const Eigen::VectorXd start = model_.displacement();
    while (done < 1.0) {
      const double target = std::min(1.0, done + step);
      apply(target);
      Eigen::VectorXd u = model_.displacement();
      if (done == 0.0 && st.cutbacks == 0) {
        for (int d = 0; d < model_.dof_count(); ++d) {
          const int from = predictor_source_.empty() ? d : 2 * predictor_source_[d / 2] + d % 2;
          if (!model_.is_held(d)) u(d) += previous_increment_(from);
        }
      }
      const Eigen::VectorXd guess = u;
      st.summary = solve_step(model_, lin_, u, o_.solver);
      account(st, iterations);
      if (!st.summary.converged && o_.solver.watchdog > 0) {
        // The same sub-step with backtracking at every iteration before it is cut back, as the
        // discharge's gate increments do (gate_stepper.cpp): measured, the first gravity step of
        // a squat eccentric hopper (tests/fem/eccentric_outlet_test.cpp) wanders under the
        // watchdog's full steps through every cut-back and converges with backtracking.
        NonlinearOptions backtracking = o_.solver;
        backtracking.watchdog = 0;
        u = guess;
        st.summary = solve_step(model_, lin_, u, backtracking);
        account(st, iterations);
        if (st.summary.converged) ++st.backtracking_fallbacks;
      }
      st.factorized_dofs = lin_.factorized_size();
      factorized_dofs_sum_ += static_cast<double>(st.factorized_dofs) * st.summary.factorizations;
      if (st.summary.converged) {
        model_.commit(u);
        done = target;
        ++st.substeps;
        step = std::min(1.0, 2.0 * step);
      } else if (st.cutbacks < o_.max_cutbacks) {
        ++st.cutbacks;
        step *= 0.5;
      } else {
        apply(done);
        ok = false;
        break;
      }
    }
    st.summary.iterations = iterations;
    if (ok) previous_increment_ = model_.displacement() - start;
    st.weight = model_.active_weight();
    res_.newton_iterations += iterations;
    res_.symbolic_analyses = lin_.analyses();
    if (res_.factorizations > 0) res_.mean_factorized_dofs = factorized_dofs_sum_ / res_.factorizations;
    if (log_) log_stage(st, ok);
    if (!ok) st.summary.message = "after " + std::to_string(st.cutbacks) + " cut-backs: " + st.summary.message;
    res_.stages.push_back(std::move(st));
    return ok;
  }

 private:
  // One solve's iterations and times added to the stage's and the result's.
  void account(StageReport& st, int& iterations) {
    iterations += st.summary.iterations;
    res_.factorizations += st.summary.factorizations;
    res_.assembly_seconds += st.summary.assembly_seconds;
    res_.factorization_seconds += st.summary.factorization_seconds;
    res_.solve_seconds += st.summary.solve_seconds;
  }

  void log_stage(const StageReport& st, bool ok) const {
    *log_ << "  " << st.name << ": " << (ok ? "converged" : "NOT converged") << ", " << st.summary.iterations
          << " iterations, " << st.factorized_dofs << " dofs factorised";
    if (st.cutbacks > 0) *log_ << " (" << st.substeps << " sub-steps, " << st.cutbacks << " cut-backs)";
    if (st.backtracking_fallbacks > 0)
      *log_ << " (" << st.backtracking_fallbacks << " sub-step(s) converged by the fallback Newton with backtracking)";
    *log_ << ", residual " << st.summary.final_residual << " / " << st.summary.force_scale << " "
          << force_unit(model_.section()) << "\n";
  }

  SolidModel& model_;
  SparseDirectSolver& lin_;
  const FillOptions& o_;
  FillResult& res_;
  std::ostream* log_;
  Eigen::VectorXd previous_increment_;
  std::vector<int> predictor_source_;
  double factorized_dofs_sum_ = 0.0;  // order times count of the factorisations so far
};

// Incremented gravity: the whole fill is active and its weight grows in gravity_steps stages.
bool load_by_gravity(StageRunner& stages, SolidModel& model, const FillOptions& o) {
  bool ok = true;
  for (int k = 1; k <= o.gravity_steps && ok; ++k) {
    ok = stages.run("gravity " + std::to_string(k) + "/" + std::to_string(o.gravity_steps), [&](double lambda) {
      model.set_body_force({0.0, -o.unit_weight * (k - 1 + lambda) / o.gravity_steps});
    });
  }
  return ok;
}

// The elements of layer k: those not yet active whose centroid is below the layer's surface
// (the silo's top lowered by the layers still to come); the last layer takes every element left.
std::vector<int> elements_of_layer(const Mesh& mesh, const FillOptions& o, int k, std::vector<char>& active) {
  const double dz = silo_top(o.mesh, 0.0) / o.layers;
  std::vector<int> added;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const Eigen::Vector2d c = mesh.centroid(static_cast<int>(e));
    const double surface = silo_top(o.mesh, c.x()) - (o.layers - k) * dz;
    if (!active[e] && (c.y() <= surface || k == o.layers)) {
      active[e] = 1;
      added.push_back(static_cast<int>(e));
    }
  }
  return added;
}

// New nodes start at the settlement of the highest active node below them (the current
// surface), u_x = 0 so that a wall node starts without penetration.
void place_new_nodes(SolidModel& model, const Mesh& mesh) {
  for (int i = 0; i < mesh.node_columns; ++i) {
    double uy = 0.0;
    for (int j = 0; j < mesh.node_rows; ++j) {
      const int nd = mesh.node(i, j);
      if (model.node_active(nd)) {
        uy = model.displacement()(2 * nd + 1);
      } else {
        model.set_node_displacement(nd, {0.0, uy});
      }
    }
  }
}

// The fill seen from its surface changes little from one layer to the next (in a Janssen fill the
// settlement a layer causes decays with the depth below it): node (i, j) is predicted by node
// (i, j - m_i) of the previous stage, m_i the nodes column i gains with the layer, so that the new
// layer's nodes start as the previous layer's deformed under their own weight and every node
// below takes the increment of the node m_i rows lower (its own where j < m_i). Structured mesh
// (Mesh::node). Measured: 724 -> 595 Newton iterations for 100 layers on 50 x 200
// (bench/fem_bench_results.md).
std::vector<int> shifted_by_new_nodes(const SolidModel& model, const Mesh& mesh, const std::vector<char>& next) {
  std::vector<char> will(mesh.nodes.size(), 0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e)
    if (next[e])
      for (int nd : mesh.elements[e]) will[nd] = 1;
  std::vector<int> source(mesh.nodes.size());
  for (int i = 0; i < mesh.node_columns; ++i) {
    int gained = 0;
    for (int j = 0; j < mesh.node_rows; ++j) {
      const int nd = mesh.node(i, j);
      if (will[nd] && !model.node_active(nd)) ++gained;
    }
    for (int j = 0; j < mesh.node_rows; ++j) source[mesh.node(i, j)] = mesh.node(i, j >= gained ? j - gained : j);
  }
  return source;
}

// The silo walls' friction during a layered fill: none within `depth` below the surface of
// layer k (its height at the node's x), the wall's own friction below it (depth 0: everywhere).
void set_agitated_wall_friction(SolidModel& model, const Mesh& mesh, const FillOptions& o, int k, double depth,
                                const std::vector<double>& wall_mu) {
  const double dz = silo_top(o.mesh, 0.0) / o.layers;
  for (std::size_t c = 0; c < model.contacts().size(); ++c) {
    const WallContact& wc = model.contacts()[c];
    if (wc.kind == WallKind::kBase) continue;
    const Eigen::Vector2d x = mesh.nodes[wc.node];
    const double surface = silo_top(o.mesh, x.x()) - (o.layers - k) * dz;
    const bool agitated = depth > 0.0 && x.y() > surface - depth;
    model.set_contact_friction(c, agitated ? 0.0 : wall_mu[c]);
  }
}

// Layer by layer: full gravity, each layer's elements activated and their load factor raised
// from 0 to 1 in a stage.
bool load_by_layers(StageRunner& stages, SolidModel& model, const Mesh& mesh, const FillOptions& o) {
  model.set_body_force({0.0, -o.unit_weight});
  std::vector<double> wall_mu;
  for (const WallContact& wc : model.contacts()) wall_mu.push_back(wc.mu);
  const bool agitation = o.wall_agitated_depth > 0.0;
  std::vector<char> active(mesh.elements.size(), 0);
  bool ok = true, first = true;
  for (int k = 1; k <= o.layers && ok; ++k) {
    std::vector<char> next = active;
    const std::vector<int> added = elements_of_layer(mesh, o, k, next);
    if (added.empty()) continue;
    if (!first) place_new_nodes(model, mesh);
    if (!first && o.predict_from_surface) stages.set_predictor_source(shifted_by_new_nodes(model, mesh, next));
    first = false;
    model.set_active(next);
    active = next;
    if (agitation) set_agitated_wall_friction(model, mesh, o, k, o.wall_agitated_depth, wall_mu);
    ok = stages.run("layer " + std::to_string(k) + "/" + std::to_string(o.layers), [&](double lambda) {
      for (int e : added) model.set_load_factor(e, lambda);
    });
  }
  // The filled state keeps its pressures; the walls' friction is restored (from zero shear)
  // for what follows, a discharge: the stream's agitation has stopped.
  if (agitation) set_agitated_wall_friction(model, mesh, o, o.layers, 0.0, wall_mu);
  return ok;
}

}  // namespace

FillResult run_fill(const FillOptions& o, std::ostream* log) { return run_fill_session(o, log, nullptr); }

FillResult run_fill_session(const FillOptions& options, std::ostream* log, FillSession* keep) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.gravity_steps < 1) throw InputError("fem.loading.gravity_steps must be at least 1");
  if (options.layers < 1) throw InputError("fem.loading.layers must be at least 1");
  if (options.threads > 0) omp_set_num_threads(options.threads);
  FillResult res;
  FillOptions o = options;
  if (o.agitated_depth_from_fill_test) {
    res.agitated_depth = identify_agitated_depth(o, *o.agitated_depth_from_fill_test, 0.002, log);
    o.wall_agitated_depth = res.agitated_depth->depth;
    o.agitated_depth_from_fill_test.reset();
    if (log)
      *log << "fem: agitated depth " << o.wall_agitated_depth << " m (the FEM column develops wall friction "
           << res.agitated_depth->friction << ")"
           << (res.agitated_depth->within ? "" : ", the target out of reach: clamped") << "\n";
  }
  res.half = o.mesh.half;
  Mesh mesh = make_silo_mesh(o.mesh);
  res.section = o.mesh.section;
  auto model_ptr = std::make_unique<SolidModel>(mesh, make_material(o), o.bbar, o.mesh.section);
  SolidModel& model = *model_ptr;
  const double kn = wall_penalty(o, mesh);
  res.normal_stiffness = kn;
  add_vertical_walls(model, mesh, o, kn);
  std::vector<int> base = add_bottom(model, mesh, o, kn);
  res.degrees_of_freedom = model.dof_count();
  auto lin_ptr = std::make_unique<SparseDirectSolver>(model.pattern(), o.linear);
  SparseDirectSolver& lin = *lin_ptr;
  if (log) {
    warn_if_layer_steps_may_fall(o, *log);
    *log << "fem: " << mesh.elements.size() << " B-bar Q4 elements, " << model.dof_count() << " dofs, "
         << (o.mesh.section == Section::kAxisymmetric
                 ? "axisymmetric (0 <= r <= W/2, u_r = 0 on the axis; forces on the whole ring, N)"
             : o.mesh.half ? "half model (the scene is symmetric about x = 0: u_x = 0 there)"
                           : "full model")
         << ", wall penalty " << kn << " Pa/m, linear solver " << lin.backend() << ", nonlinear solver "
         << method_name(o.solver.method) << "\n";
  }

  StageRunner stages(model, lin, o, res, log);
  const bool ok =
      o.method == FillMethod::kGravity ? load_by_gravity(stages, model, o) : load_by_layers(stages, model, mesh, o);
  res.converged = ok;
  if (!ok) res.message = res.stages.back().name + ": " + res.stages.back().summary.message;

  collect_state(model, res);
  res.mesh = std::move(mesh);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (log) {
    *log << "fem: weight " << res.weight << " " << force_unit(res.section) << " = base " << res.base_force
         << " + walls " << res.wall_force << " (relative error " << res.equilibrium_error << "), "
         << res.newton_iterations << " iterations, " << res.wall_time_s << " s\n";
  }
  if (keep) {
    keep->model = std::move(model_ptr);
    keep->lin = std::move(lin_ptr);
    keep->base_nodes = std::move(base);
  }
  return res;
}

void collect_state(SolidModel& model, FillResult& res) {
  const Mesh& mesh = model.mesh();
  const std::size_t ne = mesh.elements.size();
  res.section = model.section();
  res.base_force = res.wall_force = 0.0;
  res.wall.clear();
  // Supports: held y-dofs and contacts (see solid_model.hpp for the sign of the residual).
  Eigen::VectorXd r;
  model.evaluate(model.displacement(), r, false);
  const Eigen::VectorXd& rf = model.full_residual();
  res.weight = model.active_weight();
  for (int d = 1; d < model.dof_count(); d += 2)
    if (model.is_held(d) && model.node_active(d / 2)) res.base_force += rf(d);
  for (std::size_t c = 0; c < model.contacts().size(); ++c) {
    const WallContact& wc = model.contacts()[c];
    if (!model.node_active(wc.node)) continue;
    // A node held in both directions (rough base corner) carries its load as a support
    // reaction; its contact has no pressure of its own and is left out of the profiles.
    if (model.is_held(2 * wc.node) && model.is_held(2 * wc.node + 1)) continue;
    const ContactState& cs = model.contact_states()[c];
    const double fy = -wc.weight * (cs.pressure * wc.normal.y() + cs.shear * wc.tangent.y());
    (wc.kind == WallKind::kBase ? res.base_force : res.wall_force) += fy;
    WallSample s;
    s.x = mesh.nodes[wc.node].x();
    s.z = mesh.nodes[wc.node].y();
    s.pressure = cs.pressure;
    s.shear = -cs.shear;
    s.kind = wc.kind;
    s.side = wc.side;
    s.slipping = cs.slipping;
    s.length = wc.length;
    res.wall.push_back(s);
  }
  res.equilibrium_error = std::abs(res.weight - res.base_force - res.wall_force) / res.weight;
  res.displacement = model.displacement();
  res.active = model.active();
  res.element_stress.resize(ne);
  res.element_status.resize(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    res.element_stress[e] = model.element_stress(static_cast<int>(e));
    int st = 0;
    for (int q = 0; q < 4; ++q) st = std::max(st, static_cast<int>(model.states()[4 * e + q].status));
    res.element_status[e] = st;
  }
}

std::vector<WallSample> wall_profile(const FillResult& r, int side, bool include_hopper) {
  std::vector<WallSample> out;
  for (const auto& s : r.wall)
    if (s.side == side && (s.kind == WallKind::kVertical || (include_hopper && s.kind == WallKind::kHopper)))
      out.push_back(s);
  std::sort(out.begin(), out.end(), [](const WallSample& a, const WallSample& b) { return a.z < b.z; });
  // The hopper/vertical corner node appears twice; keep both (distinct walls).
  return out;
}

double mean_vertical_stress(const FillResult& r, double z) {
  // Per element column (structured mesh): -sigma_yy interpolated linearly between the centroids
  // of the elements above and below z (second-order accurate), weighted by the column's share of
  // the cross-section: its width (plane), the annulus pi (r1^2 - r0^2) (axisymmetric).
  const int ny = r.mesh.node_rows - 1;
  double sum = 0.0, len = 0.0;
  for (int i = 0; i + 1 < r.mesh.node_columns; ++i) {
    const double x0 = r.mesh.nodes[r.mesh.node(i, 0)].x(), x1 = r.mesh.nodes[r.mesh.node(i + 1, 0)].x();
    const double width = r.section == Section::kAxisymmetric ? M_PI * (x1 * x1 - x0 * x0) : x1 - x0;
    int below = -1;
    for (int j = 0; j < ny; ++j) {
      const int e = i * ny + j;
      if (!r.active.empty() && !r.active[e]) break;
      if (r.mesh.centroid(e).y() <= z) below = j;
    }
    if (below < 0 || below + 1 >= ny) continue;
    const int e0 = i * ny + below, e1 = e0 + 1;
    if (!r.active.empty() && !r.active[e1]) continue;
    const double y0 = r.mesh.centroid(e0).y(), y1 = r.mesh.centroid(e1).y();
    const double t = (z - y0) / (y1 - y0);
    sum += -((1.0 - t) * r.element_stress[e0](1) + t * r.element_stress[e1](1)) * width;
    len += width;
  }
  return len > 0.0 ? sum / len : 0.0;
}

}  // namespace silo::fem

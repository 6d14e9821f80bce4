#include "silo/fem/newmark.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "silo/core/error.hpp"
#include "silo/fem/element_q4.hpp"
#include "silo/fem/linear_solver.hpp"
#include "silo/fem/nonlinear_solver.hpp"

namespace silo::fem {
namespace {

// Integral of N_a over the active elements per degree of freedom (both components of a node
// alike), m^2 per metre (axisymmetric: the ring's volume, m^3); held entries 0.
Eigen::VectorXd nodal_volume(const SolidModel& model) {
  const Mesh& mesh = model.mesh();
  Eigen::VectorXd vol = Eigen::VectorXd::Zero(model.dof_count());
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    if (!model.active()[e]) continue;
    const auto& el = mesh.elements[e];
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh.nodes[el[a]];
    for (const Q4Point& p : q4_points(x, true, model.section()))
      for (int a = 0; a < 4; ++a) {
        vol(2 * el[a]) += p.weight * p.shape(a);
        vol(2 * el[a] + 1) += p.weight * p.shape(a);
      }
  }
  for (int d = 0; d < model.dof_count(); ++d)
    if (model.is_held(d)) vol(d) = 0.0;
  return vol;
}

}  // namespace

Eigen::VectorXd lumped_mass(const SolidModel& model, double density) { return density * nodal_volume(model); }

// The kinematics of one trial displacement: Newmark's a_n+1 and v_n+1 given u_n+1.
struct NewmarkIntegrator::Trial {
  double dt = 0.0;
  Eigen::VectorXd u, v, a, f_load;
};

NewmarkIntegrator::NewmarkIntegrator(SolidModel& model, SparseDirectSolver& lin, double density,
                                     const Eigen::Vector2d& body_force, const NewmarkOptions& o, TimeLoad load,
                                     double t0, const Eigen::VectorXd& v0)
    : model_(model), lin_(lin), o_(o), load_(std::move(load)), t_(t0) {
  if (!(o.alpha >= -1.0 / 3.0 - 1e-12 && o.alpha <= 0.0))
    throw InputError("HHT alpha = " + std::to_string(o.alpha) + " outside [-1/3, 0]");
  beta_ = 0.25 * (1.0 - o.alpha) * (1.0 - o.alpha);
  gamma_ = 0.5 - o.alpha;
  const int n = model.dof_count();
  const Eigen::VectorXd vol = nodal_volume(model);
  m_ = density * vol;
  // The body force as the model lumps it: the integral of N_a times b (solid_model.cpp).
  body_ = Eigen::VectorXd::Zero(n);
  for (int d = 0; d < n; ++d) body_(d) = vol(d) * body_force(d % 2);
  v_ = v0.size() == n ? v0 : Eigen::VectorXd::Zero(n);
  mask_held(v_);
  f_load_ = Eigen::VectorXd::Zero(n);
  if (load_) load_(t_, f_load_);
  model.set_extra_force(f_load_);
  const CscPattern& pat = model.pattern();
  diag_.assign(n, 0);
  for (int c = 0; c < n; ++c)
    for (int k = pat.outer[c]; k < pat.outer[c + 1]; ++k)
      if (pat.inner[k] == c) diag_[c] = k;
  if (o.rayleigh_stiffness > 0.0) {
    model.assemble_elastic_tangent();
    k0_ = model.tangent_values();
  }
  model.evaluate(model.displacement(), r_, false);
  Eigen::VectorXd cv;
  damping_force(v_, cv);
  a_ = Eigen::VectorXd::Zero(n);
  for (int d = 0; d < n; ++d)
    if (m_(d) > 0.0) a_(d) = -(cv(d) + r_(d)) / m_(d);
  e_.kinetic = 0.5 * v_.dot(m_.cwiseProduct(v_));
  kinetic0_ = e_.kinetic;
}

void NewmarkIntegrator::mask_held(Eigen::VectorXd& x) const {
  for (int d = 0; d < model_.dof_count(); ++d)
    if (model_.is_held(d)) x(d) = 0.0;
}

// C v = a_M M v + b_K K_0 v (held entries 0).
void NewmarkIntegrator::damping_force(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  out = o_.rayleigh_mass * m_.cwiseProduct(v);
  if (!k0_.empty()) {
    Eigen::VectorXd kv;
    lin_.multiply(k0_, v, kv);
    out += o_.rayleigh_stiffness * kv;
  }
  mask_held(out);
}

// R = M a_n+1 + C [(1 + alpha) v_n+1 - alpha v_n] + (1 + alpha) r_n+1 - alpha r_n (held 0).
void NewmarkIntegrator::dynamic_residual(const Trial& tr, const Eigen::VectorXd& r_s, Eigen::VectorXd& out) const {
  const double al = o_.alpha;
  Eigen::VectorXd cv_next, cv_now;
  damping_force(tr.v, cv_next);
  damping_force(v_, cv_now);
  out = m_.cwiseProduct(tr.a) + (1.0 + al) * (cv_next + r_s) - al * (cv_now + r_);
  mask_held(out);
}

void NewmarkIntegrator::accept(const Trial& tr, const Eigen::VectorXd& r_s, double residual) {
  const Eigen::VectorXd du = tr.u - model_.displacement();
  Eigen::VectorXd cv_now, cv_next;
  damping_force(v_, cv_now);
  damping_force(tr.v, cv_next);
  const double w_r = 0.5 * du.dot(r_ + r_s);
  const double w_body = du.dot(body_);
  const double w_load = 0.5 * du.dot(f_load_ + tr.f_load);
  e_.body_work += w_body;
  e_.load_work += w_load;
  e_.internal_work += w_r + w_body + w_load;
  e_.damping_work += 0.5 * du.dot(cv_now + cv_next);
  e_.kinetic = 0.5 * tr.v.dot(m_.cwiseProduct(tr.v));
  e_.error = e_.kinetic - kinetic0_ + e_.internal_work + e_.damping_work - e_.body_work - e_.load_work;
  e_.error_bound += 0.5 * du.norm() * (last_residual_ + residual);
  last_residual_ = residual;
  model_.commit(tr.u);
  v_ = tr.v;
  a_ = tr.a;
  r_ = r_s;
  f_load_ = tr.f_load;
  t_ += tr.dt;
}

NewmarkStep NewmarkIntegrator::substep(double dt) {
  NewmarkStep s;
  const int n = model_.dof_count();
  const double al = o_.alpha;
  const double c0 = 1.0 / (beta_ * dt * dt), c1 = 1.0 / (beta_ * dt), c2 = 0.5 / beta_ - 1.0;
  Trial tr;
  tr.dt = dt;
  tr.f_load = Eigen::VectorXd::Zero(n);
  if (load_) load_(t_ + dt, tr.f_load);
  model_.set_extra_force(tr.f_load);
  const Eigen::VectorXd& u_n = model_.displacement();
  const auto kinematics = [&](Trial& t) {
    t.a = c0 * (t.u - u_n) - c1 * v_ - c2 * a_;
    mask_held(t.a);
    t.v = v_ + dt * ((1.0 - gamma_) * a_ + gamma_ * t.a);
  };
  // Predictor: constant acceleration.
  tr.u = u_n + dt * v_ + 0.5 * dt * dt * a_;
  for (int d = 0; d < n; ++d)
    if (model_.is_held(d)) tr.u(d) = u_n(d);
  kinematics(tr);
  Eigen::VectorXd r_s, r_try, R, R_try, du;
  model_.evaluate(tr.u, r_s, true);
  dynamic_residual(tr, r_s, R);
  double norm = R.norm();
  // The scale of the forces in balance: the static one (body force, load, reactions) and the
  // inertial force of the predictor, so that free vibration without load has a scale too.
  const double target =
      o_.solver.tolerance * std::hypot(model_.force_scale(), m_.cwiseProduct(tr.a).norm(), m_.cwiseProduct(a_).norm());
  // Effective tangent: (1 + alpha) K_t + c0 M + (1 + alpha) gamma c1 C.
  const double cd = (1.0 + al) * gamma_ * c1;
  std::vector<double> values;
  for (int it = 0; it < o_.solver.max_iterations && !(norm <= target); ++it) {
    values = model_.tangent_values();
    for (double& x : values) x *= (1.0 + al);
    for (int d = 0; d < n; ++d)
      if (!model_.is_held(d)) values[diag_[d]] += (c0 + cd * o_.rayleigh_mass) * m_(d);
    if (!k0_.empty())
      for (std::size_t k = 0; k < values.size(); ++k) values[k] += cd * o_.rayleigh_stiffness * k0_[k];
    if (!lin_.factorize(values)) {
      s.message = "singular effective tangent at iteration " + std::to_string(it);
      break;
    }
    lin_.solve(-R, du);
    // Backtracking on ||R|| (backtracking_line_search), keeping the best trial when none
    // decreases enough.
    Trial trial = tr;
    const auto norm_at = [&](double lam) {
      trial.u = tr.u + lam * du;
      kinematics(trial);
      model_.evaluate(trial.u, r_try, true);
      dynamic_residual(trial, r_try, R_try);
      return R_try.norm();
    };
    const LineSearchStep ls = backtracking_line_search(norm_at, norm, o_.solver.max_backtracks);
    s.iterations = it + 1;
    if (!std::isfinite(ls.norm)) {
      s.message = "residual not finite";
      break;
    }
    if (!ls.last_is_best) norm_at(ls.alpha);  // the trial states of the best point
    tr = trial;
    r_s = r_try;
    R = R_try;
    norm = R.norm();
  }
  s.residual = norm;
  s.converged = norm <= target;
  if (s.converged) {
    accept(tr, r_s, norm);
  } else if (s.message.empty()) {
    s.message = "no convergence in " + std::to_string(o_.solver.max_iterations) + " iterations, residual " +
                std::to_string(norm) + " against " + std::to_string(target) + " at t = " + std::to_string(t_ + dt) +
                " s";
  }
  return s;
}

NewmarkStep NewmarkIntegrator::advance(double dt) {
  NewmarkStep total;
  const double t_end = t_ + dt;
  double h = dt;
  while (t_ < t_end - 1e-12 * std::max(1.0, std::abs(t_end))) {
    h = std::min(h, t_end - t_);
    const NewmarkStep s = substep(h);
    total.iterations += s.iterations;
    total.residual = s.residual;
    if (s.converged) {
      ++total.substeps;
      continue;
    }
    if (total.cutbacks >= o_.max_cutbacks) {
      total.message = s.message + " after " + std::to_string(total.cutbacks) + " halvings of the time step";
      model_.set_extra_force(f_load_);
      Eigen::VectorXd r;
      model_.evaluate(model_.displacement(), r, false);  // trial states back to the converged state
      return total;
    }
    ++total.cutbacks;
    h *= 0.5;
  }
  total.converged = true;
  return total;
}

}  // namespace silo::fem

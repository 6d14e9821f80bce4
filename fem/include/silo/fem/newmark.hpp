#pragma once
/// Implicit time integration of the solid's motion, M a + C v + r(u, t) = 0, on the static
/// residual r = f_int + f_contact - f_body - f_load and consistent tangent of SolidModel: the
/// HHT-alpha scheme (Hilber, Hughes & Taylor 1977, Earthquake Eng. Struct. Dyn. 5:283-292),
///   M a_n+1 + C [(1 + alpha) v_n+1 - alpha v_n] + (1 + alpha) r(u_n+1, t_n+1) - alpha r(u_n, t_n) = 0,
///   u_n+1 = u_n + dt v_n + dt^2 [(1/2 - beta) a_n + beta a_n+1],  v_n+1 = v_n + dt [(1 - gamma) a_n + gamma a_n+1],
/// beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha, -1/3 <= alpha <= 0. alpha = 0 is Newmark's
/// trapezoidal rule (average acceleration), unconditionally stable and second order, which
/// dissipates nothing: with gamma = 1/2 and beta = 1/4, u_n+1 - u_n = dt (v_n + v_n+1) / 2, so
/// the change of kinetic energy over a step equals the trapezoidal work of -(C v + r) exactly,
/// for any nonlinear r (Hughes 1987, The Finite Element Method, sec. 9.3). alpha < 0 damps the
/// modes with omega dt >> 1 (the mesh's spurious high frequencies) and keeps second order
/// (Hilber et al. 1977, sec. 3).
///
/// Mass: lumped by rows, m_a = rho times the integral of N_a over the elements (the same
/// integral that lumps the body force, so f_body = m a_g exactly). Damping (optional): Rayleigh,
/// C = a_M M + b_K K_0 with K_0 the elastic stiffness of the state the integrator starts from.
/// Each step is solved by Newton on the effective tangent
///   M / (beta dt^2) + (1 + alpha) gamma / (beta dt) C + (1 + alpha) K_t
/// with a backtracking line search, to ||R|| <= tolerance * force scale as the static solver
/// (nonlinear_solver.hpp); a step that does not converge is halved (the load is a function of
/// time, so the halves see their own loads).
///
/// Energy bookkeeping per step (trapezoidal on the forces, exact for the body force which is
/// constant): kinetic T = v.M.v / 2; W_r = sum (u_n+1 - u_n).(r_n + r_n+1) / 2 the work done
/// against the static residual (strain energy, plastic and frictional dissipation, minus the
/// work of body force and load); W_c the same for C v. The balance error T - T_0 + W_r + W_c
/// vanishes for alpha = 0 up to the Newton residual: each step adds at most
/// |u_n+1 - u_n| (|R_n| + |R_n+1|) / 2 (Cauchy-Schwarz on the identity above), which the
/// integrator sums as the error's bound.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/nonlinear_solver.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {

class SparseDirectSolver;

struct NewmarkOptions {
  /// HHT alpha, in [-1/3, 0]; 0: trapezoidal rule (conserves energy; stable for a linear system,
  /// not always for a plastic one, docs/models.md "Dynamic discharge"). Typical -0.05: the modes
  /// with omega dt >> 1, which the mesh resolves badly, are damped (spectral radius at infinity
  /// (1 + alpha) / (1 - alpha) = 0.90 a step), while the damping of the resolved ones vanishes
  /// faster than omega dt (second order is kept; tests/fem/newmark_test.cpp measures both).
  double alpha = -0.05;
  double rayleigh_mass = 0.0;       ///< a_M, 1/s (C = a_M M + b_K K_0); 0: none
  double rayleigh_stiffness = 0.0;  ///< b_K, s; 0: none
  int max_cutbacks = 6;             ///< halvings of a step whose Newton does not converge
  NonlinearOptions solver;          ///< tolerance, max_iterations, max_backtracks (method unused)
};

/// The energy terms since the integrator started, J/m (per metre of thickness).
struct EnergyBalance {
  double kinetic = 0.0;        ///< T = v.M.v / 2 now
  double internal_work = 0.0;  ///< trapezoidal work of f_int + f_contact (strain, plastic, friction)
  double body_work = 0.0;      ///< work of the body force (gravity), exact
  double load_work = 0.0;      ///< trapezoidal work of the time-dependent nodal load
  double damping_work = 0.0;   ///< trapezoidal work of C v (Rayleigh damping)
  double error = 0.0;          ///< T - T_0 + internal + damping - body - load: 0 for alpha = 0
  double error_bound = 0.0;    ///< sum |du| (|R_n| + |R_n+1|) / 2: what the Newton tolerance allows
};

struct NewmarkStep {
  bool converged = false;
  int iterations = 0;
  int cutbacks = 0;
  int substeps = 0;
  double residual = 0.0;  ///< ||R|| of the last substep, N/m
  std::string message;
};

/// A nodal load that depends on time, N/m: fills f (size dof_count) at time t, s.
using TimeLoad = std::function<void(double t, Eigen::VectorXd& f)>;

/// Row-sum lumped mass per degree of freedom, kg/m: rho times the integral of N_a over the
/// active elements (both components of a node alike); held degrees of freedom get 0.
Eigen::VectorXd lumped_mass(const SolidModel& model, double density);

class NewmarkIntegrator {
 public:
  /// Starts from the model's converged displacement with velocity v0 (empty: at rest) at time
  /// t0; a_0 from the equation of motion at t0 (zero in static equilibrium). density: kg/m^3;
  /// body_force: the body force per unit volume the model was given (SolidModel::set_body_force),
  /// N/m^3, used only to split the energy into its terms. `load` may be empty (none). Throws
  /// InputError for alpha outside [-1/3, 0].
  NewmarkIntegrator(SolidModel& model, SparseDirectSolver& lin, double density, const Eigen::Vector2d& body_force,
                    const NewmarkOptions& o, TimeLoad load = {}, double t0 = 0.0,
                    const Eigen::VectorXd& v0 = Eigen::VectorXd());

  /// Advances the state by dt, s (halved on failure). On failure the model keeps the last
  /// converged state and time() the time it reached.
  NewmarkStep advance(double dt);

  double time() const { return t_; }
  const Eigen::VectorXd& velocity() const { return v_; }
  const Eigen::VectorXd& acceleration() const { return a_; }
  const Eigen::VectorXd& mass() const { return m_; }
  const EnergyBalance& energy() const { return e_; }
  /// The static residual r(u_n, t_n) of the converged state, N/m (held entries 0).
  const Eigen::VectorXd& static_residual() const { return r_; }

 private:
  struct Trial;
  NewmarkStep substep(double dt);
  void dynamic_residual(const Trial& tr, const Eigen::VectorXd& r_s, Eigen::VectorXd& out) const;
  void damping_force(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  void accept(const Trial& tr, const Eigen::VectorXd& r_s, double residual);
  void mask_held(Eigen::VectorXd& x) const;

  SolidModel& model_;
  SparseDirectSolver& lin_;
  NewmarkOptions o_;
  TimeLoad load_;
  double beta_, gamma_;
  double t_;
  Eigen::VectorXd m_, body_;    // lumped mass; body force on the nodes
  Eigen::VectorXd v_, a_, r_;   // converged velocity, acceleration, static residual
  Eigen::VectorXd f_load_;      // the load at t_
  std::vector<double> k0_;      // elastic stiffness for the Rayleigh term (empty without)
  std::vector<int> diag_;       // position of each diagonal entry in the pattern
  double last_residual_ = 0.0;  // ||R|| at the converged state
  double kinetic0_ = 0.0;       // T at the start
  EnergyBalance e_;
};

}  // namespace silo::fem

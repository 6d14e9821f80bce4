#pragma once
/// The discrete plane-strain or axisymmetric problem (section.hpp): a mesh of B-bar quads of one
/// material, held degrees of freedom, wall contacts, gravity. Axisymmetric, every volume and
/// force is that of the whole ring (element_q4.hpp), so "N/m" below reads "N". Residual and
/// consistent tangent are assembled into a sparsity pattern built once (compressed columns, all
/// elements and contacts included, so that activating layers never changes it; the linear solver
/// factorises the block of the free dofs, SparseDirectSolver::factorize with free_dofs()); the element loop
/// runs in parallel (OpenMP) into per-element buffers that are then scattered serially (no
/// atomics).
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "silo/fem/material.hpp"
#include "silo/fem/mesh.hpp"
#include "silo/fem/section.hpp"
#include "silo/fem/wall_interface.hpp"

namespace silo::fem {

/// Compressed sparse columns, 0-based (what the linear solvers map without copying).
struct CscPattern {
  int size = 0;
  std::vector<int> outer;  ///< size + 1 column starts
  std::vector<int> inner;  ///< row indices
};

class SolidModel {
 public:
  SolidModel(Mesh mesh, std::shared_ptr<const Material> material, bool bbar = true,
             Section section = Section::kPlaneStrain);

  const Mesh& mesh() const { return mesh_; }
  Section section() const { return section_; }
  int dof_count() const { return static_cast<int>(2 * mesh_.nodes.size()); }
  const Material& material() const { return *material_; }
  /// Replace the material law between stages (all history is in the states, which are kept).
  void set_material(std::shared_ptr<const Material> m) { material_ = std::move(m); }

  /// Hold a degree of freedom at its current value (2 * node + 0 for x, + 1 for y).
  void hold(int dof) { held_[dof] = 1; }
  /// Free a held degree of freedom (a support replaced by a contact).
  void release(int dof) { held_[dof] = 0; }
  /// Move the wall of contact c along its normal, m (see WallContact::wall_offset).
  void set_wall_offset(std::size_t c, double offset) { contacts_[c].wall_offset = offset; }
  /// Fix contact c open or closed for the next solves, or make it unilateral again (WallContact::mode).
  void set_contact_mode(std::size_t c, int mode) { contacts_[c].mode = mode; }
  /// Set the Coulomb coefficient of contact c. A change restarts its shear from zero at the
  /// node's current displacement (the converged pressure is kept).
  void set_contact_friction(std::size_t c, double mu);
  bool is_held(int dof) const { return held_[dof] != 0 || !node_active_[dof / 2]; }
  /// 1 for each dof that is not held (the dofs of the system that evaluate's tangent couples;
  /// the others have identity rows and columns there).
  std::vector<char> free_dofs() const;
  void add_contact(const WallContact& c);
  const std::vector<WallContact>& contacts() const { return contacts_; }
  /// Elements that carry stiffness and weight; nodes of no active element are held. Contacts
  /// of nodes that become active start stress-free at the node's current displacement.
  void set_active(std::vector<char> active);
  const std::vector<char>& active() const { return active_; }
  bool node_active(int n) const { return node_active_[n] != 0; }
  /// Body force per unit volume, N/m^3 (gravity: (0, -gamma)).
  void set_body_force(const Eigen::Vector2d& b) { body_ = b; }
  /// Fraction of the body force that element e carries (a layer being placed in sub-steps).
  void set_load_factor(int e, double f) { load_factor_[e] = f; }
  /// An extra nodal force vector, N/m (tests: manufactured body forces).
  void set_extra_force(const Eigen::VectorXd& f) { extra_ = f; }

  /// Residual r = f_int + f_contact - f_ext at u (held entries zeroed); with `tangent`, also
  /// the consistent tangent into tangent_values() (held rows and columns replaced by identity).
  /// Trial states are kept until commit(). Pure in u given the converged state.
  void evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& r, bool tangent);
  /// Assemble into tangent_values() the elastic stiffness of the converged state instead of
  /// the consistent tangent: every active point with its elastic matrix D(E(sigma_n)) and
  /// every contact touching at the converged displacement in stick (held rows and columns
  /// identity, as in evaluate): the stiffest matrix of the increment, whose diagonal damps the
  /// pseudo-transient fallback (solve_step_pseudo_transient). Trial states are not touched.
  void assemble_elastic_tangent();
  const CscPattern& pattern() const { return pattern_; }
  const std::vector<double>& tangent_values() const { return values_; }
  /// sqrt(|f_ext|^2 + |support reactions|^2) at the last evaluate, N/m (for tolerances).
  double force_scale() const { return force_scale_; }

  /// Accept the last evaluate(u): trial states become converged, u the reference displacement.
  void commit(const Eigen::VectorXd& u);
  const Eigen::VectorXd& displacement() const { return u_; }
  /// Set the converged displacement of node n (placing a new layer on the deformed surface).
  void set_node_displacement(int n, const Eigen::Vector2d& d) { u_.segment<2>(2 * n) = d; }

  /// Converged quadrature-point states, 4 per element.
  const std::vector<MaterialState>& states() const { return states_; }
  const std::vector<ContactState>& contact_states() const { return contact_states_; }
  /// Unconstrained f_int + f_contact - f_ext at the last evaluate: at held dofs, the support
  /// reaction (N/m) that the support exerts on the solid.
  const Eigen::VectorXd& full_residual() const { return r_full_; }
  /// Weight carried by the active elements, N/m: |b_y| times their area and load factor.
  double active_weight() const;
  /// Element-mean stress (average of the 4 points), Pa.
  Vec4 element_stress(int e) const;

 private:
  void build_pattern();
  Mesh mesh_;
  std::shared_ptr<const Material> material_;
  bool bbar_;
  Section section_;
  std::vector<char> held_, active_, node_active_;
  std::vector<WallContact> contacts_;
  std::vector<ContactState> contact_states_, contact_trial_;
  Eigen::Vector2d body_ = Eigen::Vector2d::Zero();
  std::vector<double> load_factor_;
  Eigen::VectorXd extra_;
  Eigen::VectorXd u_, r_full_;
  std::vector<MaterialState> states_, trial_;
  std::vector<double> elem_weight_;                  // 4 per element (Gauss weight * det J [* 2 pi r])
  std::vector<Eigen::Matrix<double, 4, 8>> elem_b_;  // 4 per element
  std::vector<Eigen::Vector4d> elem_nodal_area_;     // integral of N_a per element (over its volume)
  CscPattern pattern_;
  std::vector<double> values_;
  std::vector<int> elem_pos_;  // 64 per element: positions in values_
  std::vector<int> node_pos_;  // 4 per node: its 2x2 diagonal block
  std::vector<int> diag_pos_;  // per dof
  std::vector<double> ke_buf_, fe_buf_;
  double force_scale_ = 1.0;
};

}  // namespace silo::fem

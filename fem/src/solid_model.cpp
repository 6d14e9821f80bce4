#include "silo/fem/solid_model.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "silo/fem/element_q4.hpp"

namespace silo::fem {

SolidModel::SolidModel(Mesh mesh, std::shared_ptr<const Material> material, bool bbar, Section section)
    : mesh_(std::move(mesh)), material_(std::move(material)), bbar_(bbar), section_(section) {
  const int n = dof_count();
  const std::size_t ne = mesh_.elements.size();
  held_.assign(n, 0);
  active_.assign(ne, 1);
  load_factor_.assign(ne, 1.0);
  node_active_.assign(mesh_.nodes.size(), 1);
  u_ = Eigen::VectorXd::Zero(n);
  r_full_ = Eigen::VectorXd::Zero(n);
  extra_ = Eigen::VectorXd::Zero(n);
  states_.assign(4 * ne, MaterialState{});
  trial_ = states_;
  elem_weight_.resize(4 * ne);
  elem_b_.resize(4 * ne);
  elem_nodal_area_.resize(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    std::array<Eigen::Vector2d, 4> x;
    for (int a = 0; a < 4; ++a) x[a] = mesh_.nodes[mesh_.elements[e][a]];
    const auto pts = q4_points(x, bbar_, section_);
    elem_nodal_area_[e].setZero();
    for (int q = 0; q < 4; ++q) {
      elem_b_[4 * e + q] = pts[q].b;
      elem_weight_[4 * e + q] = pts[q].weight;
      elem_nodal_area_[e] += pts[q].weight * pts[q].shape;
    }
  }
  ke_buf_.assign(64 * ne, 0.0);
  fe_buf_.assign(8 * ne, 0.0);
  build_pattern();
}

void SolidModel::build_pattern() {
  const int n = dof_count();
  std::vector<std::vector<int>> cols(n);
  for (const auto& el : mesh_.elements)
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b) cols[2 * el[b / 2] + b % 2].push_back(2 * el[a / 2] + a % 2);
  for (int d = 0; d < n; ++d) {
    cols[d].push_back(d);
    cols[d].push_back(d % 2 == 0 ? d + 1 : d - 1);  // node block, for contacts
    std::sort(cols[d].begin(), cols[d].end());
    cols[d].erase(std::unique(cols[d].begin(), cols[d].end()), cols[d].end());
  }
  pattern_.size = n;
  pattern_.outer.assign(n + 1, 0);
  for (int d = 0; d < n; ++d) pattern_.outer[d + 1] = pattern_.outer[d] + static_cast<int>(cols[d].size());
  pattern_.inner.clear();
  pattern_.inner.reserve(pattern_.outer[n]);
  for (int d = 0; d < n; ++d) pattern_.inner.insert(pattern_.inner.end(), cols[d].begin(), cols[d].end());
  values_.assign(pattern_.inner.size(), 0.0);
  auto pos = [&](int row, int col) {
    const auto begin = pattern_.inner.begin() + pattern_.outer[col];
    const auto end = pattern_.inner.begin() + pattern_.outer[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - pattern_.inner.begin());
  };
  elem_pos_.resize(64 * mesh_.elements.size());
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e) {
    const auto& el = mesh_.elements[e];
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b) elem_pos_[64 * e + 8 * b + a] = pos(2 * el[a / 2] + a % 2, 2 * el[b / 2] + b % 2);
  }
  node_pos_.resize(4 * mesh_.nodes.size());
  diag_pos_.resize(n);
  for (std::size_t i = 0; i < mesh_.nodes.size(); ++i)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        node_pos_[4 * i + 2 * b + a] = pos(2 * static_cast<int>(i) + a, 2 * static_cast<int>(i) + b);
  for (int d = 0; d < n; ++d) diag_pos_[d] = pos(d, d);
}

std::vector<char> SolidModel::free_dofs() const {
  std::vector<char> free(dof_count());
  for (int d = 0; d < dof_count(); ++d) free[d] = is_held(d) ? 0 : 1;
  return free;
}

void SolidModel::add_contact(const WallContact& c) {
  contacts_.push_back(c);
  contact_states_.emplace_back();
  contact_trial_.emplace_back();
}

void SolidModel::set_active(std::vector<char> active) {
  active_ = std::move(active);
  const std::vector<char> before = node_active_;
  std::fill(node_active_.begin(), node_active_.end(), 0);
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e)
    if (active_[e])
      for (int nd : mesh_.elements[e]) node_active_[nd] = 1;
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    const int nd = contacts_[c].node;
    if (node_active_[nd] && !before[nd]) {
      contact_states_[c] = ContactState{};
      contact_states_[c].tangential_u = u_.segment<2>(2 * nd).dot(contacts_[c].tangent);
    }
  }
}

void SolidModel::set_contact_friction(std::size_t c, double mu) {
  if (contacts_[c].mu == mu) return;
  contacts_[c].mu = mu;
  contact_states_[c].shear = 0.0;
  contact_states_[c].slipping = false;
  contact_states_[c].tangential_u = u_.segment<2>(2 * contacts_[c].node).dot(contacts_[c].tangent);
}

double SolidModel::active_weight() const {
  double w = 0.0;
  for (std::size_t e = 0; e < mesh_.elements.size(); ++e)
    if (active_[e]) w += load_factor_[e] * elem_nodal_area_[e].sum();
  return w * std::abs(body_.y());
}

Vec4 SolidModel::element_stress(int e) const {
  Vec4 s = Vec4::Zero();
  for (int q = 0; q < 4; ++q) s += states_[4 * e + q].stress;
  return 0.25 * s;
}

void SolidModel::evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& r, bool tangent) {
  const int n = dof_count();
  const int ne = static_cast<int>(mesh_.elements.size());
  const Material& mat = *material_;
#pragma omp parallel for schedule(static) if (ne >= 2000)  // threads cost more than they save below
  for (int e = 0; e < ne; ++e) {
    if (!active_[e]) continue;
    const auto& el = mesh_.elements[e];
    Eigen::Matrix<double, 8, 1> du;
    for (int a = 0; a < 4; ++a) du.segment<2>(2 * a) = u.segment<2>(2 * el[a]) - u_.segment<2>(2 * el[a]);
    Eigen::Map<Eigen::Matrix<double, 8, 8>> ke(&ke_buf_[64 * static_cast<std::size_t>(e)]);
    Eigen::Map<Eigen::Matrix<double, 8, 1>> fe(&fe_buf_[8 * static_cast<std::size_t>(e)]);
    ke.setZero();
    fe.setZero();
    for (int q = 0; q < 4; ++q) {
      const std::size_t k = 4 * static_cast<std::size_t>(e) + q;
      const auto& b = elem_b_[k];
      const MaterialUpdate up = mat.update(b * du, states_[k]);
      trial_[k] = up.state;
      fe.noalias() += elem_weight_[k] * (b.transpose() * up.state.stress);
      if (tangent) {
        if (up.state.status == MaterialStatus::kApex) {
          // A point at the apex has no stiffness (the consistent tangent is zero); a whole
          // patch of them makes the matrix singular. A stiffness 1e-6 of the elastic one keeps
          // it invertible; the residual is exact, so only the convergence rate is touched.
          const Mat4 d = mat.elastic().matrix_at(states_[k].stress);
          ke.noalias() += elem_weight_[k] * (b.transpose() * (up.tangent + 1e-6 * d)).lazyProduct(b);
        } else {
          // Coefficient-wise (lazy) products: at 8 x 4 x 8, Eigen's default takes its blocked
          // matrix-product kernel, whose packing costs more than the product here (perf).
          ke.noalias() += elem_weight_[k] * (b.transpose() * up.tangent).lazyProduct(b);
        }
      }
    }
    // External: body force consistently lumped, integral of N_a b over the element.
    for (int a = 0; a < 4; ++a) fe.segment<2>(2 * a) -= (load_factor_[e] * elem_nodal_area_[e](a)) * body_;
  }
  r_full_ = -extra_;
  if (tangent) std::fill(values_.begin(), values_.end(), 0.0);
  for (int e = 0; e < ne; ++e) {
    if (!active_[e]) continue;
    const auto& el = mesh_.elements[e];
    for (int a = 0; a < 8; ++a) r_full_(2 * el[a / 2] + a % 2) += fe_buf_[8 * static_cast<std::size_t>(e) + a];
    if (tangent)
      for (int k = 0; k < 64; ++k)
        values_[elem_pos_[64 * static_cast<std::size_t>(e) + k]] += ke_buf_[64 * static_cast<std::size_t>(e) + k];
  }
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    const WallContact& wc = contacts_[c];
    if (!node_active_[wc.node]) continue;
    const ContactResponse cr = wall_contact_response(wc, contact_states_[c], u.segment<2>(2 * wc.node));
    contact_trial_[c] = cr.state;
    r_full_.segment<2>(2 * wc.node) += cr.force;
    if (tangent)
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) values_[node_pos_[4 * wc.node + 2 * b + a]] += cr.tangent(a, b);
  }
  r = r_full_;
  double scale2 = 0.0;
  for (int d = 0; d < n; ++d) {
    if (is_held(d)) {
      scale2 += r(d) * r(d);  // support reactions count in the force scale
      r(d) = 0.0;
    }
  }
  // Scale for tolerances: the external (body + extra) force on active nodes.
  for (int e = 0; e < ne; ++e)
    if (active_[e])
      for (int a = 0; a < 4; ++a) scale2 += (load_factor_[e] * elem_nodal_area_[e](a) * body_).squaredNorm();
  scale2 += extra_.squaredNorm();
  force_scale_ = std::sqrt(scale2) + 1e-300;
  if (!tangent) return;
  for (int col = 0; col < n; ++col) {
    const bool col_held = is_held(col);
    for (int k = pattern_.outer[col]; k < pattern_.outer[col + 1]; ++k)
      if (col_held || is_held(pattern_.inner[k])) values_[k] = 0.0;
    if (col_held) values_[diag_pos_[col]] = 1.0;
  }
}

void SolidModel::assemble_elastic_tangent() {
  // The stiffest tangent of the increment: no point softened by yielding, no contact slipping,
  // so its diagonal is positive wherever the consistent one may vanish (apex, slip).
  const int n = dof_count();
  const int ne = static_cast<int>(mesh_.elements.size());
  const ElasticLaw& law = material_->elastic();
#pragma omp parallel for schedule(static) if (ne >= 2000)
  for (int e = 0; e < ne; ++e) {
    if (!active_[e]) continue;
    Eigen::Map<Eigen::Matrix<double, 8, 8>> ke(&ke_buf_[64 * static_cast<std::size_t>(e)]);
    ke.setZero();
    for (int q = 0; q < 4; ++q) {
      const std::size_t k = 4 * static_cast<std::size_t>(e) + q;
      const auto& b = elem_b_[k];
      ke.noalias() += elem_weight_[k] * (b.transpose() * law.matrix_at(states_[k].stress) * b);
    }
  }
  std::fill(values_.begin(), values_.end(), 0.0);
  for (int e = 0; e < ne; ++e) {
    if (!active_[e]) continue;
    for (int k = 0; k < 64; ++k)
      values_[elem_pos_[64 * static_cast<std::size_t>(e) + k]] += ke_buf_[64 * static_cast<std::size_t>(e) + k];
  }
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    const WallContact& wc = contacts_[c];
    if (!node_active_[wc.node] || u_.segment<2>(2 * wc.node).dot(wc.normal) - wc.wall_offset < 0.0) continue;
    const Eigen::Matrix2d k = wc.weight * (wc.normal_stiffness * wc.normal * wc.normal.transpose() +
                                           wc.tangential_stiffness * wc.tangent * wc.tangent.transpose());
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) values_[node_pos_[4 * wc.node + 2 * b + a]] += k(a, b);
  }
  for (int col = 0; col < n; ++col) {
    const bool col_held = is_held(col);
    for (int k = pattern_.outer[col]; k < pattern_.outer[col + 1]; ++k)
      if (col_held || is_held(pattern_.inner[k])) values_[k] = 0.0;
    if (col_held) values_[diag_pos_[col]] = 1.0;
  }
}

void SolidModel::commit(const Eigen::VectorXd& u) {
  const std::size_t ne = mesh_.elements.size();
  for (std::size_t e = 0; e < ne; ++e)
    if (active_[e])
      for (int q = 0; q < 4; ++q) states_[4 * e + q] = trial_[4 * e + q];
  for (std::size_t c = 0; c < contacts_.size(); ++c)
    if (node_active_[contacts_[c].node]) contact_states_[c] = contact_trial_[c];
  u_ = u;
}

}  // namespace silo::fem

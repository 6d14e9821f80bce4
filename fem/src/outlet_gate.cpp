#include "outlet_gate.hpp"

#include <cmath>
#include <limits>

namespace silo::fem {
namespace {

// Tributary lengths of the gate nodes (abscissae xs, sorted by x) along the gate, m. The axis
// of a half model is a symmetry line; the edge node at B/2 (fixed, not a gate node) takes the
// rest, and on a full model so does the one at -B/2.
std::vector<double> gate_tributary_lengths(const std::vector<double>& xs, double half_b, bool half) {
  std::vector<double> w(xs.size(), 0.0);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const double left = k > 0 ? 0.5 * std::abs(xs[k] - xs[k - 1]) : 0.0;  // axis: symmetry
    double right = 0.0;
    if (k + 1 < xs.size())
      right = 0.5 * std::abs(xs[k + 1] - xs[k]);
    else
      right = 0.5 * std::abs(half_b - std::abs(xs[k]));
    w[k] = left + right;
  }
  if (!half) w.front() += 0.5 * std::abs(xs.front() + half_b);
  return w;
}

// Upward force of the gate's contacts on the solid, N/m.
double gate_contact_reaction(const SolidModel& model, std::size_t first_contact) {
  double r = 0.0;
  for (std::size_t c = first_contact; c < model.contacts().size(); ++c)
    r += model.contacts()[c].weight * model.contact_states()[c].pressure;
  return r;
}

}  // namespace

std::vector<int> outlet_nodes(const Mesh& mesh, const std::vector<int>& base_nodes, const SiloMeshOptions& m) {
  const double half_b = 0.5 * m.outlet_width;
  std::vector<int> nodes;
  for (int nd : base_nodes)
    if (std::abs(mesh.nodes[nd].x() - m.outlet_offset) < half_b * (1.0 - 1e-9)) nodes.push_back(nd);
  return nodes;
}

double gate_pull_limit(const FillOptions& fill, const DischargeOptions& o) {
  // The tensile strength of the Mohr-Coulomb solid, the apex of its yield surface c cot(phi)
  // (Chen & Han 1988, Plasticity for Structural Engineers, sec. 5.3), over the gate (B/2 on the
  // half model). A larger pull is a solid held up by a tension it cannot carry: it would tear
  // off the gate, which a held gate cannot represent (and the released gate has no static
  // solution, see silo_discharge.hpp). A circular silo's gate is the disc pi (B/2)^2.
  const double half_b = 0.5 * fill.mesh.outlet_width;
  const double c_dis = std::isnan(o.cohesion) ? fill.cohesion : o.cohesion;
  const double gate = fill.mesh.section == Section::kAxisymmetric ? M_PI * half_b * half_b
                      : fill.mesh.half                            ? half_b
                                                                  : 2.0 * half_b;
  return fill.model == MaterialModel::kElastic || fill.phi <= 0.0 ? std::numeric_limits<double>::infinity()
                                                                  : c_dis / std::tan(fill.phi) * gate;
}

double held_gate_reaction(const SolidModel& model, const std::vector<int>& nodes) {
  double r = 0.0;
  for (int nd : nodes) r += model.full_residual()(2 * nd + 1);
  return r;
}

OutletGate open_outlet_gate(SolidModel& model, const std::vector<int>& nodes, bool unilateral, double normal_stiffness,
                            const SiloMeshOptions& m) {
  OutletGate gate;
  gate.nodes = nodes;
  gate.unilateral = unilateral;
  gate.first_contact = model.contacts().size();
  if (unilateral) {
    // A frictionless contact whose wall is moved down; u_x stays held on a rough gate.
    const Mesh& mesh = model.mesh();
    std::vector<double> xs;
    for (int nd : nodes) xs.push_back(mesh.nodes[nd].x());
    // The lengths are measured from the outlet's centre (e_o, 0 when centred).
    std::vector<double> from_centre = xs;
    for (double& x : from_centre) x -= m.outlet_offset;
    const std::vector<double> w = gate_tributary_lengths(from_centre, 0.5 * m.outlet_width, m.half);
    const bool ring = m.section == Section::kAxisymmetric;  // a node's ring: 2 pi r times its length
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      WallContact c;
      c.node = nodes[k];
      c.normal = {0.0, -1.0};
      c.tangent = {1.0, 0.0};
      c.weight = ring ? 2.0 * M_PI * xs[k] * w[k] : w[k];
      c.length = w[k];
      c.mu = 0.0;
      c.normal_stiffness = c.tangential_stiffness = normal_stiffness;
      c.kind = WallKind::kBase;
      c.side = 0;
      c.wall_offset = model.displacement()(2 * c.node + 1) * c.normal.y();
      gate.wall_offsets.push_back(c.wall_offset);
      model.add_contact(c);
      model.release(2 * c.node + 1);
    }
  } else {
    for (int nd : nodes) model.hold(2 * nd + 1);  // already held (rough or smooth base)
  }
  return gate;
}

double gate_reaction(const SolidModel& model, const OutletGate& gate) {
  return gate.unilateral ? gate_contact_reaction(model, gate.first_contact) : held_gate_reaction(model, gate.nodes);
}

}  // namespace silo::fem

#pragma once
// The outlet gate of a discharge (fem/silo_discharge.hpp): its nodes, how it is opened, the
// force it carries and how much it may pull. Internal to fem/.
#include <cstddef>
#include <vector>

#include "silo/fem/mesh.hpp"
#include "silo/fem/silo_discharge.hpp"
#include "silo/fem/solid_model.hpp"

namespace silo::fem {

struct OutletGate {
  std::vector<int> nodes;  // bottom-row nodes inside the outlet, |x| < B/2
  // Compression-only (DischargeOptions::unilateral_gate): frictionless contacts whose wall is
  // lowered. Otherwise the nodes stay held and their u_y is prescribed.
  bool unilateral = false;
  std::size_t first_contact = 0;     // the gate's contacts: [first_contact, contacts().size())
  std::vector<double> wall_offsets;  // per gate contact, its wall at the filled state, m
};

// The nodes of `base_nodes` strictly inside the outlet (width B, centred at e_o), in their order.
std::vector<int> outlet_nodes(const Mesh& mesh, const std::vector<int>& base_nodes, const SiloMeshOptions& m);

// What the held gate may pull on the solid, N/m: c cot(phi) over the modelled gate width, with
// the discharge's cohesion; infinite for an elastic or frictionless solid.
double gate_pull_limit(const FillOptions& fill, const DischargeOptions& o);

// Upward force of the held gate nodes on the solid at the last evaluate, N/m (their support
// reactions).
double held_gate_reaction(const SolidModel& model, const std::vector<int>& nodes);

// The gate made ready to be lowered from the filled state: held nodes (their u_y held), or
// compression-only contacts added to `model` with the wall penalty `normal_stiffness`, Pa/m.
OutletGate open_outlet_gate(SolidModel& model, const std::vector<int>& nodes, bool unilateral, double normal_stiffness,
                            const SiloMeshOptions& m);

// Upward force of the gate on the solid at the last evaluate, N/m.
double gate_reaction(const SolidModel& model, const OutletGate& gate);

}  // namespace silo::fem

#include "discharge_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "silo/core/error.hpp"

namespace silo::fem {

void check_discharge_options(const FillOptions& fill, const DischargeOptions& o) {
  if (o.steps < 1) throw InputError("fem.discharge.steps = " + std::to_string(o.steps) + ": at least 1");
  if (!(o.outlet_displacement > 0.0))
    throw InputError("fem.discharge.outlet_displacement = " + std::to_string(o.outlet_displacement) +
                     ": must be > 0 m");
  if (!(o.pressure_window > 0.0))
    throw InputError("fem.discharge.pressure_window = " + std::to_string(o.pressure_window) + ": must be > 0 m");
  if (fill.mesh.outlet_width <= 0.0)
    throw InputError("geometry.outlet_width = 0: a discharge needs an outlet (0 < outlet_width < width)");
  // Measured (bench/fem_axisym_results.md, "The discharge"): in a circular silo the held gate's
  // trapdoor leaves the solid standing as a dome over the outlet, only the bottom row over the
  // gate follows it, and a 14 deg cone reads as funnel flow where Jenike's conical limit
  // (37.9 deg) predicts mass flow; lower cohesion does not converge. Refused until that is
  // understood.
  if (fill.mesh.section == Section::kAxisymmetric)
    throw InputError(
        "geometry.shape = \"axisymmetric\" with fem.analysis = \"fill_discharge\": the FEM discharge of a "
        "circular silo is not verified (its solid hangs as a dome over the gate, bench/fem_axisym_results.md); "
        "allowed: fem.analysis = \"fill\", or geometry.shape = \"plane\"");
  if (fill.base == BaseCondition::kFrictional)
    throw InputError("fem.base.condition = \"frictional\": the discharge lowers a held gate; allowed: rough, smooth");
}

void check_outlet_resolved(const Mesh& mesh, const std::vector<int>& outlet_nodes, const SiloMeshOptions& m) {
  if (outlet_nodes.empty())
    throw InputError("fem.mesh.nx = " + std::to_string(m.nx) + ": no mesh node inside the outlet; refine the mesh");
  // The element row over the gate must be resolved: the gate sheds its load onto an arch over
  // the outlet, which spans B between the shear bands rising from the outlet edges and rises
  // about B/2 (the arch of an active trapdoor, Terzaghi 1943, Theoretical Soil Mechanics,
  // sec. 67). A B-bar Q4 row interpolates u linearly in height, so a row taller than B holds the
  // whole arch in one element: the solid over the gate can only move as a strip stuck to it,
  // and the load shed is hung from the held gate in tension. Measured (bench/extremes_report.md):
  // with rows of 1.39 B (6 x 18) the gate pulled 1.03e4 N/m on the solid, 14 times what the
  // solid can carry (c cot phi B/2), and every hopper read as funnel flow; with rows of 0.42 B
  // (6 x 60) the gate never pulls and the 5 deg hopper is in mass flow.
  const int rows = mesh.node_rows;
  double h_gate = 0.0;
  for (int nd : outlet_nodes)
    if (rows > 1 && nd % rows + 1 < rows) h_gate = std::max(h_gate, mesh.nodes[nd + 1].y() - mesh.nodes[nd].y());
  if (h_gate > m.outlet_width * (1.0 + 1e-9)) {
    const int ny_min = static_cast<int>(std::ceil(m.ny * h_gate / m.outlet_width));
    throw InputError("fem.mesh.ny = " + std::to_string(m.ny) + ": the element row over the outlet gate is " +
                     std::to_string(h_gate) +
                     " m high, more than the outlet width B = " + std::to_string(m.outlet_width) +
                     " m, too coarse to resolve the arch over the outlet (the gate would hang the solid in "
                     "tension); allowed: a row height <= B, i.e. fem.mesh.ny >= " +
                     std::to_string(ny_min));
  }
}

}  // namespace silo::fem

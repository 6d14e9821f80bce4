#pragma once
// What a DEM silo run writes of its filled state and its particles, whichever engine computed
// them (the built-in engine, run_dem.cpp; LAMMPS, run_lammps.cpp): the extent, the vertical
// equilibrium, the wall pressure and the Janssen fit from the samples of the averaging window,
// and the particle snapshots. The reductions themselves are dem/'s.
#include <iosfwd>
#include <vector>

#include "silo/core/result_store.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge_record.hpp"
#include "silo/dem/filled_walls.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/particles.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/wall_profiles.hpp"
#include "silo/dem/xdmf.hpp"

namespace silo::cli {

struct Snapshot {
  double time = 0;
  std::vector<double> x, y, d, vx, vy, w;
};

/// The discs' positions, diameters and velocities at `time`.
Snapshot snapshot_of(const dem::Particles& p, double time);

// The samples of the filled state's probes, taken over the averaging window (the last one is
// the final state).
struct FilledSamples {
  dem::ProbeAveraging averaging;
  dem::WallSnapshots walls;
  std::vector<dem::EquilibriumCheck> checks;
};

/// The filled-state report (extent, equilibrium, wall pressure, Janssen fit) of the discs at the
/// end of the window; returns what the discharge compares with.
dem::FilledReference report_filled_state(ResultWriter& out, const dem::Particles& particles, const dem::DemOptions& o,
                                         const FilledSamples& samples, std::ostream& log);

/// The contact law's time step and damping as the options resolved them (dt, its critical value
/// and fraction, the restitution coefficients and normal damping of a mean-size pair and wall
/// contact): the same in either engine, since both run the options' law.
void write_contact_law_scalars(ResultWriter& out, const dem::DemOptions& o);

/// The filling's end: whether it settled, when the last disc entered and the state settled, the
/// settling threshold and the achieved feed rate (the final kinetic energy is each engine's).
void write_fill_end_scalars(ResultWriter& out, const dem::FillSummary& fill);

/// Particle snapshots, the last one (the final state) as /fields/particles; returns what the
/// XDMF description lists.
std::vector<dem::XdmfSnapshot> write_particle_fields(ResultWriter& out, const std::vector<Snapshot>& snaps);

}  // namespace silo::cli

#pragma once
/// The outputs of `silo design` in its folder: design.csv and design.h5 (every case with its
/// geometry, zone maxima of the filling and discharge normal pressure, resultants, FEM/EN ratios
/// and flow pattern, with provenance), uncertainty.csv (each parameter's part in each zone
/// maximum) and, in design.h5, the normalised envelopes the figures draw (docs/design.md has the
/// layout). Each file is written beside its target and renamed into place.
#include <vector>

#include "design_jobs.hpp"
#include "design_loads.hpp"
#include "design_plan.hpp"
#include "silo/core/scene.hpp"

namespace silo::cli {

/// loads[case][variant], as DesignPlan::runs.
using DesignLoads = std::vector<std::vector<CaseLoads>>;

void write_design_outputs(const Scene& design, const DesignPlan& plan, const DesignLoads& loads,
                          const JobsSummary& jobs, const std::string& command);

}  // namespace silo::cli

#include "design.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <ostream>

#include <fmt/format.h>

#include "child_run.hpp"
#include "design_jobs.hpp"
#include "design_output.hpp"
#include "design_plan.hpp"
#include "mpi_farm.hpp"
#include "runners.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/text_file.hpp"
#include "silo/embedded.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

Scene read_design_scene(const fs::path& file, const std::vector<std::string>& overrides) {
  const Scene s = Scene::from_file(file, full_schema(), overrides);
  if (s.kind() != "design")
    throw InputError(
        fmt::format("{}: silo design needs a scene of kind 'design', this one is '{}'", file.string(), s.kind()));
  return s;
}

DesignLoads read_loads(const DesignPlan& p, const JobsSummary& jobs) {
  DesignLoads loads(p.cases.size());
  for (const auto& c : p.cases)
    for (std::size_t v = 0; v < p.variants.size(); ++v) {
      const CaseRuns& r = p.runs[c.index][v];
      const JobOutcome &f = jobs.outcomes[r.fem], &a = jobs.outcomes[r.analytic];
      CaseLoads l;
      if (f.ok && a.ok) {
        l = read_case_loads(p.jobs[r.fem].cached, p.jobs[r.analytic].cached, c, p.transition_band, p.discharge);
      } else if (a.ok && !f.kept.empty()) {
        // The FEM's filling converged but not its discharge (or the reverse): what converged is
        // read, the case is marked.
        l = read_case_loads(f.kept, p.jobs[r.analytic].cached, c, p.transition_band, false);
        const bool filled = l.ok && l.converged;
        l = filled ? l : CaseLoads{};
        l.converged = false;
        l.note = (filled ? "FEM discharge failed (its filling is kept): " : "FEM run failed: ") + f.note;
      } else {
        l.note = fmt::format("{} failed: {}", f.ok ? "analytic run" : "FEM run", f.ok ? a.note : f.note);
      }
      loads[c.index].push_back(std::move(l));
    }
  return loads;
}

// design.html and the figures by the embedded script (workflows/plots/design_report.py).
void write_report(const DesignPlan& p, std::ostream& log) {
  const fs::path script = p.out / "logs" / "design_report.py";
  write_text_file_atomically(script, std::string(embedded::design_report_py), "design report script");
  const fs::path report_log = p.out / "logs" / "report.log";
  const std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' '{}' '{}' > '{}' 2>&1", SILO_PYTHON, script.string(),
                                      (p.out / "design.h5").string(), p.out.string(), report_log.string());
  if (std::system(cmd.c_str()) != 0) throw RunError("design: the report failed:\n" + log_tail(report_log));
  log << "wrote " << (p.out / "design.html").string() << "\n";
}

}  // namespace

void check_design_scene(const Scene& scene) { read_design(scene, ""); }

int run_design(const DesignOptions& opt, std::ostream& log) {
  const Scene scene = read_design_scene(opt.scene, opt.overrides);
  DesignPlan plan = read_design(scene, opt.output_dir);  // everything checked before a folder is made
  // Under MPI only rank 0 writes the folder; another rank (maybe on another node) writes what
  // its runs read into a folder of its own and sends its results to rank 0 (design_jobs.hpp).
  const bool rank_zero = !opt.farm_over_ranks || farm::join().rank == 0;
  if (!rank_zero) {
    const char* tmp = std::getenv("TMPDIR");
    plan.out = fs::path(tmp && *tmp ? tmp : "/tmp") /
               fmt::format("silo-design-rank{}-{}", farm::join().rank, static_cast<long>(::getpid()));
  }
  materialise_design(plan, log);
  WallClock clock;
  const JobsSummary jobs = run_design_jobs(plan, opt.parallel, opt.farm_over_ranks, log);
  if (!rank_zero) {
    std::error_code ec;
    fs::remove_all(plan.out, ec);
    return 0;  // this rank's runs are with rank 0
  }
  const DesignLoads loads = read_loads(plan, jobs);
  write_design_outputs(scene, plan, loads, jobs, opt.command);
  log << fmt::format("wrote {}, {} and {} ({:.1f} s)\n", (plan.out / "design.csv").string(),
                     (plan.out / "design.h5").string(), (plan.out / "uncertainty.csv").string(), clock.seconds());
  if (plan.report) write_report(plan, log);
  if (jobs.failed > 0)
    throw RunError(fmt::format("design {}: {} of {} runs failed (their logs: {}; the table marks their cases)",
                               plan.name, jobs.failed, plan.jobs.size(), (plan.out / "logs").string()));
  return 0;
}

}  // namespace silo::cli

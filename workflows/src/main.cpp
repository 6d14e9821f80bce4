// silo: silo wall pressures by DEM, FEM and closed-form theories. One verb per task; every
// verb has --help. Exit status: 0 success, 2 bad input, 1 a run that failed.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "child_run.hpp"
#include "compare.hpp"
#include "design.hpp"
#include "ensemble.hpp"
#include "mpi_farm.hpp"
#include "pipeline.hpp"
#include "runners.hpp"
#include "show.hpp"
#include "silo/core/assert.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/embedded.hpp"
#include "study.hpp"

namespace {

using namespace silo;
using namespace silo::cli;

constexpr int kExitOk = 0, kExitRunFailed = 1, kExitBadInput = 2;

std::string joined_command(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty())
    return Scene::from_text(embedded::default_analytic_scene, "<embedded ex2_analytic.toml>", full_schema(), overrides);
  return Scene::from_file(path, full_schema(), overrides);
}

std::filesystem::path default_output(const Scene& s) {
  return std::filesystem::path("results") / (s.string("scene.name") + ".h5");
}

void print_schema(std::ostream& out, const std::string& only_kind) {
  const Schema& s = full_schema();
  out << "# silo scene schema: every key with its type, default, unit and allowed range.\n"
         "# Units: a key `<key>_unit = \"...\"` sets the unit of one key, `<dimension>_unit` that of every\n"
         "# key of that dimension in its table and subtables (e.g. stiffness_unit = \"kN/m/m\").\n\n";
  out << "kinds:\n";
  for (const auto& k : s.kinds())
    out << fmt::format("  {:<10} tables [{}]: {}\n", k.name, fmt::join(k.tables, ", "), k.help);
  const SceneKindSpec* kind = only_kind.empty() ? nullptr : s.find_kind(only_kind);
  if (!only_kind.empty() && !kind) throw InputError("silo schema --kind: unknown kind '" + only_kind + "'");
  out << "\nkeys:\n";
  for (const auto& k : s.keys()) {
    if (kind) {
      const std::string top = k.key.substr(0, k.key.find('.'));
      if (std::find(kind->tables.begin(), kind->tables.end(), top) == kind->tables.end()) continue;
    }
    const std::string def =
        k.default_value ? format_value(*k.default_value) : (k.optional ? "(optional)" : "(required)");
    const std::string unit(si_unit(k.dimension));
    out << fmt::format("  {:<34} {:<15} default {:<22} {:<8} allowed: {}\n      {}\n", k.key, value_type_name(k.type),
                       def, unit.empty() ? "-" : unit, k.allowed_text(), k.help);
  }
  out << "\nunits accepted:\n";
  for (Dimension d :
       {Dimension::kLength, Dimension::kTime, Dimension::kVelocity, Dimension::kDensity, Dimension::kUnitWeight,
        Dimension::kPressure, Dimension::kStiffness, Dimension::kDamping, Dimension::kMassRate, Dimension::kForce}) {
    std::string list;
    for (const auto& u : accepted_units(d)) list += (list.empty() ? "" : ", ") + u;
    out << fmt::format("  {:<12} {}\n", dimension_name(d), list);
  }
}

}  // namespace

namespace {

// OpenMP threads that wait by spinning steal the cores from the threads they wait for when the
// machine has more runnable work than cores: measured on 2 cores at load 13, the settled packing
// of bench/dem_vs_lammps.sh ran at 434-700 ns per particle-step on 2 threads with spinning and
// at 43 with passive waiting. libgomp reads OMP_WAIT_POLICY when it loads, before main, so
// choose it here and run again once. A policy the user set is left alone.
void wait_passively_on_a_busy_machine(int argc, char** argv) {
  if (argc < 2 || std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  const std::string verb = argv[1];
  if (verb != "run" && verb != "calibrate" && verb != "study" && verb != "pipeline" && verb != "design") return;
  double load = 0.0;
  const double cores = static_cast<double>(std::max(1u, std::thread::hardware_concurrency()));
  if (getloadavg(&load, 1) != 1 || load <= cores) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: carry on with the default policy
}

}  // namespace

namespace {

// What the command line sets: every verb's options, and the verbs themselves (exactly one is
// given: CLI::App::require_subcommand). The scene verbs (run, check, analytic, calibrate)
// share the scene path, the output and the overrides.
struct Invocation {
  RunContext ctx;
  std::string scene_path, output, result_path, kind_filter;
  bool json = false;
  std::uint64_t seed = 0;
  CLI::Option* seed_opt = nullptr;
  CLI::App *run = nullptr, *check = nullptr, *schema = nullptr, *show = nullptr, *analytic = nullptr,
           *calibrate = nullptr, *study = nullptr, *pipeline = nullptr, *compare = nullptr, *design = nullptr;
  StudyOptions sopt;
  std::vector<std::string> sweeps;
  std::string study_dir, study_scene;
  PipelineOptions popt;
  std::string pipeline_path, out_dir;
  DesignOptions dopt;
  std::string design_path, design_dir;
  std::string cmp_fem, cmp_dem, cmp_fem_d, cmp_dem_d, cmp_out = "consistency.h5";
  bool cmp_two_materials = false;
};

constexpr const char* kSetHelp =
    "override a scene key, e.g. --set geometry.width=4.0 (repeatable; validated like the file)";

// run, check, schema, show, analytic and calibrate: the verbs that read one scene or one result.
void declare_scene_verbs(CLI::App& app, Invocation& v) {
  auto& ctx = v.ctx;
  v.run = app.add_subcommand("run", "run a scene (any kind) and write its result file");
  v.run->add_option("scene", v.scene_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  v.run->add_option("-o,--output", v.output, "result file (default results/<scene.name>.h5)");
  v.run->add_option("--seeds", ctx.seeds, "ensemble members (different random packings)")->check(CLI::Range(1, 10000));
  v.run->add_option("--threads", ctx.threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  v.seed_opt = v.run->add_option("--seed", v.seed, "random seed, overriding scene.seed");
  v.run->add_flag("--no-plot", ctx.no_plot, "write no PNG plots (ensemble members, scripts)");
  v.run->add_option("--engine", ctx.engine, "DEM engine of a dem scene: builtin (default) or lammps (Debian's lmp)")
      ->check(CLI::IsMember({"builtin", "lammps"}));
  v.run->add_option("--ranks", ctx.ranks, "MPI ranks of a LAMMPS run (mpirun -np N; with --engine lammps)")
      ->check(CLI::Range(1, 4096));
  v.run->add_option("--set", ctx.overrides, kSetHelp)->take_all();

  v.check = app.add_subcommand("check", "validate a scene and print its effective configuration");
  v.check->add_option("scene", v.scene_path, "scene file (TOML)")->required();
  v.check->add_option("--engine", ctx.engine, "check a dem scene for this DEM engine too: builtin or lammps")
      ->check(CLI::IsMember({"builtin", "lammps"}));
  v.check->add_option("--set", ctx.overrides, kSetHelp)->take_all();

  v.schema = app.add_subcommand("schema", "print every scene key: type, default, unit, allowed range, help");
  v.schema->add_option("--kind", v.kind_filter, "only the tables of one scene kind");

  v.show = app.add_subcommand("show", "summarise a result file");
  v.show->add_option("result", v.result_path, "result file (HDF5)")->required();
  v.show->add_flag("--json", v.json, "print scene, provenance and scalar results as JSON (stable key names)");

  v.analytic =
      app.add_subcommand("analytic",
                         "closed-form silo pressures (Janssen, EN 1991-4, slice method) of a scene, with a plot;\n"
                         "without a scene: the embedded exercise 2 reference");
  v.analytic->add_option("scene", v.scene_path, "scene file of kind analytic (default: embedded exercise 2)");
  v.analytic->add_option("-o,--output", v.output, "result file (default results/<scene.name>.h5)");
  v.analytic->add_option("--set", ctx.overrides, kSetHelp)->take_all();

  v.calibrate = app.add_subcommand(
      "calibrate", "calibrate a macro material from DEM virtual tests (inverse, NLopt) or measure one (forward)");
  v.calibrate->add_option("scene", v.scene_path, "calibration scene (TOML, kind calibration)")
      ->required()
      ->check(CLI::ExistingFile);
  v.calibrate->add_option("-o,--output", v.output, "result file (default results/<scene.name>.h5)");
  v.calibrate->add_option("--seed", v.seed, "first random seed, overriding scene.seed");
  v.calibrate->add_option("--threads", ctx.threads, "virtual tests run at once (default: all cores)")
      ->check(CLI::Range(1, 1024));
  v.calibrate->add_option("--set", ctx.overrides, kSetHelp)->take_all();
}

void declare_study(CLI::App& app, Invocation& v) {
  v.study = app.add_subcommand(
      "study",
      "speed-accuracy study: sweep knobs one at a time, cost against error relative to the most accurate run,\n"
      "table and plot with the Pareto front");
  v.study->add_option("scene", v.study_scene, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  v.study
      ->add_option("--sweep", v.sweeps,
                   "KEY=V1,V2,... from the cheapest to the most accurate (repeatable; default: "
                   "the kind's knobs)")
      ->take_all();
  v.study->add_option("--set", v.sopt.overrides, kSetHelp)->take_all();
  v.study->add_option("--profile", v.sopt.profile, "profile group compared, e.g. /profiles/filled/fem_right");
  v.study->add_option("--repeats", v.sopt.repeats, "runs per point; the cost is the fastest")->check(CLI::Range(1, 20));
  v.study->add_option("-o,--output-dir", v.study_dir, "folder of the table, plot and runs");
  v.study->add_option("--threads", v.sopt.threads, "threads per run")->check(CLI::Range(1, 1024));
  v.sopt.threads = 0;
}

void declare_pipeline(CLI::App& app, Invocation& v) {
  v.pipeline = app.add_subcommand(
      "pipeline",
      "run the chain (virtual lab, calibration, FEM, DEM ensemble) and write the validation report;\n"
      "without a file: the embedded default (data/pipelines/default.toml)");
  v.pipeline->add_option("pipeline", v.pipeline_path, "pipeline file (TOML, kind pipeline)");
  v.pipeline->add_option("--profile", v.popt.profile, "quick or full (default: the file's pipeline.profile)")
      ->check(CLI::IsMember({"quick", "full"}));
  v.pipeline->add_option("-o,--output-dir", v.out_dir, "folder of results, cache, logs and report");
  v.pipeline->add_option("--threads", v.popt.threads, "threads per stage (default: all cores)")
      ->check(CLI::Range(1, 1024));
  v.popt.threads = 0;
}

void declare_design(CLI::App& app, Invocation& v) {
  v.design = app.add_subcommand(
      "design",
      "design study of a family of silos with a calibrated material: FEM filling and discharge beside EN 1991-4\n"
      "and the slice method for every case of the swept geometry, zone maxima, FEM/EN ratios, flow pattern, the\n"
      "calibration's standard errors carried into the loads; design.csv, design.h5, design.html");
  v.design->add_option("scene", v.design_path, "design scene (TOML, kind design)")
      ->required()
      ->check(CLI::ExistingFile);
  v.design->add_option("-o,--output-dir", v.design_dir, "folder of the table, figures, cache and logs");
  v.design->add_option("--set", v.dopt.overrides, kSetHelp)->take_all();
  v.design->add_option("--threads", v.dopt.parallel, "runs at once, each on one thread (default: all cores)")
      ->check(CLI::Range(1, 1024));
  v.dopt.parallel = 0;
}

void declare_compare(CLI::App& app, Invocation& v) {
  v.compare = app.add_subcommand(
      "compare",
      "consistency figures of an FEM filling (and discharge) against a DEM ensemble of silo run --seeds:\n"
      "fraction of 10-90% of the fill inside the DEM 5-95% band, RMS / mean half-width, verdict");
  v.compare->add_option("--fem-fill", v.cmp_fem, "FEM filling result (HDF5)")->required();
  v.compare->add_option("--dem-fill", v.cmp_dem, "DEM filling ensemble result (HDF5, at least 2 members)")->required();
  v.compare->add_option("--fem-discharge", v.cmp_fem_d, "FEM discharge result (with --dem-discharge)");
  v.compare->add_option("--dem-discharge", v.cmp_dem_d, "DEM discharge ensemble result (with --fem-discharge)");
  v.compare->add_option("-o,--output", v.cmp_out, "figures file (HDF5, default consistency.h5)");
  v.compare->add_flag("--two-materials", v.cmp_two_materials,
                      "the FEM's and the DEM's materials differ (a reproduction, not a consistency check)");
}

// check, run, analytic and calibrate: load the scene, check that its kind suits the verb, run it.
int run_scene_verb(Invocation& v) {
  auto& ctx = v.ctx;
  if (*v.check) {
    const Scene scene = load_scene(v.scene_path, ctx.overrides);
    ctx.check_only = true;
    run_scene_of_its_kind(scene, ctx);
    std::cout << fmt::format("{}: valid scene of kind '{}'\n\n", scene.origin(), scene.kind())
              << scene.effective_toml();
    return kExitOk;
  }
  if (*v.calibrate && v.calibrate->count("--seed")) ctx.seed = v.seed;
  if (!*v.run && !*v.analytic && !*v.calibrate) return kExitOk;
  const Scene scene = load_scene(v.scene_path, ctx.overrides);
  if (*v.calibrate && scene.kind() != "calibration")
    throw InputError(fmt::format("{}: silo calibrate needs a scene of kind 'calibration', this one is '{}'",
                                 scene.origin(), scene.kind()));
  if (*v.analytic && scene.kind() != "analytic")
    throw InputError(
        fmt::format("{}: silo analytic needs a scene of kind 'analytic', this one is '{}' "
                    "(use silo run)",
                    scene.origin(), scene.kind()));
  if (*v.run && ctx.engine == "lammps" && scene.kind() != "dem")
    throw InputError(
        fmt::format("{}: --engine lammps runs scenes of kind 'dem', this one is '{}'; allowed: "
                    "--engine builtin",
                    scene.origin(), scene.kind()));
  // LAMMPS starts its own mpirun: inside a rank of an MPI launch that would nest one MPI job in
  // another, which Open MPI does not support.
  if (*v.run && ctx.engine == "lammps" && farm::launch_place())
    throw InputError(
        "--engine lammps under mpirun or srun: silo starts LAMMPS' own mpirun (--ranks N); run silo itself "
        "without a launcher");
  if (*v.run && ctx.ranks > 1 && ctx.engine != "lammps")
    throw InputError("--ranks " + std::to_string(ctx.ranks) +
                     ": the ranks of a LAMMPS run (--engine lammps); the built-in engine uses --threads");
  ctx.output = v.output.empty() ? default_output(scene) : std::filesystem::path(v.output);
  if (*v.run && ctx.seeds > 1) return run_ensemble(v.scene_path, scene, ctx);
  return run_scene_of_its_kind(scene, ctx);
}

std::string verb_name(const Invocation& v) {
  for (const CLI::App* verb :
       {v.run, v.check, v.schema, v.show, v.analytic, v.calibrate, v.study, v.pipeline, v.compare, v.design})
    if (*verb) return verb->get_name();
  return "";
}

// Why a verb does not share its work over MPI ranks, for the log of the ranks it leaves idle.
std::string why_rank_zero_only(const Invocation& v) {
  if (*v.run)
    return "a single run uses the threads of one process, --threads; --seeds M shares M members over the ranks";
  if (*v.calibrate) return "its virtual tests share the threads of rank 0, --threads";
  if (*v.pipeline) return "its stages run as child processes of rank 0";
  return "it is not a set of independent runs";
}

// Under mpirun or srun (farm::launch_place): an ensemble (run --seeds M, M > 1) and a study
// share their runs over the ranks; every other verb runs on rank 0 only, and the other ranks
// say so and end. Returns false on a rank that has nothing to do.
bool take_place_in_launch(Invocation& v) {
  const auto launch = farm::launch_place();
  if (!launch) return true;
  const bool farms = (*v.run && v.ctx.seeds > 1) || *v.study || *v.design;
  v.ctx.farm_over_ranks = farms;
  const std::string of = launch->size ? fmt::format(" of {}", *launch->size) : "";
  if (farms || (launch->size && *launch->size == 1)) return true;
  if (launch->rank != 0) {
    std::cerr << fmt::format("silo: MPI rank {}{}: `silo {}` runs on rank 0 only ({}); nothing to do on this rank\n",
                             launch->rank, of, verb_name(v), why_rank_zero_only(v));
    return false;
  }
  std::cerr << fmt::format("silo: MPI rank 0{}: `silo {}` runs on this rank only ({})\n", of, verb_name(v),
                           why_rank_zero_only(v));
  return true;
}

// The verb that was given, after the options every verb shares (threads, seed) are settled.
int run_verb(Invocation& v) {
  auto& ctx = v.ctx;
  if (!take_place_in_launch(v)) return kExitOk;
  ctx.threads_forced = ctx.threads > 0;
  // A rank of a farm runs on one thread unless told otherwise: the ranks, one a core, are the
  // parallelism, and a rank on every core of its node would oversubscribe it.
  const int all_cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ctx.threads = ctx.threads > 0 ? ctx.threads : (ctx.farm_over_ranks ? 1 : all_cores);
  if (*v.seed_opt) ctx.seed = v.seed;
  if (*v.schema) {
    print_schema(std::cout, v.kind_filter);
    return kExitOk;
  }
  if (*v.show) {
    show_result(v.result_path, v.json, std::cout);
    return kExitOk;
  }
  if (*v.study) {
    v.sopt.scene = v.study_scene;
    for (const auto& sw : v.sweeps) v.sopt.knobs.push_back(parse_knob(sw));
    v.sopt.output_dir = v.study_dir;
    v.sopt.farm_over_ranks = ctx.farm_over_ranks;
    if (v.sopt.threads <= 0) v.sopt.threads = ctx.threads;
    return run_study(v.sopt, std::cerr);
  }
  if (*v.design) {
    v.dopt.scene = v.design_path;
    v.dopt.output_dir = v.design_dir;
    v.dopt.farm_over_ranks = ctx.farm_over_ranks;
    v.dopt.command = ctx.command;
    if (v.dopt.parallel <= 0) v.dopt.parallel = ctx.threads;
    return run_design(v.dopt, std::cerr);
  }
  if (*v.compare) {
    const CompareOptions copt{v.cmp_fem, v.cmp_dem, v.cmp_fem_d, v.cmp_dem_d, v.cmp_out, !v.cmp_two_materials};
    return run_compare(copt, std::cerr);
  }
  if (*v.pipeline) {
    v.popt.output_dir = v.out_dir;
    v.popt.command = ctx.command;
    if (v.popt.threads <= 0) v.popt.threads = ctx.threads;
    return run_pipeline(v.pipeline_path, v.popt, std::cerr);
  }
  return run_scene_verb(v);
}

}  // namespace

int main(int argc, char** argv) {
  wait_passively_on_a_busy_machine(argc, argv);
  CLI::App app{
      "silo: wall pressures of stored granular solids by DEM, plane-strain FEM and silo theories.\n"
      "Exit status: 0 success, 2 bad input, 1 a run that failed."};
  app.require_subcommand(1);
  app.set_version_flag("--version", silo_version() + " (" + silo_git_commit() + ")");

  Invocation v;
  v.ctx.log = &std::cerr;
  v.ctx.command = joined_command(argc, argv);
  v.ctx.threads = 0;  // 0: all cores
  declare_scene_verbs(app, v);
  declare_study(app, v);
  declare_pipeline(app, v);
  declare_compare(app, v);
  declare_design(app, v);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  // Every way out of a verb passes farm::leave, which ends MPI in a process that joined it (and
  // ends all ranks after a failure that would leave the others waiting for this one).
  try {
    return farm::leave(run_verb(v), false);
  } catch (const Interrupted& e) {
    // Its children stopped and the stack unwound (temporary files removed): end by the signal
    // itself, so that whoever sent it sees it (the shell's 128 + n, a parent's WIFSIGNALED).
    std::cerr << "silo: " << e.what() << "\n" << std::flush;
    farm::leave(128 + e.signal(), true);
    std::signal(e.signal(), SIG_DFL);
    std::raise(e.signal());
    return 128 + e.signal();
  } catch (const InputError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return farm::leave(kExitBadInput, true);
  } catch (const RunError& e) {
    std::cerr << "silo: run failed: " << e.what() << "\n";
    return farm::leave(kExitRunFailed, true);
  } catch (const InvariantError& e) {
    std::cerr << "silo: internal error (a bug in silo, not in the input): " << e.what() << "\n";
    return farm::leave(kExitRunFailed, true);
  } catch (const std::exception& e) {
    std::cerr << "silo: run failed (internal error): " << e.what() << "\n";
    return farm::leave(kExitRunFailed, true);
  }
}

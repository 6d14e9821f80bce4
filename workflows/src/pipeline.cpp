#include "pipeline.hpp"

#include "child_run.hpp"
#include "ensemble.hpp"
#include "pipeline_links.hpp"
#include "profile_accuracy.hpp"
#include "stage_cache.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "silo/calibration/calibration_run.hpp"
#include "silo/core/error.hpp"
#include "silo/core/provenance.hpp"
#include "silo/core/scene.hpp"
#include "silo/core/text_file.hpp"
#include "silo/embedded.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

struct StageSpec {
  const char* name;
  const char* help;
  std::vector<std::string> depends_on;
};

// Execution order. A stage's cache key includes the keys of the stages it depends on; with
// pipeline.validation = "same_material" the DEM silo runs the calibration's discs and the
// analytic and FEM stages the DEM fill's solid (pipeline_links.hpp), so those links are
// dependencies too (dropped in "reproduction", where each stage runs its scene as written).
const std::vector<StageSpec>& stage_specs() {
  static const std::vector<StageSpec> specs = {
      {"calibration", "DEM virtual lab and calibration of the macro material", {}},
      {"dem_fill", "full-scale DEM filling (ensemble)", {"calibration"}},
      {"dem_discharge", "full-scale DEM discharge (ensemble)", {"calibration", "dem_fill"}},
      {"analytic", "closed-form reference: Janssen, EN 1991-4, slice method", {"calibration", "dem_fill"}},
      {"fem_fill", "FEM filling with the (calibrated) material", {"calibration", "dem_fill"}},
      {"fem_discharge", "FEM discharge (flow initiation)", {"calibration", "dem_fill", "fem_fill"}},
  };
  return specs;
}

}  // namespace

const std::vector<std::string>& pipeline_stage_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& s : stage_specs()) n.emplace_back(s.name);
    return n;
  }();
  return names;
}

namespace {

// The keys of one profile's stages: scene, overrides and members of each, and the FEM filling's
// variants.
std::vector<KeySpec> profile_keys(const std::string& profile) {
  const std::vector<std::string> none;
  std::vector<KeySpec> rows;
  for (const auto& st : stage_specs()) {
    const std::string k = fmt::format("pipeline.{}.{}", profile, st.name);
    rows.push_back(string_key(k, std::string(""),
                              fmt::format("{} profile: scene file of the {} stage ({}), relative to this file; "
                                          "empty: stage not run",
                                          profile, st.name, st.help)));
    rows.push_back(string_list_key(k + "_set", none, {},
                                   fmt::format("{} profile: KEY=VALUE overrides of the {} stage's scene (as `silo "
                                               "run --set`), e.g. a finer mesh or fewer particles",
                                               profile, st.name)));
    rows.push_back(integer_key(k + "_seeds", 1, "[1, 1000]",
                               fmt::format("{} profile: ensemble members of the {} stage", profile, st.name)));
  }
  rows.push_back(string_key(
      fmt::format("pipeline.{}.accuracy", profile), std::string(""),
      fmt::format("{} profile: file of this profile's answers measured against the full profile's "
                  "(bench/profile_trade.sh writes it), relative to this file; the report quotes it; empty: none",
                  profile)));
  rows.push_back(string_list_key(
      fmt::format("pipeline.{}.fem_fill_variants", profile), none, {},
      fmt::format("{} profile: variants of the FEM filling, each \"NAME: KEY=VALUE; KEY=VALUE\" (e.g. "
                  "\"smooth_base: fem.base.condition=smooth\"): the fem_fill scene with its overrides and these, run "
                  "as stage fem_fill_NAME and drawn beside it",
                  profile)));
  return rows;
}

}  // namespace

void add_pipeline_schema(Schema& s) {
  const std::vector<std::string> none;
  s.declare({
      string_key("pipeline.profile", std::string("quick"), {"quick", "full"},
                 "which profile runs: quick (smaller specimens, coarser meshes, fewer seeds) or full"),
      string_key("pipeline.output_dir", std::string(""),
                 "folder of the results, cache, logs and report; empty: results/<scene.name>"),
      boolean_key("pipeline.report", true, "write report.html and summary.md after the stages"),
      string_key("pipeline.validation", std::string("same_material"), {"same_material", "reproduction"},
                 "same_material: one material end to end (the DEM silo runs the discs the calibration found, the "
                 "calibration's fill test copies the DEM silo's filling, the analytic and FEM stages get the DEM "
                 "fill's solid: bulk density, surface height, repose) and the report's FEM-DEM figures are a "
                 "consistency check; reproduction: every stage runs its scene as written (e.g. the benchmark's "
                 "own pairing of two materials) and the figures compare, they do not check"),
      string_list_key("pipeline.parts", none, {},
                      "pipeline files (relative to this one) run one after the other with this profile, each into "
                      "<output>/<its scene.name>/, instead of stages of this file's own; report.html then joins "
                      "their verdicts (the benchmark: data/pipelines/benchmark.toml)"),
      string_list_key("pipeline.scale_pair", none, {},
                      "two part names (scene.name of two pipeline.parts) whose silos are geometrically similar, "
                      "e.g. exercises 1A and 1B: the report draws their filled wall pressures in dimensionless "
                      "form, p/(gamma W) against z/W"),
  });
  for (const char* profile : {"quick", "full"}) s.declare(profile_keys(profile));
  s.add_kind({"pipeline", {"scene", "pipeline"}, "the end-to-end chain of stages and the report (silo pipeline)"});
}

std::string content_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 (Fowler, Noll, Vo)
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

namespace {

// Scene text of a stage: a file relative to the pipeline file, or for the embedded pipeline
// the embedded copy of data/<path>.
std::string stage_scene_text(const std::string& ref, const fs::path& pipeline_file, bool embedded,
                             std::string* origin) {
  if (!embedded) {
    const fs::path p = pipeline_file.parent_path() / ref;
    const auto text = read_text_file(p);
    if (!text)
      throw InputError(
          fmt::format("{}: stage scene '{}' not found (looked for {})", pipeline_file.string(), ref, p.string()));
    *origin = p.string();
    return *text;
  }
  const std::string rel = (fs::path("pipelines") / ref).lexically_normal().string();
  for (const auto& [path, text] : embedded::data_files) {
    if (path == rel) {
      *origin = "<embedded data/" + rel + ">";
      return std::string(text);
    }
  }
  throw InputError(fmt::format("embedded default pipeline: scene '{}' (data/{}) is not embedded", ref, rel));
}

struct Stage {
  std::string name;
  fs::path scene_file;  // copy in output_dir/scenes
  std::vector<std::string> overrides;
  int seeds = 1;
  int threads = 0;  // 0: the pipeline's --threads
  std::string key;
  fs::path cached;  // output_dir/cache/<name>-<key>.h5
  fs::path result;  // output_dir/<name>.h5
  // What the key is made of, finalised just before the stage runs: its own inputs, the keys of
  // the stages it depends on and, for a DEM stage running the calibration's discs, the discs
  // file itself (so that a calibration change that leaves the discs alone keeps the DEM).
  std::string key_text;
  std::vector<std::string> key_deps;
  bool keyed_by_discs = false;
  bool resumes_fill = false;
};

// The stage's key and cache path from its inputs, its dependencies' keys and the discs.
void finalise_key(Stage& st, const std::map<std::string, std::string>& keys, const fs::path& discs,
                  const fs::path& out) {
  std::string text = st.key_text;
  for (const auto& dep : st.key_deps)
    if (const auto it = keys.find(dep); it != keys.end()) text += dep + "=" + it->second + "\n";
  if (st.keyed_by_discs) {
    if (!fs::exists(discs)) throw RunError("pipeline: the calibration wrote no discs file " + discs.string());
    text += "discs=" + discs_key_text(discs) + "\n";
  }
  st.key = content_hash(text);
  st.cached = out / "cache" / fmt::format("{}-{}.h5", st.name, st.key);
}

std::map<std::string, double> read_timings(const fs::path& f) {
  std::map<std::string, double> t;
  std::ifstream in(f);
  std::string name;
  double sec = 0.0;
  while (in >> name >> sec) t[name] = sec;
  return t;
}

void write_timings(const fs::path& f, const std::map<std::string, double>& t) {
  const fs::path tmp = f.string() + ".partial";
  {
    std::ofstream out(tmp);
    for (const auto& [k, v] : t) out << k << " " << v << "\n";
  }
  fs::rename(tmp, f);
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.size() > 60) {
    last.resize(57);
    last += "...";
  }
  return last;
}

std::string bar(double fraction, int width = 24) {
  const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
  std::string out(static_cast<std::size_t>(width) + 2, '.');
  out.front() = '[';
  out.back() = ']';
  for (int i = 0; i < filled; ++i) out[static_cast<std::size_t>(i) + 1] = '#';
  return out;
}

// Runs `silo run` for a stage, showing a progress bar with an estimate from the last run.
void run_stage(const Stage& st, std::size_t index, std::size_t count, int threads, double previous_s,
               const fs::path& log_file, std::ostream& log) {
  std::vector<std::string> args = {"run",       st.scene_file.string(),
                                   "-o",        st.cached.string(),
                                   "--threads", std::to_string(st.threads > 0 ? st.threads : threads),
                                   "--seeds",   std::to_string(st.seeds),
                                   "--no-plot"};
  for (const auto& o : st.overrides) args.insert(args.end(), {"--set", o});
  // The stage leads a process group of its own (an ensemble's members join it), so that a
  // stopped pipeline stops all of it (child_run.hpp).
  const pid_t pid = spawn_silo(args, log_file, "pipeline stage " + st.name, true);
  const bool tty = isatty(STDERR_FILENO) && &log == &std::cerr;
  WallClock clock;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (const int sig = stop_signal()) {
      log << fmt::format("\n[{}/{}] {:<14} stopping (signal {}): the stage and its runs\n", index + 1, count, st.name,
                         sig);
      stop_children({pid}, sig, true);
      throw Interrupted(sig, "pipeline stage " + st.name);
    }
    if (tty) {
      const double t = clock.seconds();
      const std::string eta =
          previous_s > 0 ? fmt::format("~{:.0f} s left", std::max(0.0, previous_s - t)) : "no estimate yet";
      log << fmt::format("\r[{}/{}] {:<14} {} {:6.0f} s, {}  {}\x1b[K", index + 1, count, st.name,
                         bar(previous_s > 0 ? t / previous_s : 0.0), t, eta, last_line(log_file))
          << std::flush;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  if (tty) log << "\r\x1b[K";
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  log << fmt::format("[{}/{}] {:<14} {} in {:.1f} s (log: {})\n", index + 1, count, st.name, ok ? "done" : "FAILED",
                     clock.seconds(), log_file.string());
  if (!ok) {
    const std::string text = log_tail(log_file);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    // A run that fails may still write its result (an FEM that did not converge keeps what it
    // reached, converged = 0): out of the cache, or a rerun would take it for the stage's result.
    std::error_code ec;
    fs::path xmf = st.cached;
    fs::remove(xmf.replace_extension(".xmf"), ec);
    if (fs::remove(st.cached, ec))
      log << fmt::format("{}: the failed run's result is not kept in the cache (its log: {})\n", st.name,
                         log_file.string());
    const std::string msg = fmt::format("stage '{}' failed (scene {}):\n{}", st.name, st.scene_file.string(), text);
    if (code == 2) throw InputError(msg);
    throw RunError(msg);
  }
}

// The first key that shapes a DEM filled state and differs between two scenes ("" if none):
// everything but the scene's name and description, the discharge, the probes (computed after the
// checkpoint of the settled state) and the outputs.
std::string filled_state_difference(const std::map<std::string, SceneEntry>& fill,
                                    const std::map<std::string, SceneEntry>& discharge) {
  const auto ignored = [](const std::string& k) {
    for (const char* prefix : {"dem.discharge.", "dem.probes.", "dem.output.", "dem.fill.checkpoint_file"})
      if (k.rfind(prefix, 0) == 0) return true;
    return k == "scene.name" || k == "scene.description";
  };
  if (const auto it = fill.find("dem.output.checkpoint"); it != fill.end() && it->second.value == Value(false))
    return "dem.output.checkpoint (dem_fill keeps no checkpoint)";
  for (const auto* side : {&fill, &discharge}) {
    const auto& other = side == &fill ? discharge : fill;
    for (const auto& [key, entry] : *side) {
      if (ignored(key)) continue;
      const auto it = other.find(key);
      if (it == other.end() || !(it->second.value == entry.value)) return key;
    }
  }
  return "";
}

void publish(const fs::path& cached, const fs::path& result) {
  // Hard link the cached file under the stage's name (rename makes the switch atomic).
  const fs::path tmp = result.parent_path() / ("." + result.filename().string() + ".partial");
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_hard_link(cached, tmp, ec);
  if (ec) fs::copy_file(cached, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, result);
}

}  // namespace

namespace {

// A stage's scene, parsed and validated (every check the run makes) before any stage runs, so
// that a typo in the last stage's scene does not surface after an hour of computing.
struct ParsedStage {
  const StageSpec* spec = nullptr;
  std::string name;  // spec->name, or fem_fill_<variant> for a variant of the FEM filling
  std::string text, origin;
  std::vector<std::string> overrides;
  std::optional<Scene> scene;
};

Scene parse_and_check(const ParsedStage& p) {
  Scene scene = Scene::from_text(p.text, p.origin, full_schema(), p.overrides);
  RunContext check;
  check.check_only = true;
  std::ostringstream sink;
  check.log = &sink;
  if (scene.kind() == "analytic")
    run_analytic_scene(scene, check);
  else if (scene.kind() == "dem")
    run_dem_scene(scene, check);
  else if (scene.kind() == "fem")
    run_fem_scene(scene, check);
  else if (scene.kind() == "calibration")
    run_calibration_scene(scene, check);
  else
    throw InputError(
        fmt::format("{}: stage {} needs a scene of an engine kind, not '{}'", p.origin, p.name, scene.kind()));
  return scene;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

ParsedStage* find_stage(std::vector<ParsedStage>& stages, const std::string& name) {
  for (auto& p : stages)
    if (name == p.name) return &p;
  return nullptr;
}

// The FEM filling's variants, each "NAME: KEY=VALUE; KEY=VALUE ...": the fem_fill scene with
// its overrides and the variant's, run as stage fem_fill_NAME (exercise 1 asks for the rough and
// the smooth base, and for gravity against layers, on one solid).
std::vector<ParsedStage> fem_fill_variants(const Scene& pipe, const std::string& profile, const fs::path& file,
                                           const ParsedStage& fill) {
  const std::string key = fmt::format("pipeline.{}.fem_fill_variants", profile);
  std::vector<ParsedStage> out;
  for (const std::string& entry : pipe.string_list(key)) {
    const auto colon = entry.find(':');
    const std::string name = colon == std::string::npos ? "" : trim(entry.substr(0, colon));
    const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!name_ok)
      throw InputError(
          fmt::format("{}: {}: '{}': each variant is \"NAME: KEY=VALUE; KEY=VALUE\" with NAME of a-z, 0-9 and _",
                      file.string(), key, entry));
    ParsedStage p = fill;
    p.name = "fem_fill_" + name;
    if (std::any_of(out.begin(), out.end(), [&](const ParsedStage& q) { return q.name == p.name; }))
      throw InputError(fmt::format("{}: {}: variant '{}' is named twice", file.string(), key, name));
    std::stringstream rest(entry.substr(colon + 1));
    const std::size_t inherited = p.overrides.size();
    for (std::string item; std::getline(rest, item, ';');)
      if (!trim(item).empty()) p.overrides.push_back(trim(item));
    if (p.overrides.size() == inherited)
      throw InputError(
          fmt::format("{}: {}: variant '{}' sets no KEY=VALUE; it would run fem_fill again", file.string(), key, name));
    p.origin = fill.origin + " (variant " + name + " of " + key + ")";
    p.scene = parse_and_check(p);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<ParsedStage> parse_stages(const Scene& pipe, const std::string& profile, const fs::path& file,
                                      bool embedded) {
  std::vector<ParsedStage> out;
  for (const auto& spec : stage_specs()) {
    const std::string ref = pipe.string(fmt::format("pipeline.{}.{}", profile, spec.name));
    if (ref.empty()) continue;
    ParsedStage p;
    p.spec = &spec;
    p.name = spec.name;
    p.text = stage_scene_text(ref, file, embedded, &p.origin);
    p.overrides = pipe.string_list(fmt::format("pipeline.{}.{}_set", profile, spec.name));
    p.scene = parse_and_check(p);
    out.push_back(std::move(p));
    if (out.back().name == "fem_fill") {
      const auto variants = fem_fill_variants(pipe, profile, file, out.back());
      out.insert(out.end(), variants.begin(), variants.end());
    }
  }
  if (!find_stage(out, "fem_fill") && !pipe.string_list(fmt::format("pipeline.{}.fem_fill_variants", profile)).empty())
    throw InputError(
        fmt::format("{}: pipeline.{}.fem_fill_variants needs a fem_fill stage to vary (pipeline.{}.fem_fill)",
                    file.string(), profile, profile));
  return out;
}

// Links decided from the scenes alone: the calibration's fill test copies the DEM silo's
// filling (its inputs, not its results: the calibration must not see the silo it is checked
// against).
void link_scenes(std::vector<ParsedStage>& stages, std::ostream& log) {
  ParsedStage* cal = find_stage(stages, "calibration");
  const ParsedStage* fill = find_stage(stages, "dem_fill");
  if (!cal || !fill || !cal->scene->boolean("calibration.fill_test")) return;
  const auto extra = fill_test_overrides(*fill->scene);
  cal->overrides.insert(cal->overrides.end(), extra.begin(), extra.end());
  cal->scene = parse_and_check(*cal);
  std::string joined;
  for (const auto& e : extra) joined += (joined.empty() ? "" : ", ") + e;
  log << "calibration: the fill test copies dem_fill's filling (" << joined << ")\n";
}

bool hands_discs_over(const std::vector<ParsedStage>& stages, bool same_material) {
  for (const auto& p : stages)
    if (p.name == "calibration") return same_material && p.scene->string("calibration.model") == "dem_virtual_lab";
  return false;
}

// The runtime link: the analytic and FEM stages get the solid the DEM filling made.
void link_dem_solid(Stage& st, const fs::path& dem_fill_result, const fs::path& calibrated_material,
                    const fs::path& dir, const std::string& dem_key, std::ostream& log) {
  const DemSolid solid = read_dem_solid(dem_fill_result);
  const fs::path material = dir / fmt::format("dem-solid-{}.material.toml", dem_key);
  const auto extra = write_dem_solid_material(calibrated_material, solid, material, st.name == "analytic");
  // Replace the calibrated material override (the DEM-solid material carries it).
  std::erase_if(st.overrides, [](const std::string& o) {
    return o.rfind("fem.material_file=", 0) == 0 || o.rfind("analytic.material_file=", 0) == 0;
  });
  st.overrides.insert(st.overrides.end(), extra.begin(), extra.end());
  log << fmt::format(
      "{}: the DEM fill's solid: surface {:.4g} m, unit weight {:.6g} N/m^3, repose {:.3g} deg "
      "({} member(s))\n",
      st.name, solid.surface_height, solid.unit_weight, solid.repose_deg, solid.members);
}

}  // namespace

namespace {

// The pipeline file (or the embedded default) as a validated scene of kind pipeline.
Scene read_pipeline_scene(const fs::path& file, std::string* origin) {
  std::string text;
  if (file.empty()) {
    text = stage_scene_text("default.toml", "", true, origin);
  } else {
    const auto read = read_text_file(file);
    if (!read) throw InputError("cannot read pipeline file '" + file.string() + "'");
    text = *read;
    *origin = file.string();
  }
  Scene pipe = Scene::from_text(text, *origin, full_schema());
  if (pipe.kind() != "pipeline")
    throw InputError(
        fmt::format("{}: silo pipeline needs a scene of kind 'pipeline', this one is '{}'", *origin, pipe.kind()));
  return pipe;
}

// The output folder, absolute: the stages' scenes live in out/scenes, and a path handed to them
// relative to the working folder would be read relative to theirs.
fs::path output_folder(const Scene& pipe, const PipelineOptions& opt) {
  fs::path out = opt.output_dir;
  if (out.empty()) out = pipe.string("pipeline.output_dir");
  if (out.empty()) out = fs::path("results") / pipe.string("scene.name");
  out = fs::absolute(out).lexically_normal();
  for (const char* sub : {"scenes", "cache", "logs"}) fs::create_directories(out / sub);
  return out;
}

// The input files a stage scene names (KeySpec::input_file), relative to itself. The stage runs a
// copy of its scene in out/scenes, so it is handed each such file by its absolute path, and the
// file's content joins the stage's key (an edited material file runs the stage again; its name
// alone would not).
void pin_input_files(const Scene& scene, std::vector<std::string>& overrides, std::string& key_text) {
  for (const auto& [key, entry] : scene.entries()) {
    const KeySpec* spec = full_schema().find(key);
    if (!spec || !spec->input_file || scene.string(key).empty()) continue;
    const fs::path file = fs::absolute(scene.file_path(key)).lexically_normal();
    const auto text = read_text_file(file);
    if (!text) throw scene.error(key, "a readable file (" + file.string() + " cannot be read)");
    overrides.push_back(key + "=" + file.string());
    key_text += fmt::format("{}_content={}\n", key, content_hash(*text));
  }
}

// Turns the parsed stages, in order, into stages with their key parts, overrides and files: what
// each stage takes from the ones before it (the calibrated material and discs, the DEM fill's
// checkpoints) is decided here, before anything runs.
class StagePlanner {
 public:
  StagePlanner(const Scene& pipe, std::string profile, const PipelineOptions& opt, fs::path out, bool same_material,
               bool discs, std::ostream& log)
      : pipe_(pipe),
        profile_(std::move(profile)),
        opt_(opt),
        out_(std::move(out)),
        same_material_(same_material),
        discs_(discs),
        log_(log) {}

  Stage plan(const ParsedStage& ps) {
    const StageSpec& spec = *ps.spec;
    const Scene& scene = *ps.scene;
    Stage st;
    st.name = ps.name;
    st.overrides = ps.overrides;
    st.seeds = static_cast<int>(pipe_.integer(fmt::format("pipeline.{}.{}_seeds", profile_, spec.name)));
    // What determines the result (stage_cache.hpp): not the silo version or commit.
    st.key_text = scene_key_text(scene) + fmt::format("seeds={}\n", st.seeds) + model_versions_key(scene.kind());
    // The DEM discharge resumes the settled packings of the DEM filling instead of filling again,
    // when nothing that shapes the filled state differs (the discharge then equals a refill).
    const std::string fill_differs =
        st.name == "dem_discharge" && has_fill_ ? filled_state_difference(fill_entries_, scene.entries()) : "";
    st.resumes_fill = st.name == "dem_discharge" && has_fill_ && fill_differs.empty() && st.seeds <= fill_seeds_;
    if (scene.kind() == "dem") st.key_text += dem_threads(st);
    pin_input_files(scene, st.overrides, st.key_text);
    const bool is_dem = st.name.rfind("dem_", 0) == 0;
    for (const auto& dep : spec.depends_on) {
      if (dep == "calibration" && is_dem) continue;                   // the discs themselves, below
      if (dep == "dem_fill" && !is_dem && !same_material_) continue;  // the FEM runs its own solid
      st.key_deps.push_back(dep);
    }
    st.keyed_by_discs = is_dem && discs_;
    st.scene_file = out_ / "scenes" / (st.name + ".toml");
    // Atomically: a second pipeline into the same folder rewrites the file while the first one's
    // stage may be reading it (the same text, but a truncated file in between).
    write_text_file_atomically(st.scene_file, ps.text, "pipeline stage scene");
    st.result = out_ / (st.name + ".h5");
    link_calibration(st, is_dem);
    if (st.name == "dem_fill") {
      fill_entries_ = scene.entries();
      fill_seeds_ = st.seeds;
      has_fill_ = true;
    }
    if (st.name == "dem_discharge" && has_fill_) {
      if (st.resumes_fill)
        log_ << "dem_discharge: resumes the settled packings of dem_fill\n";
      else
        log_ << fmt::format("dem_discharge: fills again ({})\n",
                            fill_differs.empty() ? fmt::format("{} seeds, dem_fill has {}", st.seeds, fill_seeds_)
                                                 : "its filling differs from dem_fill's in " + fill_differs);
    }
    return st;
  }

  const fs::path& calibrated_material() const { return calibrated_material_; }
  const fs::path& calibrated_discs() const { return calibrated_discs_; }
  std::map<std::string, std::string>& keys() { return keys_; }

 private:
  // A DEM run's numbers depend on its engine threads (the order of the force sums), so they
  // belong to its key; an ensemble gives each member threads / members of them (ensemble.cpp).
  std::string dem_threads(Stage& st) const {
    const int total_threads = std::max(1, opt_.threads);
    int each = ensemble_threads_per_member(st.seeds, total_threads);
    if (st.resumes_fill) {
      // Resuming a checkpoint needs the thread count that wrote it: with d <= f members and
      // e threads each for the filling, e * min(d, threads / e) threads give each of the d
      // members e threads again.
      const int fe = ensemble_threads_per_member(fill_seeds_, total_threads);
      st.threads = fe * std::min(st.seeds, std::max(1, total_threads / fe));
      each = fe;
    }
    return fmt::format("threads_each={}\n", each);
  }

  // The chain: the calibration writes its macro material (and, for a DEM lab, its discs) under
  // a name of its own key; the other stages read them unchanged. Added after validation, since
  // the files exist only once it has run.
  void link_calibration(Stage& st, bool is_dem) {
    if (st.name == "calibration") {
      finalise_key(st, keys_, {}, out_);
      calibrated_material_ = fs::absolute(out_ / "cache" / fmt::format("calibration-{}.material.toml", st.key));
      calibrated_discs_ = calibration::discs_file_beside(calibrated_material_);
      st.overrides.push_back("calibration.material_output=" + calibrated_material_.filename().string());
    }
    if (st.name.rfind("fem_", 0) == 0 && !calibrated_material_.empty())
      st.overrides.push_back("fem.material_file=" + calibrated_material_.string());
    if (st.name == "analytic" && !calibrated_material_.empty())
      st.overrides.push_back("analytic.material_file=" + calibrated_material_.string());
    if (is_dem && discs_) st.overrides.push_back("dem.discs_file=" + calibrated_discs_.string());
  }

  const Scene& pipe_;
  std::string profile_;
  const PipelineOptions& opt_;
  fs::path out_;
  bool same_material_, discs_;
  std::ostream& log_;
  std::map<std::string, std::string> keys_;
  fs::path calibrated_material_, calibrated_discs_;
  std::map<std::string, SceneEntry> fill_entries_;
  bool has_fill_ = false;
  int fill_seeds_ = 0;
};

// Runs the stages in order, each from the cache when its result is there (one writer per stage:
// a second pipeline on the same folder waits for the first's result). Returns the reused ones.
// The caller holds the StopSignals that a running stage's processes get forwarded.
std::vector<std::string> run_stages(std::vector<Stage>& stages, StagePlanner& plan, const PipelineOptions& opt,
                                    const fs::path& out, bool same_material, std::ostream& log) {
  const fs::path timings_file = out / "cache" / "timings.txt";
  auto timings = read_timings(timings_file);
  const Stage* dem_fill_stage = nullptr;
  std::vector<std::string> reused;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    Stage& st = stages[i];
    if (const int sig = stop_signal()) throw Interrupted(sig, "pipeline");
    if (st.key.empty()) finalise_key(st, plan.keys(), plan.calibrated_discs(), out);
    plan.keys()[st.name] = st.key;
    if (st.resumes_fill && dem_fill_stage) {
      const std::string fill = fs::absolute(dem_fill_stage->cached).string();
      st.overrides.push_back("dem.fill.source=checkpoint");
      st.overrides.push_back("dem.fill.checkpoint_file=" +
                             (dem_fill_stage->seeds == 1 ? fill + ".checkpoint" : fill + ".seed-{seed}.checkpoint"));
    }
    const StageLock lock(out / "cache" / (st.cached.stem().string() + ".lock"), st.name, log);
    if (fs::exists(st.cached)) {
      log << fmt::format("[{}/{}] {:<14} cached ({}, computed by {})\n", i + 1, stages.size(), st.name,
                         st.cached.filename().string(), computed_by(st.cached));
      reused.push_back(st.name);
    } else {
      if (same_material && dem_fill_stage && (st.name == "analytic" || st.name.rfind("fem_", 0) == 0))
        link_dem_solid(st, dem_fill_stage->cached, plan.calibrated_material(), out / "cache", dem_fill_stage->key, log);
      WallClock c;
      run_stage(st, i, stages.size(), opt.threads, timings.count(st.name) ? timings[st.name] : 0.0,
                out / "logs" / (st.name + ".log"), log);
      timings[st.name] = c.seconds();
      write_timings(timings_file, timings);
    }
    publish(st.cached, st.result);
    if (st.name == "dem_fill") dem_fill_stage = &st;
  }
  return reused;
}

// consistency.h5 from the stages' results (pipeline_links.hpp); returns the headline verdict.
std::string pipeline_consistency(const std::vector<Stage>& stages, std::vector<ParsedStage>& parsed,
                                 const fs::path& file, bool same_material, std::ostream& log) {
  ConsistencyInputs ci;
  ci.same_material = same_material;
  for (const auto& st : stages) {
    if (st.name == "fem_fill") ci.fem_fill = st.result;
    if (st.name == "fem_discharge") ci.fem_discharge = st.result;
    if (st.name == "dem_fill") ci.dem_fill = st.result;
    if (st.name == "dem_discharge") ci.dem_discharge = st.result;
  }
  if (const ParsedStage* f = find_stage(parsed, "dem_fill"); f && f->scene->string("geometry.bottom") == "hopper")
    ci.wall_foot = f->scene->number("geometry.hopper_height");
  const std::string verdict = write_consistency(ci, file, log);
  // Two materials make a reproduction: its figures are compared, not judged, as the report says.
  if (!verdict.empty() && same_material)
    log << fmt::format("pipeline verdict (one material): FEM against the DEM silo after filling: {}\n", verdict);
  else if (!verdict.empty())
    log << "pipeline: reproduction (two materials): the FEM compared with the DEM silo, not checked (figures in "
        << file.filename().string() << ")\n";
  return verdict;
}

// report.html and summary.md by the embedded report script (workflows/plots/report.py).
void write_report(const std::vector<Stage>& stages, const std::vector<std::string>& reused, const fs::path& out,
                  const std::string& profile, double total_seconds, const std::string& verdict,
                  const fs::path& consistency_file, bool same_material, const std::optional<std::string>& accuracy,
                  std::ostream& log) {
  const fs::path script = out / "cache" / "report.py";
  write_text_file_atomically(script, std::string(embedded::report_py), "pipeline report script");
  const fs::path accuracy_file = out / "cache" / "profile_accuracy.toml";
  if (accuracy) write_text_file_atomically(accuracy_file, *accuracy, "profile accuracy");
  std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' --out '{}' --profile {} --total-seconds {:.1f}", SILO_PYTHON,
                                script.string(), out.string(), profile, total_seconds);
  if (!verdict.empty()) cmd += fmt::format(" --consistency '{}'", consistency_file.string());
  cmd += fmt::format(" --validation {}", same_material ? "same_material" : "reproduction");
  cmd += fmt::format(" --silo 'silo {}, commit {}'", silo_version(), silo_git_commit());
  if (accuracy) cmd += fmt::format(" --accuracy '{}'", accuracy_file.string());
  for (const auto& name : reused) cmd += " --reused " + name;
  for (const auto& st : stages) cmd += fmt::format(" '{}={}'", st.name, st.result.string());
  const fs::path report_log = out / "logs" / "report.log";
  cmd += " > '" + report_log.string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    throw RunError("pipeline: the report failed:\n" + read_text_file(report_log).value_or(""));
  }
  log << "wrote " << (out / "report.html").string() << " and " << (out / "summary.md").string() << "\n";
}

}  // namespace

namespace {

struct Part {
  std::string name;
  fs::path file;
};

// The parts of a pipeline of pipelines, each read and its stages checked before any runs (a typo
// in the last part must not surface after the first has computed for an hour).
std::vector<Part> read_parts(const Scene& pipe, const std::string& origin, const fs::path& file,
                             const std::string& profile) {
  if (file.empty()) throw InputError("the embedded default pipeline has no pipeline.parts");
  std::vector<Part> parts;
  for (const std::string& ref : pipe.string_list("pipeline.parts")) {
    Part part{"", (file.parent_path() / ref).lexically_normal()};
    std::string part_origin;
    if (!fs::exists(part.file))
      throw InputError(
          fmt::format("{}: pipeline.parts: '{}' not found (looked for {})", origin, ref, part.file.string()));
    const Scene sub = read_pipeline_scene(part.file, &part_origin);
    if (!sub.string_list("pipeline.parts").empty())
      throw InputError(fmt::format("{}: pipeline.parts: '{}' has parts of its own; a part runs stages", origin, ref));
    part.name = sub.string("scene.name");
    for (const auto& other : parts)
      if (other.name == part.name)
        throw InputError(
            fmt::format("{}: pipeline.parts: two parts are named '{}' (scene.name); each needs a folder "
                        "of its own",
                        origin, part.name));
    if (parse_stages(sub, profile, part.file, false).empty())
      throw InputError(fmt::format("{}: part '{}' names no stage scene for profile '{}'", origin, ref, profile));
    parts.push_back(part);
  }
  const auto pair = pipe.string_list("pipeline.scale_pair");
  if (!pair.empty() && pair.size() != 2)
    throw InputError(
        fmt::format("{}: pipeline.scale_pair: {} names; allowed: exactly two part names", origin, pair.size()));
  for (const auto& name : pair)
    if (std::none_of(parts.begin(), parts.end(), [&](const Part& p) { return p.name == name; }))
      throw InputError(fmt::format("{}: pipeline.scale_pair: '{}' is not the scene.name of a part", origin, name));
  return parts;
}

// report.html and summary.md of a pipeline of pipelines (workflows/plots/benchmark_report.py).
void write_parts_report(const Scene& pipe, const std::vector<Part>& parts, const std::vector<std::string>& failed,
                        const fs::path& out, const std::string& profile, double total_seconds, std::ostream& log) {
  const fs::path dir = out / "cache";
  for (const auto& [name, text] : {std::pair<const char*, std::string_view>{"report.py", embedded::report_py},
                                   {"benchmark_report.py", embedded::benchmark_report_py}})
    write_text_file_atomically(dir / name, std::string(text), "pipeline report script");
  std::string cmd = fmt::format("MPLBACKEND=Agg '{}' '{}' --out '{}' --profile {} --total-seconds {:.1f}", SILO_PYTHON,
                                (dir / "benchmark_report.py").string(), out.string(), profile, total_seconds);
  cmd += fmt::format(" --silo 'silo {}, commit {}'", silo_version(), silo_git_commit());
  for (const auto& name : pipe.string_list("pipeline.scale_pair")) cmd += " --scale-pair " + name;
  for (const auto& name : failed) cmd += " --failed " + name;
  for (const auto& p : parts) cmd += fmt::format(" '{}={}'", p.name, (out / p.name).string());
  const fs::path report_log = out / "logs" / "report.log";
  cmd += " > '" + report_log.string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) throw RunError("pipeline: the report failed:\n" + log_tail(report_log));
  log << "wrote " << (out / "report.html").string() << " and " << (out / "summary.md").string() << "\n";
}

// Every part's cache is the parent's (a link), so that a stage two parts share (the same
// calibration, say) runs once: a key is the hash of all that determines the result
// (stage_cache.hpp), so sharing is safe.
void share_cache(const fs::path& part_out) {
  fs::create_directories(part_out);
  const fs::path link = part_out / "cache";
  std::error_code ec;
  if (fs::is_symlink(link, ec) || fs::exists(link, ec)) return;
  fs::create_directory_symlink(fs::path("..") / "cache", link);
}

// Runs every part; a part that fails is named, the others still run, and the report says which.
int run_parts(const Scene& pipe, const std::string& origin, const fs::path& file, const std::string& profile,
              const PipelineOptions& opt, std::ostream& log) {
  const std::vector<Part> parts = read_parts(pipe, origin, file, profile);
  const fs::path out = output_folder(pipe, opt);  // only once every part has been read and checked
  log << fmt::format("pipeline {} ({} profile): {} parts into {}\n", pipe.string("scene.name"), profile, parts.size(),
                     out.string());
  WallClock total;
  std::vector<std::string> failed;
  const StopSignals stop;  // a stop between two parts ends the loop; one during a part, its stage
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (const int sig = stop_signal()) throw Interrupted(sig, "pipeline " + pipe.string("scene.name"));
    log << fmt::format("== part {}/{}: {} ({})\n", i + 1, parts.size(), parts[i].name, parts[i].file.string());
    PipelineOptions sub = opt;
    sub.profile = profile;
    sub.output_dir = out / parts[i].name;
    share_cache(sub.output_dir);
    try {
      run_pipeline(parts[i].file, sub, log);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      // A stage killed by the stop signal fails as a stage does; the signal, not the failure,
      // decides that the remaining parts do not run.
      if (const int sig = stop_signal()) throw Interrupted(sig, "pipeline " + pipe.string("scene.name"));
      log << fmt::format("part {} FAILED: {}\n", parts[i].name, e.what());
      failed.push_back(parts[i].name);
    }
  }
  if (pipe.boolean("pipeline.report")) write_parts_report(pipe, parts, failed, out, profile, total.seconds(), log);
  if (!failed.empty()) {
    std::string names;
    for (const auto& n : failed) names += (names.empty() ? "" : ", ") + n;
    throw RunError(fmt::format("pipeline {}: {} of {} parts failed: {} (their logs: {}/<part>/logs)",
                               pipe.string("scene.name"), failed.size(), parts.size(), names, out.string()));
  }
  return 0;
}

}  // namespace

int run_pipeline(const fs::path& file, const PipelineOptions& opt, std::ostream& log) {
  std::string origin;
  const Scene pipe = read_pipeline_scene(file, &origin);
  const std::string profile = opt.profile.empty() ? pipe.string("pipeline.profile") : opt.profile;
  if (profile != "quick" && profile != "full")
    throw InputError(fmt::format("--profile {}: allowed: quick, full", profile));
  const bool same_material = pipe.string("pipeline.validation") == "same_material";
  if (!pipe.string_list("pipeline.parts").empty()) {
    for (const auto& st : stage_specs())
      if (!pipe.string(fmt::format("pipeline.{}.{}", profile, st.name)).empty())
        throw InputError(
            fmt::format("{}: pipeline.parts and pipeline.{}.{} both set: a pipeline runs parts or "
                        "stages, not both",
                        origin, profile, st.name));
    return run_parts(pipe, origin, file, profile, opt, log);
  }

  std::vector<ParsedStage> parsed = parse_stages(pipe, profile, file, file.empty());
  if (parsed.empty())
    throw InputError(
        fmt::format("{}: profile '{}' names no stage scene (pipeline.{}.<stage>)", origin, profile, profile));
  if (same_material) link_scenes(parsed, log);
  const std::optional<std::string> accuracy = read_profile_accuracy(pipe, profile, file, file.empty(), origin);
  // The output folder only once every stage's scene has been read and checked: a refused pipeline
  // leaves nothing behind.
  const fs::path out = output_folder(pipe, opt);
  const bool discs = hands_discs_over(parsed, same_material);
  StagePlanner planner(pipe, profile, opt, out, same_material, discs, log);
  std::vector<Stage> stages;
  for (const auto& ps : parsed) stages.push_back(planner.plan(ps));

  log << fmt::format("pipeline {} ({} profile, {}): {} stages into {}\n", pipe.string("scene.name"), profile,
                     same_material ? "one material end to end" : "reproduction: each stage's scene as written",
                     stages.size(), out.string());
  if (discs) log << "dem stages: run the discs the calibration finds (dem.discs_file)\n";
  WallClock total;
  const StopSignals stop;  // forwarded to a running stage (run_stage)
  const std::vector<std::string> reused = run_stages(stages, planner, opt, out, same_material, log);
  const fs::path consistency_file = out / "consistency.h5";
  const std::string verdict = pipeline_consistency(stages, parsed, consistency_file, same_material, log);
  if (const int sig = stop_signal()) throw Interrupted(sig, "pipeline");
  if (pipe.boolean("pipeline.report"))
    write_report(stages, reused, out, profile, total.seconds(), verdict, consistency_file, same_material, accuracy,
                 log);
  return 0;
}

}  // namespace silo::cli

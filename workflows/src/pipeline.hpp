#pragma once
/// `silo pipeline`: the chain virtual lab -> calibration -> FEM -> DEM ensemble -> report, as
/// stages. Each stage is a scene run by a child `silo run`, cached under the hash of everything
/// that determines its result (effective scene, seeds, threads, model versions: stage_cache.hpp), so a rerun
/// does only what changed and a killed pipeline resumes where it stopped.
#include <filesystem>
#include <string>
#include <vector>

#include "runners.hpp"
#include "silo/core/schema.hpp"

namespace silo::cli {

/// Declares the "pipeline" scene kind and its keys.
void add_pipeline_schema(Schema& schema);

/// The stage names in execution order; a pipeline file sets a scene for each it runs.
const std::vector<std::string>& pipeline_stage_names();

struct PipelineOptions {
  std::string profile;               ///< "quick" or "full"; empty: the file's pipeline.profile
  std::filesystem::path output_dir;  ///< empty: results/<scene.name>
  int threads = 1;
  std::string command;
};

/// Runs a pipeline file, or the embedded default when `file` is empty.
int run_pipeline(const std::filesystem::path& file, const PipelineOptions& options, std::ostream& log);

/// 64-bit FNV-1a hash as 16 hex digits: the cache key of a stage.
std::string content_hash(const std::string& text);

}  // namespace silo::cli

#pragma once
/// Lade's (1977) constants as a material file: a [lade] table whose keys are those of a scene's
/// fem.material.lade table, so that one stored solid (the benchmark's Table 1 sand:
/// data/materials/table1_sand_lade.toml) serves every scene and pipeline variant that names it.
#include <filesystem>
#include <vector>

#include "silo/fem/lade.hpp"

namespace silo::fem {

/// One constant of Lade's model: its key (in a scene under fem.material.lade, in a file under
/// [lade]) and the field it fills. Every constant but the attraction is required.
struct LadeKey {
  const char* key;
  double LadeParameters::*field;
  bool required;
};

/// Every constant of LadeParameters, in its declaration order.
const std::vector<LadeKey>& lade_keys();

/// The constants of a [lade] table file, with its optional `name`. Throws InputError naming
/// the file, and the line and key where one applies, for a missing file, a syntax error, an
/// unknown or missing key and a constant outside the ranges of lade_parameter_error.
LadeParameters read_lade_file(const std::filesystem::path& path);

}  // namespace silo::fem

#pragma once
/// The /scene group of a result file, as README.md "Result files" documents it for every kind:
/// /scene/input (the scene as written), /scene/effective (resolved, defaults included, SI) and
/// the attributes origin, kind and name (`silo show` prints them).
#include "silo/core/result_store.hpp"
#include "silo/core/scene.hpp"

namespace silo {

/// Every runner's first write, so that a result always says what produced it.
void write_scene_group(ResultWriter& out, const Scene& scene);

}  // namespace silo

#include "silo/core/scene_record.hpp"

namespace silo {

void write_scene_group(ResultWriter& out, const Scene& scene) {
  out.write_text("/scene/input", scene.source_text());
  out.write_text("/scene/effective", scene.effective_toml());
  out.set_attribute("/scene", "origin", scene.origin());
  out.set_attribute("/scene", "kind", scene.kind());
  out.set_attribute("/scene", "name", scene.string("scene.name"));
}

}  // namespace silo

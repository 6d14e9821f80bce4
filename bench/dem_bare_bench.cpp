// The bare DEM integrator on a scene's packing: the engine alone, built as `silo run` builds it
// (same options, walls and packing), run for dem.run.steps in one call with no probe, no output
// and one thread. bench/dem_pay_for_what_is_asked.sh compares `silo run` of the same scene with
// every probe off against it.
// usage: dem_bare_bench SCENE.toml [key=value ...]   (overrides as `silo run --set`)
// Prints: particles, steps, CPU seconds of the time loop, CPU ns per particle-step.
#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "silo/core/error.hpp"
#include "silo/core/scene.hpp"
#include "silo/dem/dem_options.hpp"
#include "silo/dem/engine.hpp"

namespace silo::cli {
const Schema& full_schema();  // workflows/src/full_schema.cpp
}

int main(int argc, char** argv) {
  using namespace silo;
  if (argc < 2) {
    std::cerr << "usage: dem_bare_bench SCENE.toml [key=value ...]\n";
    return 2;
  }
  try {
    const std::vector<std::string> overrides(argv + 2, argv + argc);
    const Scene scene = Scene::from_file(argv[1], cli::full_schema(), overrides);
    dem::DemOptions o = dem::dem_options(scene);
    if (o.source != dem::FillSource::kPacking) throw InputError("dem_bare_bench: the scene must start from a packing");
    o.engine.threads = 1;
    dem::Engine eng(o.engine, dem::build_silo_walls(o.silo));
    std::ifstream in(o.packing_file);
    std::string line;
    while (std::getline(in, line)) {  // x, y, d per line; '#' comments and a header skipped
      if (line.empty() || line[0] == '#') continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream ls(line);
      double x, y, d;
      if (ls >> x >> y >> d) eng.add_particle(x, y, d, o.density);
    }
    if (eng.particles().size() == 0) throw InputError("dem_bare_bench: no particles in " + o.packing_file.string());
    const std::clock_t c0 = std::clock();
    eng.run(o.extra_steps);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::cout << fmt::format("particles {} steps {} cpu_s {:.4f} cpu_ns_per_particle_step {:.3f}\n",
                             eng.particles().size(), eng.step(), cpu,
                             cpu * 1e9 / static_cast<double>(eng.particle_steps()));
  } catch (const std::exception& e) {
    std::cerr << "dem_bare_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

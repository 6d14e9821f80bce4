# silo_calibration: see docs/architecture.md "Modules". Sources are listed explicitly.
# Ceres and NLopt stay private: no public header includes them (docs/architecture.md).
silo_add_module(calibration SOURCES
  src/least_squares.cpp
  src/mohr_coulomb_fit.cpp
  src/dilatancy_fit.cpp
  src/elastic_fit.cpp
  src/k0_fit.cpp
  src/bulk_density_fit.cpp
  src/wall_friction_fit.cpp
  src/macro_fit.cpp
  src/material_io.cpp
  src/evaluation_cache.cpp
  src/target_verdict.cpp
  src/seed_averaged_objective.cpp
  src/inverse_calibration.cpp
  src/decoupled_calibration.cpp
  src/response_surface.cpp
  src/sequential_confirmation.cpp
  src/synthetic_models.cpp
  src/synthetic_lab.cpp
  src/virtual_lab.cpp
  src/calibration_schema.cpp
  src/calibration_run.cpp
  src/heap_surface_fit.cpp
  src/fill_loading.cpp
  src/dem_virtual_lab.cpp)
find_package(Threads REQUIRED)
target_link_libraries(silo_calibration
  PUBLIC silo::core silo::dem
  PRIVATE silo_warnings Threads::Threads Ceres::ceres NLopt::nlopt tomlplusplus::tomlplusplus
          nlohmann_json::nlohmann_json fmt::fmt)

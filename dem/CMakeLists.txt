# silo_dem: see docs/architecture.md "Modules". Sources are listed explicitly.
silo_add_module(dem SOURCES
  src/dem_schema.cpp
  src/dem_options.cpp
  src/particles.cpp
  src/pair_properties.cpp
  src/size_distribution.cpp
  src/walls.cpp
  src/neighbor_list.cpp
  src/engine.cpp
  src/filling.cpp
  src/probes.cpp
  src/checkpoint.cpp
  src/xdmf.cpp
  src/discharge.cpp
  src/flow_diagnostics.cpp
  src/discharge_schema.cpp
  src/beverloo_study.cpp
  src/disc_material.cpp
  src/filled_state.cpp
  src/wall_profiles.cpp
  src/filled_walls.cpp
  src/discharge_run_options.cpp
  src/discharge_record.cpp
  src/lammps_feed.cpp
  src/lammps_input.cpp
  src/lammps_dump.cpp)
target_link_libraries(silo_dem PUBLIC silo::core OpenMP::OpenMP_CXX PRIVATE silo_warnings fmt::fmt)
# sqrt without the errno fallback branch: results are unchanged (no negative arguments occur).
target_compile_options(silo_dem PRIVATE -fno-math-errno)
# A build without the rolling-resistance kernels, only to show that a scene without rolling
# resistance does not pay for them (bench/dem_pay_for_what_is_asked.sh); its silo refuses
# scenes that ask for rolling resistance, and the rolling tests fail in it.
option(SILO_DEM_NO_ROLLING "Leave the DEM rolling-resistance kernels out (comparison build for bench/)" OFF)
if(SILO_DEM_NO_ROLLING)
  target_compile_definitions(silo_dem PRIVATE SILO_DEM_NO_ROLLING)
endif()

# Tests of silo_dem. Not silo_add_test_executable: the cases also get OMP_WAIT_POLICY=passive,
# because on a shared 2-core machine spinning OpenMP threads make two-thread tests crawl.
add_executable(silo_dem_tests
  contact_law_test.cpp collision_test.cpp engine_physics_test.cpp determinism_test.cpp
  silo_fill_test.cpp checkpoint_test.cpp dem_options_test.cpp
  probes_test.cpp discharge_test.cpp flow_diagnostics_test.cpp beverloo_study_test.cpp
  wall_pressure_magnitude_test.cpp neighbor_list_test.cpp adaptive_skin_test.cpp
  wall_profiles_test.cpp filled_walls_test.cpp discharge_record_test.cpp lammps_input_test.cpp)
target_link_libraries(silo_dem_tests PRIVATE silo::dem silo_warnings GTest::gtest_main)
target_compile_definitions(silo_dem_tests PRIVATE
  SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SILO_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(silo_dem_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive)

# Every DEM scene in data/ runs through `silo run` at a reduced size (docs/architecture.md).
set(silo_dem_out ${CMAKE_CURRENT_BINARY_DIR}/scenes)
foreach(s ex1a_dem ex1b_dem ex2_fill_dem ex3_fill_dem)
  add_test(NAME dem_scene_${s}_reduced
           COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/exercises/${s}.toml
                   -o ${silo_dem_out}/${s}.h5 --no-plot --threads 2 --set dem.particles.count=200)
endforeach()
add_test(NAME dem_scene_small_silo
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml
                 -o ${silo_dem_out}/small_silo.h5 --no-plot --threads 2)
add_test(NAME dem_scene_ex2_settled_reduced
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/bench/ex2_settled.toml
                 -o ${silo_dem_out}/ex2_settled.h5 --no-plot --threads 2 --set dem.run.steps=50
                 --set dem.probes.average_samples=1)
# Table 3 read as printed (N): the run must stop on the overlap limit with a clear message.
add_test(NAME dem_extreme_table3_as_printed
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/extremes/ex2_table3_as_printed.toml
                 -o ${silo_dem_out}/ex2_table3_as_printed.h5 --no-plot --threads 1)
set_tests_properties(dem_scene_ex1a_dem_reduced dem_scene_ex1b_dem_reduced dem_scene_ex2_fill_dem_reduced
                     dem_scene_ex3_fill_dem_reduced dem_scene_small_silo dem_scene_ex2_settled_reduced
                     PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive TIMEOUT 300)
set_tests_properties(dem_extreme_table3_as_printed PROPERTIES LABELS default TIMEOUT 120
  PASS_REGULAR_EXPRESSION "exceeds the stop limit dem.safety.overlap_stop")

# Discharge scenes (issue 4) at a reduced size, and the outlet so small that it jams: the run
# must say so and stop cleanly (exit 0, jammed = 1 in the result).
# Exercise 2 with 600 discs in a silo 2 m wide, so that they stand 3 m high and each wall has the contacts
# of a moving average (checked below).
set(silo_reduced_ex2_discharge_dem --set geometry.width=2.0 --set dem.particles.count=600)
set(silo_reduced_ex3_discharge_dem)
foreach(s ex2_discharge_dem ex3_discharge_dem)
  add_test(NAME dem_scene_${s}_reduced
           COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/exercises/${s}.toml
                   -o ${silo_dem_out}/${s}.h5 --no-plot --threads 2 --set dem.particles.count=300
                   --set dem.discharge.max_time=1.2 ${silo_reduced_${s}})
  set_tests_properties(dem_scene_${s}_reduced PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive
                       TIMEOUT 300 PASS_REGULAR_EXPRESSION "steady flow rate" FIXTURES_SETUP ${s}_result)
endforeach()
# The results of those runs hold every quantity of docs/benchmark.md's "What every run reports"
# list for a discharge (filled state and the instants 0.2 and 1 s; the hopper's walls for ex3).
foreach(pair "ex2_discharge_dem;flat" "ex3_discharge_dem;hopper")
  list(GET pair 0 s)
  list(GET pair 1 bottom)
  add_test(NAME dem_result_${s}_reports_everything
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_discharge_result.py
                   ${silo_dem_out}/${s}.h5 ${bottom} 0.2 1)
  set_tests_properties(dem_result_${s}_reports_everything PROPERTIES LABELS default FIXTURES_REQUIRED ${s}_result
                       TIMEOUT 60)
endforeach()
add_test(NAME dem_extreme_jam_small_outlet
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/extremes/jam_small_outlet.toml
                 -o ${silo_dem_out}/jam_small_outlet.h5 --no-plot --threads 2)
set_tests_properties(dem_extreme_jam_small_outlet PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive
                     TIMEOUT 120 PASS_REGULAR_EXPRESSION "JAMMED")
# `silo run` draws the discharge plots beside the result, for one run and for an ensemble: the
# small silo of the jam case with an outlet of 5 d, which flows, for 0.3 s.
add_test(NAME dem_discharge_plots
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/extremes/jam_small_outlet.toml
                 -o ${silo_dem_out}/plots_small.h5 --threads 2 --set geometry.outlet_width=0.05
                 --set dem.discharge.max_time=0.3 --set dem.particles.count=200)
add_test(NAME dem_ensemble_discharge_plots
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/extremes/jam_small_outlet.toml
                 -o ${silo_dem_out}/plots_small_ensemble.h5 --threads 2 --seeds 2 --set geometry.outlet_width=0.05
                 --set dem.discharge.max_time=0.3 --set dem.particles.count=200)
set_tests_properties(dem_discharge_plots dem_ensemble_discharge_plots PROPERTIES LABELS default
                     ENVIRONMENT OMP_WAIT_POLICY=passive TIMEOUT 180
                     PASS_REGULAR_EXPRESSION "_velocity\\.png.*_pressure\\.png.*_flow_rate\\.png")

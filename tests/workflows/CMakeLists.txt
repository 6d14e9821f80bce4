silo_add_test_executable(silo_cli_tests
  SOURCES cli_test.cpp ensemble_test.cpp ensemble_failure_test.cpp mpi_launch_test.cpp study_test.cpp
          stage_cache_test.cpp pipeline_stop_test.cpp pipeline_parts_test.cpp consistency_jam_test.cpp
          design_test.cpp
  LIBRARIES silo_workflows nlohmann_json::nlohmann_json)
target_compile_definitions(silo_cli_tests PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>")
add_dependencies(silo_cli_tests silo)

# silo under mpirun (mpi_farm_test.cpp), in a build with MPI. The tests run as root under CI,
# which Open MPI refuses unless both of its run-as-root variables are set; a machine with fewer
# cores than ranks needs --oversubscribe (Open MPI's mpirun(1)).
if(SILO_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(silo_mpi_tests mpi_farm_test.cpp design_mpi_test.cpp)
  target_link_libraries(silo_mpi_tests PRIVATE silo::core silo_warnings GTest::gtest_main)
  if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI")
    set(silo_mpiexec_preflags "--oversubscribe")
  else()
    set(silo_mpiexec_preflags "")
  endif()
  target_compile_definitions(silo_mpi_tests PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SILO_EXECUTABLE="$<TARGET_FILE:silo>" SILO_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    SILO_MPIEXEC_PREFLAGS="${silo_mpiexec_preflags}")
  add_dependencies(silo_mpi_tests silo)
  # Found in the source at configure time (gtest_add_tests), so that the tests get a list of
  # environment variables (the properties of discovered tests take one value each).
  gtest_add_tests(TARGET silo_mpi_tests TEST_LIST silo_mpi_test_names)
  set_tests_properties(${silo_mpi_test_names} PROPERTIES LABELS "default;mpi" TIMEOUT 120
    ENVIRONMENT "OMP_WAIT_POLICY=passive;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()

# The extremes suite (bench/extremes.py) in its reduced form: no case may be "failed".
# Its virtual-test cases run bench/extremes_lab, built with the benchmarks.
if(SILO_BUILD_BENCH)
  set(silo_extremes_lab --lab $<TARGET_FILE:extremes_lab>)
else()
  set(silo_extremes_lab --no-lab)
endif()
add_test(NAME extremes_reduced
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/extremes.py --reduced --silo $<TARGET_FILE:silo>
                 ${silo_extremes_lab})
set_tests_properties(extremes_reduced PROPERTIES LABELS default TIMEOUT 900)

# The CI pipeline's report as a reader's browser shows it: headless Chromium loads report.html,
# every image decodes and no cell reads NaN (tests/workflows/report_in_chromium.py). Debian's
# chromium is in .ci/debian-packages.txt; without it the check is not registered.
find_program(SILO_CHROMIUM NAMES chromium chromium-browser)
if(SILO_CHROMIUM)
  add_test(NAME report_opens_in_chromium
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_in_chromium.py $<TARGET_FILE:silo>
                   ${PROJECT_SOURCE_DIR}/data/pipelines/ci.toml ${CMAKE_CURRENT_BINARY_DIR}/report_in_chromium)
  set_tests_properties(report_opens_in_chromium PROPERTIES LABELS default TIMEOUT 600)
else()
  message(STATUS "chromium not found: the report's browser check is not registered")
endif()

# The LAMMPS engine (silo run --engine lammps, docs/architecture.md): the small silo filled and
# discharged in both engines, LAMMPS on 2 ranks (tests/workflows/lammps_crosscheck.py states what
# it checks and why). It fails, naming the package, where Debian's lammps is not installed.
add_test(NAME lammps_crosscheck_small_discharge
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lammps_crosscheck.py $<TARGET_FILE:silo>
                 ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml ${CMAKE_CURRENT_BINARY_DIR}/lammps_crosscheck_discharge
                 0.01 --discharge)
set_tests_properties(lammps_crosscheck_small_discharge PROPERTIES LABELS "default;lammps" TIMEOUT 300
  ENVIRONMENT "OMP_WAIT_POLICY=passive;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# What LAMMPS cannot express is refused before the run, naming the key; --engine is checked.
add_test(NAME lammps_refuses_rolling_resistance
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/lammps_refused.h5 --engine lammps
                 --set dem.contact.pp.rolling_friction=0.1)
set_tests_properties(lammps_refuses_rolling_resistance PROPERTIES LABELS "default;lammps"
  PASS_REGULAR_EXPRESSION "dem.contact.pp.rolling_friction: not available with --engine lammps")
add_test(NAME lammps_check_refuses_rolling_resistance
         COMMAND $<TARGET_FILE:silo> check ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml --engine lammps
                 --set dem.contact.pp.rolling_friction=0.1)
set_tests_properties(lammps_check_refuses_rolling_resistance PROPERTIES LABELS "default;lammps"
  PASS_REGULAR_EXPRESSION "dem.contact.pp.rolling_friction: not available with --engine lammps")
# Keys the LAMMPS input does not apply are refused where a scene gives them.
add_test(NAME lammps_refuses_overlap_stop
         COMMAND $<TARGET_FILE:silo> check ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml --engine lammps
                 --set dem.safety.overlap_stop=0.7)
set_tests_properties(lammps_refuses_overlap_stop PROPERTIES LABELS "default;lammps"
  PASS_REGULAR_EXPRESSION "dem.safety.overlap_stop: not available with --engine lammps")
# dem.safety.speed_limit stops a LAMMPS run as it stops the built-in engine's: here a limit below
# the feed's inlet speed, so that the first check (100 steps in) halts the run with the key named.
add_test(NAME lammps_speed_limit_stops_the_run
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/lammps_speed_limit.h5 --engine lammps
                 --set dem.safety.speed_limit=0.01)
set_tests_properties(lammps_speed_limit_stops_the_run PROPERTIES LABELS "default;lammps" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "a disc exceeded dem.safety.speed_limit = 0.01 m/s"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
add_test(NAME lammps_engine_name_checked
         COMMAND $<TARGET_FILE:silo> run ${PROJECT_SOURCE_DIR}/data/dem/small_silo.toml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/lammps_refused.h5 --engine lammmps)
set_tests_properties(lammps_engine_name_checked PROPERTIES LABELS "default;lammps"
  PASS_REGULAR_EXPRESSION "--engine: lammmps not in \\{builtin,lammps\\}")
# The full cross-engine check (exercise 2, 8 seeds in each engine; hours on 2 cores):
# bench/dem_lammps_crosscheck.sh, its report in the build folder.
add_test(NAME lammps_crosscheck_ex2_full
         COMMAND bash ${PROJECT_SOURCE_DIR}/bench/dem_lammps_crosscheck.sh ${PROJECT_BINARY_DIR})
set_tests_properties(lammps_crosscheck_ex2_full PROPERTIES LABELS "validation;lammps" TIMEOUT 36000
  ENVIRONMENT "REPORT=${CMAKE_CURRENT_BINARY_DIR}/dem_lammps_results.md")

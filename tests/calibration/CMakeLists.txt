# Tests of silo_calibration: curve fits on exact and noisy synthetic curves, the macro material
# on disk, and the inverse calibration on synthetic forward models (identity problem first).
silo_add_test_executable(silo_calibration_tests
  SOURCES mohr_coulomb_fit_test.cpp curve_fits_test.cpp macro_fit_test.cpp material_io_test.cpp
          evaluation_cache_test.cpp inverse_calibration_test.cpp decoupled_calibration_test.cpp calibration_schema_test.cpp
          virtual_lab_test.cpp heap_surface_fit_test.cpp target_verdict_test.cpp
          response_surface_test.cpp sequential_confirmation_test.cpp
  LIBRARIES silo::calibration)

# The DEM virtual lab: real disc specimens (seconds each); the heap and longer checks are
# labelled validation.
add_executable(silo_calibration_dem_tests dem_virtual_lab_test.cpp disc_handover_test.cpp)
target_link_libraries(silo_calibration_dem_tests PRIVATE silo::calibration silo_warnings GTest::gtest_main)
target_compile_definitions(silo_calibration_dem_tests PRIVATE
  SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SILO_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(silo_calibration_dem_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Validation*"
  PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive)
gtest_discover_tests(silo_calibration_dem_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*Validation*"
  PROPERTIES LABELS validation ENVIRONMENT OMP_WAIT_POLICY=passive)
# `silo calibrate` on the Table 3 cobbles with the DEM lab, one seed (about a minute).
add_test(NAME calibration_table3_cobbles_forward_dem
         COMMAND $<TARGET_FILE:silo> calibrate ${PROJECT_SOURCE_DIR}/data/calibration/table3_cobbles_forward.toml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/dem_forward/cobbles.h5
                 --set calibration.seeds_per_point=1 --set calibration.max_forward_runs=1)
set_tests_properties(calibration_table3_cobbles_forward_dem PROPERTIES LABELS validation)

find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module; every TEST is a ctest case (gtest_discover_tests).
# Labels: "default" runs in CI; "validation" runs are long and only on request.
function(silo_add_test_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} silo_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SILO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS default ENVIRONMENT OMP_WAIT_POLICY=passive)
endfunction()

add_subdirectory(core)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(calibration)
add_subdirectory(workflows)

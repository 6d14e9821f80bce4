silo_add_test_executable(silo_cli_tests
  SOURCES cli_test.cpp ensemble_test.cpp study_test.cpp stage_cache_test.cpp pipeline_stop_test.cpp
          pipeline_parts_test.cpp
  LIBRARIES silo_workflows nlohmann_json::nlohmann_json)
target_compile_definitions(silo_cli_tests PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>")
add_dependencies(silo_cli_tests silo)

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

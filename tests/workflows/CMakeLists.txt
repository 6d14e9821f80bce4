silo_add_test_executable(silo_cli_tests
  SOURCES cli_test.cpp ensemble_test.cpp study_test.cpp stage_cache_test.cpp pipeline_stop_test.cpp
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

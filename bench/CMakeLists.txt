# Benchmarks (not tests): each bench/<name>_bench.cpp becomes an executable that measures speed,
# memory or a speed-accuracy trade and writes its figures to a file (see bench/README.md).
# Picked up by pattern so that each engine adds its own without touching this file.
find_package(benchmark REQUIRED)
file(GLOB silo_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${silo_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE silo_workflows silo_warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
# One DEM virtual test from the command line, for the extremes suite (bench/extremes.py).
add_executable(extremes_lab extremes_lab.cpp)
target_link_libraries(extremes_lab PRIVATE silo_workflows silo_warnings nlohmann_json::nlohmann_json)
set_target_properties(extremes_lab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# The `silo` program. Data it needs at run time (the default pipeline and the scenes it names,
# the plot and report scripts) is embedded at build time so that the binary works from any folder.
set(SILO_EMBED_HEADER ${SILO_GENERATED_DIR}/silo/embedded.hpp)
file(GLOB silo_embedded_data RELATIVE ${PROJECT_SOURCE_DIR}/data CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/data/exercises/*.toml ${PROJECT_SOURCE_DIR}/data/pipelines/*.toml
     ${PROJECT_SOURCE_DIR}/data/pipelines/accuracy/*.toml
     ${PROJECT_SOURCE_DIR}/data/calibration/*.toml)
set(silo_embedded_paths "")
foreach(rel ${silo_embedded_data})
  list(APPEND silo_embedded_paths ${PROJECT_SOURCE_DIR}/data/${rel})
endforeach()
string(REPLACE ";" "\\;" silo_embedded_list "${silo_embedded_data}")
add_custom_command(
  OUTPUT ${SILO_EMBED_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SILO_EMBED_HEADER} -DDATA_DIR=${PROJECT_SOURCE_DIR}/data
          "-DDATA_FILES=${silo_embedded_list}"
          "-DINPUTS=default_analytic_scene=${PROJECT_SOURCE_DIR}/data/exercises/ex2_analytic.toml\;plot_profiles_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_profiles.py\;report_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/report.py\;benchmark_report_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/benchmark_report.py\;study_plot_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/study_plot.py\;plot_discharge_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_discharge.py\;design_report_py=${CMAKE_CURRENT_SOURCE_DIR}/plots/design_report.py"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${silo_embedded_paths} ${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_profiles.py
          ${CMAKE_CURRENT_SOURCE_DIR}/plots/report.py ${CMAKE_CURRENT_SOURCE_DIR}/plots/benchmark_report.py
          ${CMAKE_CURRENT_SOURCE_DIR}/plots/study_plot.py
          ${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_discharge.py
          ${CMAKE_CURRENT_SOURCE_DIR}/plots/design_report.py
          ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake)
add_custom_target(silo_embedded DEPENDS ${SILO_EMBED_HEADER})

# The one translation unit compiled against mpi.h (its header names no MPI type).
add_library(silo_mpi_farm STATIC src/mpi_farm.cpp)
target_link_libraries(silo_mpi_farm PRIVATE silo::core silo_warnings fmt::fmt)
if(SILO_WITH_MPI)
  target_link_libraries(silo_mpi_farm PRIVATE MPI::MPI_C)
  # The C API only: the C++ bindings, removed in MPI-3.0, would need libmpi_cxx at link time.
  target_compile_definitions(silo_mpi_farm PRIVATE SILO_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

add_library(silo_workflows
  src/child_run.cpp
  src/ensemble.cpp
  src/full_schema.cpp
  src/pipeline.cpp
  src/pipeline_links.cpp
  src/profile_accuracy.cpp
  src/compare.cpp
  src/design.cpp
  src/design_jobs.cpp
  src/design_loads.cpp
  src/design_output.cpp
  src/design_plan.cpp
  src/design_schema.cpp
  src/design_uncertainty.cpp
  src/stage_cache.cpp
  src/run_analytic.cpp
  src/run_calibration.cpp
  src/run_dem.cpp
  src/dem_filled_report.cpp
  src/run_lammps.cpp
  src/run_lammps_process.cpp
  src/run_dem_discharge.cpp
  src/run_fem.cpp
  src/run_scene.cpp
  src/plot.cpp
  src/show.cpp
  src/study.cpp)
add_dependencies(silo_workflows silo_embedded)
target_include_directories(silo_workflows PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${SILO_GENERATED_DIR})
target_link_libraries(silo_workflows PUBLIC silo::core silo::dem silo::fem silo::calibration
                      PRIVATE silo_mpi_farm silo_warnings fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(silo_workflows PRIVATE SILO_PYTHON="${Python3_EXECUTABLE}")

add_executable(silo src/main.cpp)
target_link_libraries(silo PRIVATE silo_workflows silo_warnings CLI11::CLI11 fmt::fmt)
set_target_properties(silo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

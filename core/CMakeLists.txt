silo_add_module(core SOURCES
  src/units.cpp
  src/schema.cpp
  src/core_schema.cpp
  src/scene.cpp
  src/scene_record.cpp
  src/result_store.cpp
  src/provenance.cpp
  src/wall_profile.cpp
  src/outlet_offset.cpp
  src/janssen.cpp
  src/en1991_4.cpp
  src/hopper.cpp
  src/slice_method.cpp
  src/slice_equilibrium.cpp
  src/lateral_pressure_ratio.cpp
  src/analytic_options.cpp
  src/janssen_fit.cpp
  src/beverloo_fit.cpp
  src/macro_material_io.cpp
  src/student_t.cpp
  src/number_table.cpp
  src/text_file.cpp
  src/consistency.cpp)
add_dependencies(silo_core silo_git_commit)
target_include_directories(silo_core PRIVATE ${SILO_GENERATED_DIR})
target_compile_definitions(silo_core PRIVATE SILO_VERSION="${PROJECT_VERSION}")
target_link_libraries(silo_core
  PUBLIC Eigen3::Eigen
  PRIVATE silo_warnings hdf5::hdf5 SUNDIALS::cvode SUNDIALS::nvecserial Ceres::ceres
          tomlplusplus::tomlplusplus fmt::fmt)

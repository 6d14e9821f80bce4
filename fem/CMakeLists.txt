# silo_fem: see docs/architecture.md "Modules". Sources are listed explicitly.
# Eigen's sparse solvers live in src/linear_solver.cpp only (they are slow to compile).
silo_add_module(fem SOURCES
  src/fem_schema.cpp
  src/elastic_law.cpp
  src/mohr_coulomb.cpp
  src/drucker_prager.cpp
  src/lade.cpp
  src/lade_file.cpp
  src/lade_hardening.cpp
  src/lade_return.cpp
  src/mesh.cpp
  src/element_q4.cpp
  src/wall_interface.cpp
  src/solid_model.cpp
  src/linear_solver.cpp
  src/nonlinear_solver.cpp
  src/silo_fill.cpp
  src/agitated_depth.cpp
  src/silo_discharge.cpp
  src/discharge_checks.cpp
  src/outlet_gate.cpp
  src/gate_active_set.cpp
  src/gate_stepper.cpp
  src/newmark.cpp
  src/dynamic_discharge.cpp
  src/dynamic_instants.cpp
  src/discharge_flow.cpp
  src/discharge_pressures.cpp
  src/wall_windows.cpp
  src/layer_ripple.cpp
  src/fill_figures.cpp
  src/fem_scene.cpp)
target_link_libraries(silo_fem PUBLIC silo::core Eigen3::Eigen
                      PRIVATE silo_warnings OpenMP::OpenMP_CXX SUNDIALS::kinsol SUNDIALS::nvecserial)
# KLU and UMFPACK (SuiteSparse, which Debian's libceres-dev brings) when present; Eigen's
# SparseLU otherwise. bench/fem_bench compares them.
find_path(SILO_SUITESPARSE_INCLUDE umfpack.h PATH_SUFFIXES suitesparse)
find_library(SILO_UMFPACK_LIBRARY umfpack)
find_library(SILO_KLU_LIBRARY klu)
find_library(SILO_BTF_LIBRARY btf)
find_library(SILO_AMD_LIBRARY amd)
find_library(SILO_COLAMD_LIBRARY colamd)
if(SILO_SUITESPARSE_INCLUDE AND SILO_UMFPACK_LIBRARY)
  target_compile_definitions(silo_fem PRIVATE SILO_FEM_HAVE_UMFPACK)
  target_include_directories(silo_fem SYSTEM PRIVATE ${SILO_SUITESPARSE_INCLUDE})
  target_link_libraries(silo_fem PRIVATE ${SILO_UMFPACK_LIBRARY})
endif()
if(SILO_SUITESPARSE_INCLUDE AND SILO_KLU_LIBRARY AND SILO_BTF_LIBRARY AND SILO_AMD_LIBRARY AND SILO_COLAMD_LIBRARY)
  target_compile_definitions(silo_fem PRIVATE SILO_FEM_HAVE_KLU)
  target_include_directories(silo_fem SYSTEM PRIVATE ${SILO_SUITESPARSE_INCLUDE})
  target_link_libraries(silo_fem PRIVATE ${SILO_KLU_LIBRARY} ${SILO_BTF_LIBRARY} ${SILO_AMD_LIBRARY} ${SILO_COLAMD_LIBRARY})
endif()

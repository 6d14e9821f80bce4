# Tests of silo_fem. Each test is a few seconds in Release (small meshes).
silo_add_test_executable(silo_fem_tests
  SOURCES material_test.cpp element_test.cpp silo_fill_test.cpp silo_discharge_test.cpp wall_windows_test.cpp fem_scene_test.cpp nonlinear_solver_test.cpp linear_solver_test.cpp
          layer_ripple_test.cpp agitated_depth_test.cpp discharge_flow_test.cpp discharge_pressures_test.cpp fill_figures_test.cpp test_lade.cpp test_lade_scene.cpp
          axisymmetric_element_test.cpp axisymmetric_silo_test.cpp axisymmetric_discharge_test.cpp
          eccentric_outlet_test.cpp newmark_test.cpp dynamic_discharge_test.cpp
  LIBRARIES silo::fem)

silo_add_test_executable(silo_core_tests
  SOURCES units_test.cpp schema_test.cpp scene_test.cpp result_store_test.cpp
          janssen_test.cpp en1991_4_test.cpp hopper_test.cpp slice_method_test.cpp
          janssen_fit_test.cpp beverloo_fit_test.cpp student_t_test.cpp
          consistency_test.cpp lateral_pressure_ratio_test.cpp analytic_options_test.cpp
          slice_equilibrium_test.cpp assert_test.cpp enum_names_test.cpp number_table_test.cpp
  LIBRARIES silo::core)

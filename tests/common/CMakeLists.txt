# The scalar layer: outward-rounded intervals (and their rounding policy against Boost's),
# their elementary functions, atomic files; the task farm without mpirun.
auvform_add_test(common_tests
  SOURCES interval_test.cpp interval_rounding_test.cpp interval_functions_test.cpp arb_interval_test.cpp atomic_file_test.cpp task_farm_test.cpp
          nearest_name_test.cpp verdict_test.cpp
  LIBS auvform_model auvform_task_farm)

# Formation-controller tests; the default-scenario helpers (default_scenario.hpp,
# trajectory_samples.hpp) build docs/theory.md §8 in C++. no_malloc_test replaces the
# global operator new/delete, which AddressSanitizer interposes itself (ASan then reports
# alloc-dealloc-mismatch on Catch's own objects), so the sanitizer tree leaves it out; it
# runs in the Release tree.
auvform_add_test(controller_tests
  SOURCES transformation_test.cpp projection_test.cpp formation_scenario_test.cpp
          controller_scalars_test.cpp controller_config_test.cpp closed_loop_test.cpp
          law_derivatives_test.cpp
  LIBS auvform_controller)
# Its own executable: it defines EIGEN_RUNTIME_NO_MALLOC before Eigen (no shared header,
# no unity batch); not under the sanitizers, whose allocator hooks it would trip.
if(NOT AUVFORM_SANITIZE)
  auvform_add_test(controller_no_malloc_test SOURCES no_malloc_test.cpp LIBS auvform_controller)
  set_target_properties(controller_no_malloc_test PROPERTIES UNITY_BUILD OFF)
endif()

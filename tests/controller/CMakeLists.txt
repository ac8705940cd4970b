# Formation-controller tests (issue 3). One executable per concept; the default-scenario
# helpers (default_scenario.hpp, trajectory_samples.hpp) build docs/theory.md §8 in C++.
# no_malloc_test defines EIGEN_RUNTIME_NO_MALLOC before any Eigen include, so it must
# stay a separate executable.
# It replaces the global operator new/delete, which AddressSanitizer interposes itself (ASan
# then reports alloc-dealloc-mismatch on Catch's own objects), so the sanitizer tree leaves
# it out; it runs in the Release tree.
set(controller_tests transformation projection formation_scenario controller_scalars controller_config)
if(NOT AUVFORM_SANITIZE)
  list(APPEND controller_tests no_malloc)
endif()
foreach(name ${controller_tests})
  string(REGEX REPLACE "^controller_" "" short ${name})
  auvform_add_test(controller_${short}_test SOURCES ${name}_test.cpp LIBS auvform_controller)
endforeach()

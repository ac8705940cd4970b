# Formation-controller tests (issue 3). One executable per concept; the default-scenario
# helpers (default_scenario.hpp, trajectory_samples.hpp) build SPEC.md §8 in C++.
# no_malloc_test defines EIGEN_RUNTIME_NO_MALLOC before any Eigen include, so it must
# stay a separate executable.
foreach(name transformation projection formation_scenario controller_scalars
        controller_config no_malloc)
  string(REGEX REPLACE "^controller_" "" short ${name})
  auvform_add_test(controller_${short}_test SOURCES ${name}_test.cpp LIBS auvform_controller)
endforeach()

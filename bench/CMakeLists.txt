# Google Benchmark programs. Speed targets live here, not in the test suite.
find_package(benchmark REQUIRED)

# auvform_add_bench(NAME SOURCES... LIBS ...): one benchmark executable, built with the
# project's flags (Release, -frounding-math) and run by hand, e.g.
#   build/bench/open_loop_bench --benchmark_min_time=0.5
function(auvform_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBS})
endfunction()

auvform_add_bench(open_loop_bench SOURCES open_loop_bench.cpp LIBS auvform_controller)
auvform_add_bench(formation_bench SOURCES formation_bench.cpp LIBS auvform_run)
# Worst-case disturbance search: simulation vs AutoDiff gradient cost.
auvform_add_bench(adversary_bench SOURCES adversary_bench.cpp LIBS auvform_adversary auvform_run)
# The checker's two interval arithmetics, per operation.
auvform_add_bench(interval_bench SOURCES interval_bench.cpp LIBS auvform_common)

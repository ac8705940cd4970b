# Reliability (issue 8): fault handling of the CLI, Ctrl-C, the fuzzers' contracts on saved
# inputs, determinism, and the regression baseline of the default scenario.
set(reliability_libs auvform_scenario auvform_verification auvform_adversary)

auvform_add_test(reliability_interrupt_test SOURCES interrupt_test.cpp LIBS ${reliability_libs})
auvform_add_test(reliability_fuzz_regression_test SOURCES fuzz_regression_test.cpp LIBS ${reliability_libs})
# These run the built CLI (AUVFORM_BINARY).
auvform_add_test(reliability_fault_cli_test SOURCES fault_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
auvform_add_test(reliability_signal_cli_test SOURCES signal_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
auvform_add_test(reliability_determinism_test SOURCES determinism_test.cpp LIBS ${reliability_libs})
foreach(name fault_cli signal_cli determinism)
  add_dependencies(reliability_${name}_test auvform)
endforeach()

# The baseline (tests/baseline/default.json): the test compares, the tool (run by
# scripts/update-baseline, never by ctest) rewrites. Label "baseline": scripts/test leaves
# it out of the sanitizer tree, where the verification searches run within the same
# wall-time budget several times slower and so certify different (looser) bounds.
add_library(auvform_baseline_figures STATIC baseline_figures.cpp)
target_include_directories(auvform_baseline_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_baseline_figures PUBLIC auvform_verification nlohmann_json::nlohmann_json)
add_executable(reliability_baseline_test baseline_test.cpp)
target_link_libraries(reliability_baseline_test PRIVATE auvform_test_main auvform_baseline_figures)
target_compile_definitions(reliability_baseline_test PRIVATE
  AUVFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AUVFORM_BINARY="$<TARGET_FILE_DIR:auvform>/auvform")
catch_discover_tests(reliability_baseline_test TEST_PREFIX "reliability_baseline_test:"
                     PROPERTIES TIMEOUT 900 LABELS baseline)
add_dependencies(reliability_baseline_test auvform)

add_executable(auvform_baseline baseline_tool.cpp)
target_link_libraries(auvform_baseline PRIVATE auvform_baseline_figures auvform_scenario)
target_compile_definitions(auvform_baseline PRIVATE AUVFORM_BINARY="$<TARGET_FILE_DIR:auvform>/auvform")
add_dependencies(auvform_baseline auvform)

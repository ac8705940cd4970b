# Reliability: fault handling of the CLI, Ctrl-C, the fuzzers' contracts on saved
# inputs, determinism, and the regression baseline of the default scenario.
auvform_add_test(reliability_tests
  SOURCES interrupt_test.cpp fuzz_regression_test.cpp fault_cli_test.cpp signal_cli_test.cpp
          determinism_test.cpp
  LIBS auvform_run auvform_verification auvform_adversary)
add_dependencies(reliability_tests auvform)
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
target_link_libraries(auvform_baseline PRIVATE auvform_baseline_figures auvform_run)
target_compile_definitions(auvform_baseline PRIVATE AUVFORM_BINARY="$<TARGET_FILE_DIR:auvform>/auvform")
add_dependencies(auvform_baseline auvform)

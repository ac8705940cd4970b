# Tests of the stability report. Two ctest fixtures run the real command once
# each; the tests that read a finished report require them:
#   report_quick    auvform report short_formation.yaml --quick (every stage runs)
#   report_refuted  auvform report refuted_core.yaml --quick --campaign DIR (O7 REFUTED, no
#                   adversary; DIR from `auvform campaign small_campaign.yaml`, fixture
#                   report_campaign, which also checks the campaign's own page)
# The browser test keeps its screenshot in build/test-artifacts/report.png.
set(report_artifacts ${CMAKE_BINARY_DIR}/test-artifacts)
set(report_quick_dir ${report_artifacts}/report)
set(report_refuted_dir ${report_artifacts}/report-refuted)
set(report_campaign_dir ${report_artifacts}/campaign)

add_test(NAME report_generate_quick
         COMMAND $<TARGET_FILE:auvform> report ${CMAKE_CURRENT_SOURCE_DIR}/short_formation.yaml
                 --quick --out ${report_quick_dir})
# campaign refuses a directory holding results (they would be resumed): start from none.
add_test(NAME report_generate_campaign
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" campaign \"$2\" --out \"$1\""
                 $<TARGET_FILE:auvform> ${report_campaign_dir} ${CMAKE_CURRENT_SOURCE_DIR}/small_campaign.yaml)
add_test(NAME report_generate_refuted
         COMMAND $<TARGET_FILE:auvform> report ${CMAKE_CURRENT_SOURCE_DIR}/refuted_core.yaml
                 --quick --campaign ${report_campaign_dir} --out ${report_refuted_dir})
set_tests_properties(report_generate_campaign PROPERTIES FIXTURES_SETUP report_campaign TIMEOUT 300)
set_tests_properties(report_generate_refuted PROPERTIES FIXTURES_REQUIRED report_campaign)
set_tests_properties(report_generate_quick PROPERTIES FIXTURES_SETUP report_quick TIMEOUT 300)
set_tests_properties(report_generate_refuted PROPERTIES FIXTURES_SETUP report_refuted TIMEOUT 300)

add_library(auvform_report_test_support STATIC report_test_support.cpp)
target_link_libraries(auvform_report_test_support PUBLIC Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(auvform_report_test_support PUBLIC
  AUVFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUVFORM_BINARY="$<TARGET_FILE:auvform>"
  AUVFORM_TEST_ARTIFACT_DIR="${report_artifacts}"
  AUVFORM_TEST_REPORT_DIR="${report_quick_dir}"
  AUVFORM_TEST_REFUTED_REPORT_DIR="${report_refuted_dir}"
  AUVFORM_TEST_CAMPAIGN_DIR="${report_campaign_dir}")

# report_test(NAME SOURCES... [FIXTURES f...]): like auvform_add_test, plus the fixtures
# its discovered test cases require.
function(report_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;FIXTURES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(AUVFORM_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
  target_link_libraries(${name} PRIVATE auvform_test_main auvform_report_test_support auvform_stability_report)
  add_dependencies(${name} auvform)
  set(props TIMEOUT 300)
  if(ARG_FIXTURES)
    list(JOIN ARG_FIXTURES ";" fixtures)
    list(APPEND props FIXTURES_REQUIRED "${fixtures}")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES ${props})
endfunction()

report_test(report_unit_tests
  SOURCES gnuplot_test.cpp staging_dir_test.cpp text_test.cpp report_write_test.cpp report_cli_test.cpp
          tune_figure_test.cpp campaign_section_test.cpp disturbance_figure_test.cpp run_refutation_test.cpp
          window_meeting_test.cpp)
# One fixture per executable: catch_discover_tests takes one value per property.
report_test(report_artifact_tests
  SOURCES report_output_test.cpp report_browser_test.cpp
  FIXTURES report_quick)
report_test(report_refuted_tests SOURCES report_refuted_test.cpp FIXTURES report_refuted)

find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)
include(Catch)

# In the sanitizer tree the test code itself is not instrumented (top-level CMakeLists.txt),
# so it cannot ask the compiler whether it is; the CLI it runs is, and is slower there.
if(AUVFORM_SANITIZE)
  add_compile_definitions(AUVFORM_SANITIZER_TREE)
endif()

# One Catch2 main shared by every test executable.
add_library(auvform_test_main STATIC test_main.cpp)
target_link_libraries(auvform_test_main PUBLIC Catch2::Catch2 rapidcheck rapidcheck_catch)

# auvform_add_test(NAME SOURCES... LIBS ...): one executable per tested folder, discovered
# by ctest test case by test case. Its sources compile as unity batches (AUVFORM_UNITY), so
# each test file keeps its file-local names in a namespace of its own (<file>_file).
function(auvform_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(AUVFORM_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
  target_link_libraries(${name} PRIVATE auvform_test_main ${ARG_LIBS})
  # Test helpers are included as "tests/<dir>/..." from any test.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AUVFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AUVFORM_BINARY="$<TARGET_FILE_DIR:auvform>/auvform")
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 300)
endfunction()

# Each folder mirrors a source folder and owns its own list; tests/reports and
# tests/reliability test the CLI end to end.
set(auvform_test_dirs common model controller lyapunov verification optim adversary scenario run tuning campaign app
    reports reliability python)
foreach(dir ${auvform_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    # After the folder's discovered tests are defined (its include files come first):
    # their COST, so ctest -j starts the long ones first (test_costs.cmake).
    set_property(DIRECTORY ${dir} APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)
  endif()
endforeach()

# The layer rule (scripts/check-layers): the tree passes, planted upward includes fail.
add_test(NAME scripts_check_layers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers_test.sh ${PROJECT_SOURCE_DIR})

# One list of the gains (scripts/check-gain-list): the tree passes, a planted second list fails.
add_test(NAME scripts_check_gain_list
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_gain_list_test.sh ${PROJECT_SOURCE_DIR})

# The API reference (scripts/docs, docs/Doxyfile): fails on an undocumented public
# function or member of model/, controller/, verification/. Only where doxygen is installed.
find_program(DOXYGEN_EXECUTABLE doxygen)
if(DOXYGEN_EXECUTABLE)
  add_test(NAME docs_api_reference COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs)
  set_tests_properties(docs_api_reference PROPERTIES
    ENVIRONMENT "AUVFORM_DOCS_DIR=${CMAKE_BINARY_DIR}/docs")
endif()
# Tree rules (tests/scripts/tree_rules_test.sh): docs/theory.md is the only account of the
# mathematics referred to and docs/style.md of the conventions; no file cites a work-tracker
# issue; every RapidCheck property has a fixed seed; each rule is shown to fail on a copy of
# the tree with one planted violation.
add_test(NAME scripts_tree_rules
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/tree_rules_test.sh ${PROJECT_SOURCE_DIR})
# The README's run-derived figures (scripts/readme-figures): its cheap figures agree with a
# fresh run of this build's auvform, a planted stale figure fails naming it, and every link
# into docs/theory.md names a heading there. The expensive ones (adversary, tune, campaign,
# report, timings) are checked by hand: scripts/readme-figures --check.
add_test(NAME scripts_readme_figures
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/readme_figures_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:auvform>)
# These read the sources alone, no binary of this tree: label "source", which the
# sanitizer run leaves out (the same sources pass or fail in the Release tree; the layer
# check takes ~27 s).
set_tests_properties(scripts_check_layers scripts_tree_rules scripts_check_gain_list PROPERTIES LABELS source)
if(DOXYGEN_EXECUTABLE)
  set_tests_properties(docs_api_reference PROPERTIES LABELS source)
endif()

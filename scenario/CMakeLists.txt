# The scenario layer: the scenario types and the YAML loader (every key checked), the
# built-in default scenario, running a scenario (RunScenario, the ablation), the
# trajectory recorder and the version string. Below reports/ and app/.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

set(gen ${CMAKE_CURRENT_BINARY_DIR})
set(default_scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_default.yaml)

# The default scenario, embedded so that `auvform simulate` works from any directory;
# regenerated whenever the YAML changes.
add_custom_command(
  OUTPUT ${gen}/builtin_scenario_text.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${default_scenario} -DOUTPUT=${gen}/builtin_scenario_text.cpp
          -DSYMBOL=kPaperDefaultYaml -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${default_scenario} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding scenarios/paper_default.yaml"
  VERBATIM)

# Version string with the git revision, checked on every build, rewritten only on change.
add_custom_target(auvform_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${gen}/version.cpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version_info.cmake
  BYPRODUCTS ${gen}/version.cpp
  VERBATIM)

add_library(auvform_scenario STATIC
  ablation.cpp
  budgeted_adversary.cpp
  builtin_scenario.cpp
  node_reader.cpp
  run_scenario.cpp
  scenario.cpp
  scenario_formation.cpp
  scenario_vehicle.cpp
  scenario_adversary.cpp
  scenario_tune.cpp
  sha256.cpp
  trajectory_recorder.cpp
  ${gen}/builtin_scenario_text.cpp
  ${gen}/version.cpp
)
add_dependencies(auvform_scenario auvform_version_info)
target_link_libraries(auvform_scenario
  PUBLIC auvform_controller auvform_adversary_config nlohmann_json::nlohmann_json
  PRIVATE auvform_adversary yaml-cpp OpenSSL::Crypto)

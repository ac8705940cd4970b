# The scenario layer: the scenario types (with the adversary: and tune: sections) and the
# YAML loader (every key checked), and the built-in default scenario. Running a scenario
# is run/'s.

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

add_library(auvform_scenario STATIC
  builtin_scenario.cpp
  node_reader.cpp
  scenario.cpp
  scenario_formation.cpp
  scenario_vehicle.cpp
  scenario_adversary.cpp
  scenario_tune.cpp
  ${gen}/builtin_scenario_text.cpp
)
target_link_libraries(auvform_scenario
  PUBLIC auvform_controller auvform_adversary_config nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

# The auvform command line (issue 2, 3): scenario loading, run dispatch, one file per
# subcommand. Later commands add their cmd_<name>.cpp to the executable below.
find_package(CLI11 REQUIRED)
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

add_library(auvform_app STATIC
  ablation.cpp
  builtin_scenario.cpp
  node_reader.cpp
  run_scenario.cpp
  scenario.cpp
  scenario_formation.cpp
  scenario_vehicle.cpp
  scenario_adversary.cpp
  sha256.cpp
  ${gen}/builtin_scenario_text.cpp
  ${gen}/version.cpp
)
add_dependencies(auvform_app auvform_version_info)
target_include_directories(auvform_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_app
  PUBLIC auvform_controller auvform_reports auvform_adversary_config yaml-cpp
         nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE OpenSSL::Crypto)

add_executable(auvform
  main.cpp
  cli.cpp
  cmd_simulate.cpp
  cmd_validate.cpp
  cmd_lyapunov.cpp
  cmd_verify.cpp
  cmd_check_certificate.cpp
  cmd_report.cpp
  cmd_adversary.cpp
  cmd_replay.cpp
)
target_link_libraries(auvform PRIVATE auvform_app auvform_lyapunov auvform_verification
  auvform_stability_report auvform_adversary)

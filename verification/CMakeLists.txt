# Interval verification of the proof obligations O1–O4, O7 (SPEC.md §6, issue 5): the
# branch-and-bound engine, the obligations, certificate.json and its independent re-check.
add_library(auvform_verification
  attitude.cpp
  branch_and_bound.cpp
  certificate.cpp
  checker.cpp
  inputs.cpp
  obligation.cpp
  obligations_o1.cpp
  obligations_o2.cpp
  obligations_o3.cpp
  obligations_o4.cpp
  obligations_o7.cpp
  recipes.cpp
  run.cpp
  split_tree.cpp
)
target_include_directories(auvform_verification PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(auvform_verification
  PUBLIC auvform_controller auvform_lyapunov nlohmann_json::nlohmann_json Threads::Threads)

# --- Worst-case disturbance search (SPEC.md §7, O6; issue 6) -------------------------
# auvform_ipopt: the only target that links Ipopt (verification/ipopt_adapter.*).
add_library(auvform_ipopt ipopt_adapter.cpp)
target_include_directories(auvform_ipopt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_ipopt PUBLIC auvform_common PRIVATE PkgConfig::IPOPT)
# auvform_adversary: the decision vector, J(p), the searches, witnesses and O6.
# NLopt (Debian libnlopt-cxx-dev) for the Nelder–Mead and CRS2 baselines.
find_package(NLopt REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(auvform_nlopt NLopt::nlopt_cxx)
else()
  set(auvform_nlopt NLopt::nlopt)
endif()
# auvform_adversary_config: the settings and their checks only (the scenario loader uses it).
add_library(auvform_adversary_config adversary_config.cpp)
target_include_directories(auvform_adversary_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_adversary_config PUBLIC auvform_model)
add_library(auvform_adversary
  adversary_baselines.cpp
  adversary_o6.cpp
  adversary_problem.cpp
  adversary_report.cpp
  adversary_search.cpp
  adversary_witness.cpp
)
target_include_directories(auvform_adversary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_adversary
  PUBLIC auvform_adversary_config auvform_controller auvform_lyapunov auvform_ipopt
         nlohmann_json::nlohmann_json
  PRIVATE ${auvform_nlopt})

# The worst-case disturbance search (theory §7, O6): the decision vector and J(p)
# (problem, simulation), the Ipopt search and the baselines at equal simulations, witness
# files, O6 and adversary.json.
# auvform_adversary_config: the settings and their checks only (the scenario loader uses it).
add_library(auvform_adversary_config config.cpp)
target_link_libraries(auvform_adversary_config PUBLIC auvform_model)

# NLopt (${auvform_nlopt}, found at the top level) for the Nelder–Mead and CRS2 baselines.
add_library(auvform_adversary
  adjoint.cpp
  baselines.cpp
  o6.cpp
  problem.cpp
  report.cpp
  reverse.cpp
  search.cpp
  witness.cpp
)
target_link_libraries(auvform_adversary
  PUBLIC auvform_adversary_config auvform_controller auvform_lyapunov auvform_ipopt
         nlohmann_json::nlohmann_json
  PRIVATE ${auvform_nlopt} auvform_adolc)

# Interval verification of the proof obligations O1–O4, O7, O8 (docs/theory.md §6): the
# branch-and-bound engine, the obligations, certificate.json and its independent re-check.
add_library(auvform_verification
  attitude.cpp
  branch_and_bound.cpp
  certificate.cpp
  certificate_input.cpp
  checker.cpp
  checker_fields.cpp
  inputs.cpp
  leader_force.cpp
  obligation.cpp
  obligations_o1.cpp
  obligations_o2.cpp
  obligations_o3.cpp
  obligations_o4.cpp
  obligations_o7.cpp
  obligations_nn_budget.cpp
  obligations_o3_comp.cpp
  nn_budget_omega.cpp
  obligations_o8.cpp
  hypotheses.cpp
  recipes.cpp
  results.cpp
  run.cpp
  split_tree.cpp
  trig_identity.cpp
)
target_link_libraries(auvform_verification
  PUBLIC auvform_controller auvform_lyapunov nlohmann_json::nlohmann_json)
# O8's helpers have short names of their own (Fmt, Lift, ...), as other files' do: kept out
# of the unity batches.
set_source_files_properties(obligations_o8.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

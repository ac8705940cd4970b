# The run layer: running a loaded scenario — the closed-loop run with its outputs
# (trajectory.csv, summary.json), the Lyapunov monitor's run (lyapunov.csv, lyapunov.json),
# a scenario's certificate (verify's, check-certificate's binding), the trajectory recorder,
# adversary's outputs and replay's check, the ablation, and the budgeted
# worst-case search that tune and campaign run. Above scenario/, below tuning/, campaign/
# and reports/.
add_library(auvform_run STATIC
  ablation.cpp
  adversary_run.cpp
  budgeted_adversary.cpp
  certificate_run.cpp
  lyapunov_run.cpp
  run_scenario.cpp
  trajectory_recorder.cpp
)
target_link_libraries(auvform_run
  PUBLIC auvform_scenario auvform_controller auvform_lyapunov auvform_verification nlohmann_json::nlohmann_json
  PRIVATE auvform_adversary)

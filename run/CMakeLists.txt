# The run layer: running a loaded scenario — the closed-loop run with its outputs
# (trajectory.csv, summary.json), the Lyapunov monitor's run (lyapunov.csv, lyapunov.json),
# the trajectory recorder, the ablation, and the budgeted
# worst-case search that tune and campaign run. Above scenario/, below tuning/, campaign/
# and reports/.
add_library(auvform_run STATIC
  ablation.cpp
  budgeted_adversary.cpp
  lyapunov_run.cpp
  run_scenario.cpp
  trajectory_recorder.cpp
)
target_link_libraries(auvform_run
  PUBLIC auvform_scenario auvform_controller auvform_lyapunov nlohmann_json::nlohmann_json
  PRIVATE auvform_adversary)

# The Lyapunov module (docs/theory.md §5). bounds.cpp: the §5 constants for double and Interval
# (used by the trajectory checks, O5, and by obligation O4).
add_library(auvform_lyapunov
  bounds.cpp
  # Trajectory checks (docs/theory.md §3, §5, O5).
  assumptions.cpp
  monitor_output.cpp
  nn_features.cpp
  point_check.cpp
  second_order.cpp
  trajectory_monitor.cpp
)
target_link_libraries(auvform_lyapunov PUBLIC auvform_model auvform_controller nlohmann_json::nlohmann_json)

# Lyapunov-module tests (issue 4; bounds_test.cpp belongs to the §5 constants of issue 4/5).
# identity_test: the F and dV_e/dt identities on random scenarios, and that they fail for
# a wrong control-law sign or a wrong J̇ term. monitor_test: verdicts, envelope, saturation
# and the JSON/CSV plumbing. lyapunov_cli_test runs the built `auvform lyapunov`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bounds_test.cpp)
  auvform_add_test(lyapunov_bounds_test SOURCES bounds_test.cpp LIBS auvform_lyapunov)
endif()
auvform_add_test(lyapunov_identity_test SOURCES identity_test.cpp LIBS auvform_lyapunov)
auvform_add_test(lyapunov_monitor_test SOURCES monitor_test.cpp LIBS auvform_lyapunov)
auvform_add_test(lyapunov_cli_test SOURCES lyapunov_cli_test.cpp LIBS auvform_scenario auvform_lyapunov)
add_dependencies(lyapunov_cli_test auvform)

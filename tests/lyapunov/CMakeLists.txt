# Lyapunov-module tests: the §5 constants (bounds_test), the F and dV_e/dt
# identities on random scenarios and their failure for a wrong law sign or a wrong J̇ term
# (identity_test), what the nominal-model compensation leaves of F (compensation_test), the monitor's verdicts, envelope, saturation and JSON/CSV plumbing
# (monitor_test), and the built `auvform lyapunov` (lyapunov_cli_test).
auvform_add_test(lyapunov_tests
  SOURCES bounds_test.cpp identity_test.cpp monitor_test.cpp lyapunov_cli_test.cpp compensation_test.cpp
  LIBS auvform_run auvform_lyapunov)
add_dependencies(lyapunov_tests auvform)

# The run layer: the trajectory recorder; every shipped scenario runs to its end.
auvform_add_test(run_tests SOURCES trajectory_recorder_test.cpp shipped_scenarios_test.cpp LIBS auvform_run)

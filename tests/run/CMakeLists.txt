# The run layer: the trajectory recorder.
auvform_add_test(run_tests SOURCES trajectory_recorder_test.cpp LIBS auvform_run)

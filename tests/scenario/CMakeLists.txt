# The scenario loader (every key, every error line), the built-in default, the recorder.
auvform_add_test(scenario_loader_test SOURCES scenario_test.cpp paper_default_test.cpp
                 LIBS auvform_scenario)
auvform_add_test(scenario_recorder_test SOURCES trajectory_recorder_test.cpp
                 LIBS auvform_scenario)

auvform_add_test(app_scenario_test SOURCES scenario_test.cpp paper_default_test.cpp
                 LIBS auvform_app)
auvform_add_test(app_recorder_test SOURCES trajectory_recorder_test.cpp atomic_file_test.cpp
                 LIBS auvform_app)
# Runs the built CLI (AUVFORM_BINARY), so it needs the executable.
auvform_add_test(app_cli_test SOURCES cli_test.cpp LIBS auvform_app)
add_dependencies(app_cli_test auvform)

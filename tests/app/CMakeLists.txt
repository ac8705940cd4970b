# Runs the built CLI (AUVFORM_BINARY), so it needs the executable.
auvform_add_test(app_cli_test SOURCES cli_test.cpp LIBS auvform_run)
add_dependencies(app_cli_test auvform)

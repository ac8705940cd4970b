# Runs the built CLI (AUVFORM_BINARY), so it needs the executable.
auvform_add_test(app_cli_test SOURCES cli_test.cpp LIBS auvform_run)
add_dependencies(app_cli_test auvform)
# The refusal of the commands that do not distribute, under mpirun (cli_test.cpp): not in the
# sanitizer tree, where Open MPI's own allocations would be reported.
find_program(AUVFORM_MPIRUN mpirun)
if(MPI_CXX_FOUND AND AUVFORM_MPIRUN AND NOT AUVFORM_SANITIZE)
  target_compile_definitions(app_cli_test PRIVATE AUVFORM_TEST_MPIRUN="${AUVFORM_MPIRUN}")
endif()

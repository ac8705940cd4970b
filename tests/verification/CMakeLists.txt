# Interval verification of O1–O4, O7, O8 and certificate.json (docs/theory.md §6):
# branch and bound, interval additions, attitude facts, the obligations, the follower
# disturbance bound, the certificate and its checker, typed results, and the CLI.
auvform_add_test(verification_tests
  SOURCES branch_and_bound_test.cpp interval_additions_test.cpp attitude_test.cpp
          obligations_test.cpp disturbance_bound_test.cpp certificate_test.cpp certificate_input_test.cpp results_test.cpp
          hypotheses_test.cpp arb_checker_test.cpp o8_test.cpp
          verify_cli_test.cpp task_map_test.cpp refutation_test.cpp nn_budget_test.cpp omega_test.cpp interval_jet_test.cpp
          checker_fields_test.cpp
          compensation_certificate_test.cpp
          libm_fault.cpp
  LIBS auvform_verification auvform_run ${CMAKE_DL_LIBS})
add_dependencies(verification_tests auvform)
# libm_fault.cpp defines libm's tanh, cos and log1p for this program (test-only): kept out of
# the unity batches, so no other test file sees those definitions.
set_source_files_properties(libm_fault.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# verify on MPI ranks (task_map_test.cpp): not in the sanitizer tree, where Open MPI's own
# allocations would be reported.
find_program(AUVFORM_MPIRUN mpirun)
if(MPI_CXX_FOUND AND AUVFORM_MPIRUN AND NOT AUVFORM_SANITIZE)
  target_compile_definitions(verification_tests PRIVATE AUVFORM_TEST_MPIRUN="${AUVFORM_MPIRUN}")
endif()

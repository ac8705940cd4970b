# Campaigns (docs/theory.md §8.10): the file's checks, the draws, failing samples,
# shards + merge, interrupt + resume, the CLI; with MPI (not in the sanitizer tree, where
# Open MPI's own allocations would be reported) mpirun -np 2 and 4 against one process.
auvform_add_test(campaign_tests
  SOURCES campaign_test.cpp campaign_results_test.cpp
  LIBS auvform_campaign)
# campaign.json and samples.jsonl written before the results were typed (data/tiny*.yaml).
target_compile_definitions(campaign_tests PRIVATE AUVFORM_CAMPAIGN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(campaign_tests auvform)
find_program(AUVFORM_MPIRUN mpirun)
if(MPI_CXX_FOUND AND AUVFORM_MPIRUN AND NOT AUVFORM_SANITIZE)
  target_compile_definitions(campaign_tests PRIVATE AUVFORM_TEST_MPIRUN="${AUVFORM_MPIRUN}")
endif()

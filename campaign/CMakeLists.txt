# Campaigns (docs/theory.md §8.10): the campaign file, one sample's scenario and
# analyses, the run of a shard with its incremental log, the merge, and the samples handed
# to MPI ranks through common/task_farm.
add_library(auvform_campaign STATIC campaign.cpp campaign_config.cpp campaign_results.cpp mpi_runner.cpp sample.cpp)
target_link_libraries(auvform_campaign PUBLIC auvform_run auvform_lyapunov auvform_verification
                      auvform_task_farm PRIVATE yaml-cpp)

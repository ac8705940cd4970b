# Campaigns (docs/theory.md §8.10, issue 17): the campaign file, one sample's scenario and
# analyses, the run of a shard with its incremental log, the merge, and MPI (only when CMake
# finds it: AUVFORM_HAVE_MPI).
add_library(auvform_campaign STATIC campaign.cpp campaign_config.cpp mpi_runner.cpp sample.cpp)
target_link_libraries(auvform_campaign PUBLIC auvform_scenario auvform_lyapunov auvform_verification
                      PRIVATE yaml-cpp)
if(MPI_CXX_FOUND)
  target_compile_definitions(auvform_campaign PRIVATE AUVFORM_HAVE_MPI=1)
  target_link_libraries(auvform_campaign PRIVATE MPI::MPI_CXX)
  message(STATUS "auvform: campaigns with MPI (${MPI_CXX_LIBRARY_NAMES})")
else()
  message(STATUS "auvform: campaigns without MPI (single process and --shard only)")
endif()

# auvform tune (docs/theory.md §8.8): gains the proof covers, by Ipopt with exact
# derivatives, over the scenario layer; re-verified by the CLI (app/cmd_tune.cpp).
add_library(auvform_tuning STATIC search.cpp tune.cpp)
target_link_libraries(auvform_tuning PUBLIC auvform_run auvform_verification auvform_ipopt
                      PRIVATE ${auvform_nlopt})

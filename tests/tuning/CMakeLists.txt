# auvform tune (docs/theory.md §8.8): a closed-form optimum, frozen parameters,
# infeasibility, re-verification of the tuned scenario, bad `tune:` sections, the CLI; the
# outer search (A0 as a constraint, the Pareto filter, --objective tracking, --sweep).
auvform_add_test(tuning_tests
  SOURCES search_test.cpp tune_test.cpp tune_report_test.cpp tune_agreement_test.cpp
  LIBS auvform_tuning)
add_dependencies(tuning_tests auvform)

# The scenario layer: the YAML loader and its errors, the shipped paper default.
auvform_add_test(scenario_tests
  SOURCES scenario_test.cpp paper_default_test.cpp
  LIBS auvform_scenario)

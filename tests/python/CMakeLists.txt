# The Python module's tests (pytest, tests/python/test_*.py) and one run of each example of
# examples/ with --quick (its PNG checked); only when the module is built.
if(NOT AUVFORM_BUILD_PYTHON)
  return()
endif()
# No __pycache__ in the source tree (tests/python, examples/).
set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "AUVFORM_BINARY=$<TARGET_FILE:auvform>" "MPLBACKEND=Agg"
    "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python_tests
         COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -s ${CMAKE_CURRENT_SOURCE_DIR})
# COST: ctest -j starts it first on a clean clone (no timings of an earlier run there), not
# last, where its ~35 s ran alone on one of the two cores at the end of the suite.
set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300 COST 35)
foreach(example gain_sweep ablation monte_carlo)
  add_test(NAME example_${example}
           COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_example.py
                   ${PROJECT_SOURCE_DIR}/examples/${example}.py ${example}.png)
  set_tests_properties(example_${example} PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 120)
endforeach()

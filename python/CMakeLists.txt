# The Python module auvform (README "Python"): the extension _auvform (pybind11) over the
# libraries the CLI uses, and the pure-Python package auvform that re-exports it. The
# package is assembled in build/python/auvform (PYTHONPATH=build/python; scripts/python).
if(NOT AUVFORM_BUILD_PYTHON)
  return()
endif()
pybind11_add_module(_auvform
  module.cpp
  bind_support.cpp
  bind_scenario.cpp
  bind_simulate.cpp
  bind_verify.cpp
  bind_adversary.cpp
  bind_tune.cpp
  scenario_edit.cpp
)
target_include_directories(_auvform PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_auvform PRIVATE auvform_stability_report auvform_run auvform_lyapunov
  auvform_verification auvform_adversary auvform_tuning auvform_campaign yaml-cpp)
set(auvform_python_dir ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(_auvform PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${auvform_python_dir}/auvform)
# The pure-Python part next to the extension (configure_file re-copies it when it changes).
file(GLOB auvform_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/auvform/*.py)
foreach(f ${auvform_python_sources})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${auvform_python_dir}/auvform/${name} COPYONLY)
endforeach()
# The interpreter the module is built for, read by scripts/python.
file(WRITE ${auvform_python_dir}/interpreter.txt "${PYTHON_EXECUTABLE}\n")

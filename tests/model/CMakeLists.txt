# Model and simulator tests (issue 2). Each file is its own executable so a failing
# property points at one concept.
foreach(name auv_dynamics energy simulator disturbance open_loop)
  auvform_add_test(model_${name}_test SOURCES ${name}_test.cpp LIBS auvform_controller)
endforeach()

# Model and simulator tests: dynamics, energy, simulator, disturbances, open loop.
auvform_add_test(model_tests
  SOURCES auv_dynamics_test.cpp energy_test.cpp simulator_test.cpp disturbance_test.cpp
          open_loop_test.cpp dynamics_derivatives_test.cpp
  LIBS auvform_controller)

add_library(auvform_controller
  open_loop.cpp
  reference.cpp
  formation_controller.cpp
  formation_controller_derivatives.cpp
)
target_link_libraries(auvform_controller PUBLIC auvform_model)

add_library(auvform_model
  ../common/interval.cpp
  ../common/interrupt.cpp
  disturbance.cpp
)
target_include_directories(auvform_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_model PUBLIC auvform_common)

# auvform_common: the scalar registry, the rigorous interval layer, the math shim, the
# verdict and Tribool types, Ctrl-C handling and atomic file writes. Depends on no other
# project folder (the bottom layer; scripts/check-layers).
find_package(Threads REQUIRED)
add_library(auvform_common STATIC
  atomic_file.cpp
  interrupt.cpp
  interval.cpp
)
target_include_directories(auvform_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_common PUBLIC Eigen3::Eigen Boost::boost Threads::Threads)

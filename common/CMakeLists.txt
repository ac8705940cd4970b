# auvform_common: the scalar registry, the rigorous interval layers (Boost and Arb), the math shim, the
# verdict and Tribool types, Ctrl-C handling, atomic file writes, SHA-256 (OpenSSL) and
# the build's version string. Depends on no other
# project folder (the bottom layer; scripts/check-layers).
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Version string with the git revision, checked on every build, rewritten only on change.
add_custom_target(auvform_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  VERBATIM)
add_library(auvform_common STATIC
  atomic_file.cpp
  interrupt.cpp
  interval.cpp
  arb_interval.cpp
  sha256.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
)
add_dependencies(auvform_common auvform_version_info)
target_link_libraries(auvform_common PRIVATE OpenSSL::Crypto)
target_include_directories(auvform_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_common PUBLIC Eigen3::Eigen Boost::boost Threads::Threads)
# Arb (Debian libflint-arb-dev): the checker's second arithmetic, arb_interval.cpp only.
find_path(AUVFORM_ARB_INCLUDE arb.h REQUIRED)
find_library(AUVFORM_ARB_LIB flint-arb REQUIRED)
find_library(AUVFORM_FLINT_LIB flint REQUIRED)
set_source_files_properties(arb_interval.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(auvform_common PRIVATE ${AUVFORM_ARB_INCLUDE})
target_link_libraries(auvform_common PRIVATE ${AUVFORM_ARB_LIB} ${AUVFORM_FLINT_LIB})
# The MPI task farm (task_farm.cpp): its own library so that only what farms links MPI.
add_library(auvform_task_farm STATIC task_farm.cpp)
target_link_libraries(auvform_task_farm PUBLIC auvform_common)
if(MPI_CXX_FOUND)
  target_compile_definitions(auvform_task_farm PRIVATE AUVFORM_HAVE_MPI=1)
  target_link_libraries(auvform_task_farm PRIVATE MPI::MPI_CXX)
  message(STATUS "auvform: task farm with MPI (${MPI_CXX_LIBRARY_NAMES})")
else()
  message(STATUS "auvform: task farm without MPI (single process and --shard only)")
endif()

cmake_minimum_required(VERSION 3.16)
project(auvform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Off by default: ./auvform builds the main job only; scripts/test turns both on.
option(AUVFORM_BUILD_TESTS "Build the Catch2/RapidCheck test suite" OFF)
option(AUVFORM_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(AUVFORM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AUVFORM_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
option(AUVFORM_PCH "Precompile the third-party headers once and reuse them in every target" ON)
option(AUVFORM_UNITY "Compile each library (and the CLI) as a few unity translation units" ON)
set(AUVFORM_UNITY_BATCH 8 CACHE STRING "Source files per unity translation unit (AUVFORM_UNITY)")
# The Python module auvform (python/, pybind11): on when Debian's pybind11-dev is found
# (scripts/packages.txt). The extension links the static libraries into a shared object, so
# every object is then compiled position-independent (the CLI too: one set of objects; no
# measurable cost to a simulation).
option(AUVFORM_BUILD_PYTHON "Build the Python module auvform (python/, pybind11)" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
# NLopt (Debian libnlopt-cxx-dev): the adversary's baselines and tune's outer search.
find_package(NLopt REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(auvform_nlopt NLopt::nlopt_cxx)
else()
  set(auvform_nlopt NLopt::nlopt)
endif()
# ADOL-C (Debian libadolc-dev): the adversary's reverse-mode gradient (adversary/reverse.cpp).
# Found by hand: its adolc.pc adds -lboost_system, a library Debian's Boost headers do not install.
find_path(ADOLC_INCLUDE_DIR adolc/adouble.h REQUIRED)
find_library(ADOLC_LIBRARY adolc REQUIRED)
add_library(auvform_adolc INTERFACE)
target_include_directories(auvform_adolc SYSTEM INTERFACE ${ADOLC_INCLUDE_DIR})
target_link_libraries(auvform_adolc INTERFACE ${ADOLC_LIBRARY})
# MPI (Debian libopenmpi-dev) for campaigns on several ranks (campaign/); optional.
find_package(MPI COMPONENTS CXX)
if(AUVFORM_BUILD_PYTHON)
  # Debian's interpreter, the one python3-numpy and python3-pytest are installed for (a
  # python3 of pyenv or a virtualenv earlier on PATH would lack them); -DPYTHON_EXECUTABLE=
  # picks another.
  if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for")
  endif()
  find_package(pybind11 CONFIG)
  if(pybind11_FOUND)
    # -fPIC on every target, the executables too: one flag for all, so the precompiled headers
    # (an object library's) match every target that reuses them (CMake's own PIC switch would
    # give executables -fPIE, and gcc then ignores the header).
    add_compile_options(-fPIC)
    message(STATUS "auvform: Python module with pybind11 ${pybind11_VERSION} for ${PYTHON_EXECUTABLE}")
  else()
    message(STATUS "auvform: no pybind11 (Debian pybind11-dev): the Python module is not built")
    set(AUVFORM_BUILD_PYTHON OFF)
  endif()
endif()

# docs/theory.md §9: interval code must be compiled with -frounding-math, otherwise g++ -O2 folds
# 1/10 to a point. Every translation unit may instantiate the interval scalar through the
# shared templates, so the flag is project-wide (it costs the double path very little).
add_compile_options(-frounding-math -Wall -Wextra -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O2)
endif()
# The sanitizer tree instruments the code under test: the libraries, the CLI and the Python
# module's sources (added per target below, once every target is defined). The test code
# itself (tests/) is compiled without instrumentation, which halves its build there; it links
# the sanitizer runtimes, so every call it makes into the project is checked.
set(AUVFORM_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
if(AUVFORM_SANITIZE)
  add_link_options(-fsanitize=address,undefined)
  # Eigen frees heap blocks by a different scheme when it sees AddressSanitizer
  # (__SANITIZE_ADDRESS__, Eigen/src/Core/util/Memory.h): the same scheme in every unit,
  # instrumented or not, so a matrix made in one and freed in another stays valid.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=0)
endif()
if(AUVFORM_BUILD_FUZZERS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_flags.cmake)  # coverage + sanitizers on every project target
endif()

# Precompiled headers (off for the fuzz tree, whose per-target clang flags make a shared PCH
# brittle): the standard, Eigen and Boost.Interval headers that nearly every translation unit
# includes, and a second one with nlohmann-json on top. Only third-party headers: a change to
# a project header never rebuilds them. They add no dependency: each is reused only by the
# targets that already link its libraries (below, after every target is defined).
if(AUVFORM_PCH AND NOT AUVFORM_BUILD_FUZZERS)
  set(AUVFORM_PCH_STD_HEADERS
    <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <functional> <limits> <memory>
    <optional> <sstream> <stdexcept> <string> <utility> <vector>)
  set(AUVFORM_PCH_NUMERIC_HEADERS ${AUVFORM_PCH_STD_HEADERS}
    <Eigen/Core> <unsupported/Eigen/AutoDiff> <boost/numeric/interval.hpp>)
  set(AUVFORM_PCH_HEADERS ${AUVFORM_PCH_NUMERIC_HEADERS} <nlohmann/json.hpp>)
  add_library(auvform_pch OBJECT common/pch.cpp)
  target_link_libraries(auvform_pch PRIVATE Eigen3::Eigen Boost::boost)
  target_precompile_headers(auvform_pch PRIVATE ${AUVFORM_PCH_NUMERIC_HEADERS})
  add_library(auvform_pch_json OBJECT common/pch.cpp)
  target_link_libraries(auvform_pch_json PRIVATE Eigen3::Eigen Boost::boost nlohmann_json::nlohmann_json)
  target_precompile_headers(auvform_pch_json PRIVATE ${AUVFORM_PCH_HEADERS})
  if(AUVFORM_SANITIZE)  # the same two, uninstrumented, for the test code
    add_library(auvform_pch_tests OBJECT common/pch.cpp)
    target_link_libraries(auvform_pch_tests PRIVATE Eigen3::Eigen Boost::boost)
    target_precompile_headers(auvform_pch_tests PRIVATE ${AUVFORM_PCH_NUMERIC_HEADERS})
    add_library(auvform_pch_json_tests OBJECT common/pch.cpp)
    target_link_libraries(auvform_pch_json_tests PRIVATE Eigen3::Eigen Boost::boost nlohmann_json::nlohmann_json)
    target_precompile_headers(auvform_pch_json_tests PRIVATE ${AUVFORM_PCH_HEADERS})
  endif()
endif()

# The layers, bottom up, in the order scripts/layers.txt writes them (scripts/check-layers
# checks every #include against the same file).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/layers.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/layers.txt auvform_layer_lines REGEX "^[a-z_]+:")
foreach(line ${auvform_layer_lines})
  string(REGEX REPLACE ":.*" "" folder "${line}")
  add_subdirectory(${folder})
endforeach()

if(AUVFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AUVFORM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AUVFORM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# A compiled project target reuses the precompiled header whose libraries it links (directly
# or through the public dependencies of what it links), so the header hides no missing
# dependency: -DAUVFORM_PCH=OFF builds the same tree. Not reused by the targets that must see
# their own macros before Eigen (the no-allocation test defines EIGEN_RUNTIME_NO_MALLOC), the
# Python module (Python.h comes first, and pybind11 compiles with flags of its own) and
# the CLI, which has its own header with CLI11 on top (app/CMakeLists.txt).
function(auvform_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    auvform_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
# The libraries target t links: its own LINK_LIBRARIES and, transitively, the
# INTERFACE_LINK_LIBRARIES of each (a private dependency, $<LINK_ONLY:...>, passes no headers on).
function(auvform_link_closure t out)
  get_target_property(queue ${t} LINK_LIBRARIES)
  if(NOT queue)
    set(queue "")
  endif()
  set(seen "")
  while(queue)
    list(POP_FRONT queue lib)
    if(lib IN_LIST seen OR lib MATCHES "^\\$<")
      continue()
    endif()
    list(APPEND seen ${lib})
    if(TARGET ${lib})
      get_target_property(next ${lib} INTERFACE_LINK_LIBRARIES)
      if(next)
        list(APPEND queue ${next})
      endif()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
if(TARGET auvform_pch)
  auvform_collect_targets(${CMAKE_CURRENT_SOURCE_DIR} all_targets)
  foreach(t ${all_targets})
    get_target_property(type ${t} TYPE)
    if(t MATCHES "^auvform_pch" OR t STREQUAL controller_no_malloc_test OR t STREQUAL auvform OR t STREQUAL _auvform)
      continue()
    endif()
    if(NOT type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      continue()
    endif()
    auvform_link_closure(${t} linked)
    if(NOT "Eigen3::Eigen" IN_LIST linked OR NOT "Boost::boost" IN_LIST linked)
      continue()
    endif()
    get_target_property(dir ${t} SOURCE_DIR)
    set(suffix "")
    if(AUVFORM_SANITIZE AND dir MATCHES "/tests(/|$)")
      set(suffix "_tests")
    endif()
    if("nlohmann_json::nlohmann_json" IN_LIST linked)
      target_precompile_headers(${t} REUSE_FROM auvform_pch_json${suffix})
    else()
      target_precompile_headers(${t} REUSE_FROM auvform_pch${suffix})
    endif()
  endforeach()
endif()

# The sanitizer flags on every compiled target outside tests/ (and on the precompiled
# headers those targets reuse).
if(AUVFORM_SANITIZE)
  auvform_collect_targets(${CMAKE_CURRENT_SOURCE_DIR} sanitized_targets)
  foreach(t ${sanitized_targets})
    get_target_property(type ${t} TYPE)
    get_target_property(dir ${t} SOURCE_DIR)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$"
       AND NOT dir MATCHES "/tests(/|$)" AND NOT t MATCHES "^auvform_pch.*_tests$")
      target_compile_options(${t} PRIVATE ${AUVFORM_SANITIZE_FLAGS})
    endif()
  endforeach()
endif()

# Unity builds: the libraries and the CLI compile a few sources per translation
# unit, so the headers each source shares (Eigen, Boost.Interval, nlohmann-json, the
# project's own) are parsed and their inline code generated once per batch instead of
# once per file. Sources therefore keep their file-local names distinct. Tests keep one
# executable per concept and are not merged. -DAUVFORM_UNITY=OFF compiles file by file.
if(AUVFORM_UNITY)
  auvform_collect_targets(${CMAKE_CURRENT_SOURCE_DIR} unity_targets)
  foreach(t ${unity_targets})
    get_target_property(type ${t} TYPE)
    get_target_property(dir ${t} SOURCE_DIR)
    if(type STREQUAL "STATIC_LIBRARY" OR t STREQUAL auvform)
      if(NOT dir MATCHES "/(tests|bench|fuzz)(/|$)")
        set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${AUVFORM_UNITY_BATCH})
      endif()
    endif()
  endforeach()
endif()

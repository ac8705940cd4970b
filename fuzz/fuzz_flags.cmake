# Included by the top-level CMakeLists.txt when AUVFORM_BUILD_FUZZERS is ON, before any
# target is defined. The fuzzers live in the sanitizer tree (scripts/test-sanitizers and
# scripts/test-fuzz share build-asan/): the option turns AUVFORM_SANITIZE on, and every
# project target the sanitizers instrument (the libraries, the CLI, the fuzzers; not the test
# code) is also compiled with libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link),
# so the fuzzers see the code they drive and the tests run the same objects. Outside a fuzzer
# the coverage hooks are the sanitizer runtime's empty defaults. Debian's yaml-cpp,
# nlohmann-json, Ipopt and NLopt are linked as they are (not instrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AUVFORM_BUILD_FUZZERS needs clang (libFuzzer, -fsanitize=fuzzer): configure "
                      "a separate build folder with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(AUVFORM_SANITIZE ON)
list(APPEND AUVFORM_SANITIZE_FLAGS -fsanitize=fuzzer-no-link)

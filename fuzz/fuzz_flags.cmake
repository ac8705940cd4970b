# Included by the top-level CMakeLists.txt when AUVFORM_BUILD_FUZZERS is ON, before
# any target is defined: every project library is compiled with libFuzzer's coverage
# instrumentation and with AddressSanitizer + UndefinedBehaviorSanitizer, so the fuzzers
# see the code they drive. Debian's yaml-cpp, nlohmann-json, Ipopt and NLopt are linked
# as they are (not instrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AUVFORM_BUILD_FUZZERS needs clang (libFuzzer, -fsanitize=fuzzer): configure "
                      "a separate build folder with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g1)
add_link_options(-fsanitize=address,undefined)

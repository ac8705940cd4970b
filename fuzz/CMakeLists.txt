# libFuzzer targets (clang only, option AUVFORM_BUILD_FUZZERS, flags in
# fuzz_flags.cmake). Each is run for a bounded time by scripts/test; a crash input found
# becomes a regression file in tests/reliability/corpus/.
#   fuzz_scenario     the scenario parser (LoadScenarioText)
#   fuzz_witness      the witness reader of `auvform replay` (ReadSidecar + ReadWitness)
#   fuzz_certificate  the certificate re-check of `auvform check-certificate`
function(auvform_add_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

auvform_add_fuzzer(fuzz_scenario scenario_fuzzer.cpp auvform_run)
auvform_add_fuzzer(fuzz_witness witness_fuzzer.cpp auvform_run auvform_adversary)
auvform_add_fuzzer(fuzz_certificate certificate_fuzzer.cpp auvform_run auvform_verification)

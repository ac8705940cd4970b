// libFuzzer target: the scenario parser (scenario/scenario.hpp, LoadScenarioText).
// The contract is in fuzz/scenario_target.hpp.
//
// Run: build-fuzz/fuzz/fuzz_scenario -dict=fuzz/scenario.dict CORPUS_DIR scenarios/
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/scenario_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto finding = auvform::fuzz::CheckScenarioInput(text)) auvform::fuzz::Fail(*finding);
  return 0;
}

// libFuzzer target: the witness reader of `auvform replay`. Input layout and
// contract: fuzz/witness_target.hpp.
//
// Seeds: AUVFORM_FUZZ_WRITE_SEEDS=DIR fuzz_witness writes valid inputs to DIR and exits.
#include <cstdint>
#include <cstdlib>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/witness_target.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string seeds = auvform::fuzz::SeedRequest();
  if (!seeds.empty()) {
    auvform::fuzz::WriteWitnessSeeds(seeds);
    std::exit(0);
  }
  auvform::fuzz::witness_detail::GetTarget(false);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  if (const auto finding = auvform::fuzz::CheckWitnessInput(input)) auvform::fuzz::Fail(*finding);
  return 0;
}

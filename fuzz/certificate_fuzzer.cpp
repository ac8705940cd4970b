// libFuzzer target: the certificate re-check of `auvform check-certificate`.
// Contract: fuzz/certificate_target.hpp.
//
// Seeds: AUVFORM_FUZZ_WRITE_SEEDS=DIR fuzz_certificate verifies the built-in scenario with
// a small budget, writes one certificate per obligation to DIR and exits.
#include <cstdint>
#include <cstdlib>

#include "fuzz/certificate_target.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string seeds = auvform::fuzz::SeedRequest();
  if (!seeds.empty()) {
    auvform::fuzz::WriteCertificateSeeds(seeds);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto finding = auvform::fuzz::CheckCertificateInput(text)) auvform::fuzz::Fail(*finding);
  return 0;
}

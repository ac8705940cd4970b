#pragma once
/// @file
/// The contract the certificate fuzzer checks (fuzz/certificate_fuzzer.cpp): the re-check
/// of `auvform check-certificate` (ParseCertificateText + CheckCertificate), shared with
/// the regression test of tests/reliability.
///
/// Text that is not JSON, or too large, too deep, with a too long string or a repeated key,
/// is a CertificateInputError with a one-line reason from ParseCertificateText (exit 2);
/// any other exception out of it is a finding. Any JSON value it accepts goes
/// through CheckCertificate, which never throws (verification/certificate.hpp): a document
/// that is no certificate, or an obligation entry of the wrong shape, sets `malformed` with
/// a reason (exit 2); a wrong claim is a rejection (exit 1). An exception out of
/// CheckCertificate or a malformed report without a reason is a finding.

#include <nlohmann/json.hpp>

#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "scenario/scenario.hpp"
#include "common/version.hpp"
#include "fuzz/fuzz_support.hpp"
#include "verification/certificate.hpp"
#include "verification/certificate_input.hpp"
#include "verification/inputs.hpp"

namespace auvform::fuzz {

/// Seeds larger than this are skipped (they would slow every mutation down).
inline constexpr std::size_t kMaxCertificateSeedBytes = 48 * 1024;

/// Verifies the built-in scenario with a small budget and writes one certificate per
/// obligation (the small ones; a whole certificate is megabytes) to `dir`.
inline void WriteCertificateSeeds(const std::string& dir) {
  const Scenario sc = LoadBuiltinScenario();
  const auto inputs = verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  verification::VerifyOptions options;
  options.budget_seconds = 6.0;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  const verification::CertificateMeta meta{sc.name, sc.hash, AuvformVersion(), "2000-01-01T00:00:00Z"};
  const nlohmann::json full = verification::MakeCertificate(result, meta);
  int written = 0;
  for (const nlohmann::json& obligation : full.at("obligations")) {
    nlohmann::json one = full;
    one["obligations"] = nlohmann::json::array({obligation});
    const std::string text = one.dump(1) + "\n";
    if (text.size() > kMaxCertificateSeedBytes) continue;
    WriteBytes(dir + "/certificate-" + obligation.at("id").get<std::string>() + ".json", text);
    ++written;
  }
  std::fprintf(stderr, "fuzz_certificate: wrote %d seed certificates to %s\n", written, dir.c_str());
}

/// What is wrong with how the checker treated `text`, or nullopt when the contract holds.
inline std::optional<std::string> CheckCertificateInput(std::string_view text) {
  nlohmann::json certificate;
  try {
    certificate = verification::ParseCertificateText(text);
  } catch (const verification::CertificateInputError& e) {
    const std::string why = e.what();
    if (why.empty() || why.find('\n') != std::string::npos) return "refused without a one-line reason: " + why;
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string("ParseCertificateText threw another exception: ") + e.what();
  }
  // Unbound and bound to the built-in scenario (check-certificate binds whenever it finds
  // the scenario): neither may throw.
  static const verification::VerificationInputs builtin = [] {
    const Scenario sc = LoadBuiltinScenario();
    return verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  }();
  for (const verification::VerificationInputs* bound : {static_cast<const verification::VerificationInputs*>(nullptr), &builtin}) {
    try {
      const verification::CheckReport report = verification::CheckCertificate(certificate, bound);
      if (report.malformed && report.problems.empty()) return "malformed without a reason";
      if (report.Accepted() && report.accepted.empty()) return "accepted without an obligation";
    } catch (const std::exception& e) {
      return std::string(bound ? "CheckCertificate (bound) threw: " : "CheckCertificate threw: ") + e.what();
    }
  }
  return std::nullopt;
}

}  // namespace auvform::fuzz

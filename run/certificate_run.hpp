#pragma once
/// @file
/// A scenario's certificate: what `auvform verify` writes (certificate.json, with the
/// scenario's text embedded) and what `auvform check-certificate` re-checks it against (the
/// scenario the certificate is bound to). Shared by the CLI and the Python module.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/run.hpp"

namespace auvform {

/// The verification inputs of a formation scenario: MakeVerificationInputs of its fleet,
/// formation and θ_max, with the adversary window's start T_h − T_w of its `adversary:`
/// settings (the defaults without the section) for O4's e_bound_window. verify, the checker
/// bound to a scenario, report, campaign, tune and Python all take their inputs from here.
verification::VerificationInputs ScenarioVerificationInputs(const Scenario& scenario);

/// certificate.json of a verify run on `scenario` (MakeCertificate with its name, hash, text,
/// this build's version and the time now).
nlohmann::json ScenarioCertificate(const Scenario& scenario, const verification::VerifyResult& result);

/// Reads and parses a certificate file strictly (verification/certificate_input.hpp). Throws
/// verification::CertificateInputError with one line: "PATH: <why it is refused>" or
/// "cannot read certificate 'PATH'".
nlohmann::json ReadCertificateFile(const std::string& path);

/// The scenario a certificate is bound to: `scenario_path` when given (its hash must be the
/// certificate's), else the text it embeds (checked against its hash), else the built-in
/// default when the hash is the default's. Empty with the one-line reason in `why` otherwise.
std::optional<Scenario> CertificateScenario(const nlohmann::json& certificate, const std::string& scenario_path,
                                            std::string* why);

/// CheckCertificate against the bound scenario's obligations (CertificateScenario); a
/// certificate that is not malformed but has no usable scenario is rejected with the first
/// problem "scenario: <why>". `threads`: as CheckCertificate's (the report does not depend on it).
verification::CheckReport CheckScenarioCertificate(const nlohmann::json& certificate,
                                                    const std::string& scenario_path, int threads = 1);

}  // namespace auvform

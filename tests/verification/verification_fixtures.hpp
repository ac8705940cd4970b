#pragma once
/// @file
/// Shared fixtures of the verification tests: the built-in default scenario's verification
/// inputs and its certificate, each computed once per test program.

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/obligations.hpp"

namespace auvform {
namespace verification {
namespace fixtures {

/// The verification inputs of the built-in default scenario.
inline const VerificationInputs& DefaultInputs() {
  static const VerificationInputs in = [] {
    const Scenario sc = LoadBuiltinScenario();
    return MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  }();
  return in;
}

/// `verify`'s certificate of the built-in default scenario (default options).
inline const nlohmann::json& DefaultCertificate() {
  static const nlohmann::json cert = [] {
    const Scenario sc = LoadBuiltinScenario();
    return MakeCertificate(RunAllObligations(DefaultInputs(), VerifyOptions{}),
                           {sc.name, sc.hash, "test", UtcTimestamp(), ""});  // no text: bound by hash
  }();
  return cert;
}

/// The obligation entry `id` of a certificate (throws when it has none).
inline nlohmann::json& Entry(nlohmann::json& cert, const std::string& id) {
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == id) return o;
  }
  throw std::runtime_error("no obligation " + id);
}

}  // namespace fixtures
}  // namespace verification
}  // namespace auvform

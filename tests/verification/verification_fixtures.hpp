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
#include "verification/obligations_o8.hpp"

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

/// O8's mild case: a straight line at 1 m/s, strong sway and heave damping (1000 kg/s), a
/// tight O4 level box (ē = r̄ = 0.02, so |ė_k| ≤ 0.028 m/s) and small disturbances (1 N). The
/// output point then moves forward at 0.96..1.04 m/s, and the first-order condition for a
/// box, d > 2 m11 U / L (docs/theory.md §6.10), holds with room: 1000 > 2 · 215 · 1.04 = 447.
inline O8Inputs MildO8Inputs() {
  O8Inputs in;
  in.L = 1.0;
  in.m11 = 215;
  in.m22 = 265;
  in.m33 = 265;
  in.d22 = 1000;
  in.d33 = 1000;
  in.d_bar_v = 1.0;
  in.d_bar_w = 1.0;
  in.theta_max = 1.4;
  in.reference = "line";
  in.reference_numbers = {1.0, 0.0, 0.0};
  in.lambda = {0.4, 0.4, 0.4};
  in.e_bar = 0.02;
  in.r_bar = 0.02;
  in.initial = {{0.0, 0.0, 0.0, 0.0}};
  return in;
}

}  // namespace fixtures
}  // namespace verification
}  // namespace auvform

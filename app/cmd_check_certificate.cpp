// auvform check-certificate FILE [--scenario PATH]: re-checks certificate.json without
// searching, bound to its scenario (the text it embeds, PATH, or the built-in default known
// by its hash): docs/theory.md §6.8.
// Exit 0: accepted · 1: rejected (reasons printed) · 2: not a readable certificate.
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "app/commands.hpp"
#include "common/one_line.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_error.hpp"
#include "common/sha256.hpp"
#include "verification/certificate.hpp"
#include "verification/inputs.hpp"

namespace auvform::cli {
namespace {

/// The scenario the certificate is bound to, or the reason there is none (one line).
std::optional<Scenario> BoundScenario(const nlohmann::json& cert, const std::string& scenario_path,
                                      std::string* why) {
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& s = cert.contains("scenario") && cert.at("scenario").is_object() ? cert.at("scenario") : none;
  const std::string hash = s.contains("sha256") && s.at("sha256").is_string() ? s.at("sha256").get<std::string>() : "";
  try {
    if (!scenario_path.empty()) {
      Scenario sc = LoadScenarioFile(scenario_path);
      if (sc.hash != hash) {
        *why = scenario_path + " has SHA-256 " + sc.hash + ", the certificate names " + (hash.empty() ? "none" : hash);
        return std::nullopt;
      }
      return sc;
    }
    if (s.contains("text") && s.at("text").is_string()) {
      const std::string text = s.at("text").get<std::string>();
      const std::string actual = Sha256Hex(text);
      if (actual != hash) {
        *why = "the embedded scenario text has SHA-256 " + actual + ", not the recorded " + hash +
               " (the text or the hash was edited)";
        return std::nullopt;
      }
      return LoadScenarioText(text, "certificate scenario");
    }
    Scenario builtin = LoadBuiltinScenario();
    if (builtin.hash == hash) return builtin;
    *why = "the certificate embeds no scenario text and its SHA-256 " + (hash.empty() ? std::string("(none)") : hash) +
           " is not the built-in default's; pass --scenario PATH";
  } catch (const ScenarioError& e) {
    *why = std::string("its scenario does not load: ") + e.what();
  }
  return std::nullopt;
}

int CheckCertificateFile(const std::string& path, const std::string& scenario_path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::cerr << "auvform: error: cannot read certificate '" << path << "'\n";
    return kExitBadInput;
  }
  std::stringstream text;
  text << file.rdbuf();
  nlohmann::json cert;
  try {
    cert = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    std::cerr << "auvform: error: " << path << " is not valid JSON: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::string why;
  const std::optional<Scenario> sc = cert.is_object() ? BoundScenario(cert, scenario_path, &why) : std::nullopt;
  std::optional<verification::VerificationInputs> inputs;
  if (sc && sc->controller != ControllerKind::kFormation) {
    why = "its scenario '" + sc->name + "' has no formation controller";
  } else if (sc) {
    inputs = verification::MakeVerificationInputs(sc->fleet, sc->formation, sc->integrator.theta_max);
  }
  verification::CheckReport report = verification::CheckCertificate(cert, inputs ? &*inputs : nullptr);
  if (!report.malformed && !inputs) {
    report.problems.insert(report.problems.begin(), "scenario: " + why);
  }
  // One line per obligation, whatever its (untrusted) id and values contain.
  for (const auto& id : report.accepted) std::cout << "ok        " << OneLine(id) << "\n";
  for (const auto& p : report.problems) std::cout << "REJECTED  " << OneLine(p) << "\n";
  if (report.malformed) {
    std::cerr << "auvform: error: " << path << " is malformed\n";
    return kExitBadInput;
  }
  if (!report.Accepted()) {
    std::cout << "certificate REJECTED (" << report.problems.size() << " problems)\n";
    return kExitError;
  }
  std::cout << "certificate accepted: " << report.accepted.size() << " obligations re-checked, "
            << report.boost_leaves << " leaf boxes in Boost.Interval and " << report.arb_leaves
            << " in Arb, " << report.boost_witnesses << " and " << report.arb_witnesses << " witnesses, "
            << report.boost_derived << " and " << report.arb_derived
            << " derived numbers (both must hold; docs/theory.md §9.7)\n";
  return kExitOk;
}

}  // namespace

void RegisterCheckCertificate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "check-certificate", "Re-check a certificate.json box by box (exit 0 accepted, 1 rejected, 2 malformed)");
  auto path = std::make_shared<std::string>();
  auto scenario = std::make_shared<std::string>();
  cmd->add_option("FILE", *path, "certificate.json written by 'auvform verify'")->required();
  cmd->add_option("--scenario", *scenario,
                  "the scenario file the certificate was made from (default: the text the certificate "
                  "embeds, or the built-in default when its hash matches); every obligation is "
                  "re-derived from it (docs/theory.md §6.8)");
  cmd->callback([path, scenario] {
    const int code = CheckCertificateFile(*path, *scenario);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli

#include "run/certificate_run.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/one_line.hpp"
#include "common/sha256.hpp"
#include "common/version.hpp"
#include "verification/certificate_input.hpp"
#include "verification/inputs.hpp"

namespace auvform {

verification::VerificationInputs ScenarioVerificationInputs(const Scenario& scenario) {
  verification::VerificationInputs in =
      verification::MakeVerificationInputs(scenario.fleet, scenario.formation, scenario.integrator.theta_max);
  verification::SetWindowStart(&in, scenario.adversary.horizon - scenario.adversary.window);
  return in;
}

nlohmann::json ScenarioCertificate(const Scenario& sc, const verification::VerifyResult& result) {
  const verification::CertificateMeta meta{sc.name, sc.hash, AuvformVersion(), verification::UtcTimestamp(),
                                           sc.text};
  return verification::MakeCertificate(result, meta);
}

nlohmann::json ReadCertificateFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {  // e.g. verify's --out folder
    const std::string inside = (std::filesystem::path(path) / "certificate.json").string();
    throw verification::CertificateInputError(
        path + ": is a directory, not a certificate file" +
        (std::filesystem::is_regular_file(inside, ec) ? " (verify --out wrote " + inside + ": pass that)" : ""));
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  const std::string oversized = ec ? "" : verification::OversizedCertificate(bytes);
  if (!oversized.empty()) throw verification::CertificateInputError(path + ": " + oversized);  // before reading it
  std::ifstream file(path, std::ios::binary);
  if (!file) throw verification::CertificateInputError("cannot read certificate '" + path + "'");
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(bytes));
  text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  try {
    return verification::ParseCertificateText(text);
  } catch (const verification::CertificateInputError& e) {
    throw verification::CertificateInputError(path + ": " + OneLine(e.what()));
  }
}

std::optional<Scenario> CertificateScenario(const nlohmann::json& cert, const std::string& scenario_path,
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

verification::CheckReport CheckScenarioCertificate(const nlohmann::json& cert, const std::string& scenario_path,
                                                    int threads) {
  std::string why;
  const std::optional<Scenario> sc = cert.is_object() ? CertificateScenario(cert, scenario_path, &why) : std::nullopt;
  std::optional<verification::VerificationInputs> inputs;
  if (sc && sc->controller != ControllerKind::kFormation) {
    why = "its scenario '" + sc->name + "' has no formation controller";
  } else if (sc) {
    inputs = ScenarioVerificationInputs(*sc);
  }
  verification::CheckReport report = verification::CheckCertificate(cert, inputs ? &*inputs : nullptr, threads);
  if (!report.malformed && !inputs) report.problems.insert(report.problems.begin(), "scenario: " + why);
  const bool named = cert.is_object() && cert.contains("scenario") && cert.at("scenario").is_object();
  const nlohmann::json name = sc && named ? cert.at("scenario").value("name", nlohmann::json()) : nlohmann::json();
  if (!report.malformed && sc && name != sc->name) {
    report.problems.insert(report.problems.begin(),
                           "scenario: its name " + name.dump() + " is not the bound scenario's \"" + sc->name + "\"");
  }
  return report;
}

}  // namespace auvform

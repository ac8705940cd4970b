// auvform check-certificate FILE [--scenario PATH]: re-checks certificate.json without
// searching, bound to its scenario (the text it embeds, PATH, or the built-in default known
// by its hash): docs/theory.md §6.8.
// Exit 0: accepted (also a partial certificate, said so) · 1: rejected (reasons printed) ·
// 2: not a readable certificate (one line; verification/certificate_input.hpp).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>

#include "app/commands.hpp"
#include "common/one_line.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_error.hpp"
#include "common/sha256.hpp"
#include "verification/certificate.hpp"
#include "verification/certificate_input.hpp"
#include "verification/inputs.hpp"

namespace auvform::cli {
namespace {

/// REJECTED and ok lines printed at most (a file of millions of wrong leaves or copied
/// obligations gives a short report: the first ones and a count). verify writes about 13
/// obligations per vehicle group.
constexpr std::size_t kMaxListedLines = 50;
constexpr std::size_t kMaxOkLines = 1000;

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

/// Reads and parses the file strictly (verification/certificate_input.hpp); nullopt after
/// printing the one line of why not.
std::optional<nlohmann::json> ReadCertificate(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  const std::string oversized = ec ? "" : verification::OversizedCertificate(bytes);
  if (!oversized.empty()) {  // refused before reading it
    std::cerr << "auvform: error: " << path << ": " << oversized << "\n";
    return std::nullopt;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::cerr << "auvform: error: cannot read certificate '" << path << "'\n";
    return std::nullopt;
  }
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(bytes));
  text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  try {
    return verification::ParseCertificateText(text);
  } catch (const verification::CertificateInputError& e) {
    std::cerr << "auvform: error: " << path << ": " << OneLine(e.what()) << "\n";
    return std::nullopt;
  }
}

/// At most `cap` of `lines`, each after `prefix`, then how many were left out.
void PrintCapped(const char* prefix, const std::vector<std::string>& lines, std::size_t cap) {
  for (std::size_t i = 0; i < lines.size() && i < cap; ++i) std::cout << prefix << OneLine(lines[i]) << "\n";
  if (lines.size() > cap) {
    std::cout << prefix << "... and " << lines.size() - cap << " more (the first " << cap << " are listed)\n";
  }
}

/// The verdict lines of a certificate that is not malformed; the exit code.
int PrintReport(const verification::CheckReport& report) {
  // One line per obligation, whatever its (untrusted) id and values contain.
  PrintCapped("ok        ", report.accepted, kMaxOkLines);
  PrintCapped("REJECTED  ", report.problems, kMaxListedLines);
  if (!report.Accepted()) {
    std::cout << "certificate REJECTED (" << report.problems.size() << " problems)\n";
    return kExitError;
  }
  std::cout << "certificate accepted" << (report.partial ? " as PARTIAL (verify was interrupted: it vouches only "
                                                           "for the obligations it holds)" : "")
            << ": " << report.accepted.size() << " obligations re-checked, "
            << report.boost_leaves << " leaf boxes in Boost.Interval and " << report.arb_leaves
            << " in Arb (of them " << report.undecided_leaves << " undecided, in both), " << report.boost_witnesses
            << " and " << report.arb_witnesses << " witnesses, " << report.boost_derived << " and "
            << report.arb_derived << " derived numbers (both must hold; docs/theory.md §9.7)\n";
  // Every other stored field is the one verify writes for this scenario (docs/theory.md §6.8).
  for (const std::string& field : report.not_vouched) std::cout << "not vouched for: " << OneLine(field) << "\n";
  if (!report.groups_not_rechecked.empty()) {
    std::string groups;
    for (const auto& g : report.groups_not_rechecked) groups += (groups.empty() ? "" : "; ") + g;
    std::cout << "not re-checked: the obligations of " << report.groups_not_rechecked.size()
              << " vehicle groups verify did not reach (groups_not_evaluated): " << OneLine(groups) << "\n";
  }
  return kExitOk;
}

int CheckCertificateFile(const std::string& path, const std::string& scenario_path) {
  const std::optional<nlohmann::json> read = ReadCertificate(path);
  if (!read) return kExitBadInput;
  const nlohmann::json& cert = *read;
  std::string why;
  const std::optional<Scenario> sc = cert.is_object() ? BoundScenario(cert, scenario_path, &why) : std::nullopt;
  std::optional<verification::VerificationInputs> inputs;
  if (sc && sc->controller != ControllerKind::kFormation) {
    why = "its scenario '" + sc->name + "' has no formation controller";
  } else if (sc) {
    inputs = verification::MakeVerificationInputs(sc->fleet, sc->formation, sc->integrator.theta_max);
  }
  verification::CheckReport report = verification::CheckCertificate(cert, inputs ? &*inputs : nullptr);
  if (report.malformed) {  // one line when there is one reason (every strict-input refusal)
    if (report.problems.size() == 1) {
      std::cerr << "auvform: error: " << path << " is malformed: " << OneLine(report.problems.front()) << "\n";
    } else {
      PrintCapped("REJECTED  ", report.problems, kMaxListedLines);
      std::cerr << "auvform: error: " << path << " is malformed (" << report.problems.size() << " problems)\n";
    }
    return kExitBadInput;
  }
  if (!inputs) report.problems.insert(report.problems.begin(), "scenario: " + why);
  const nlohmann::json name = sc ? cert.at("scenario").value("name", nlohmann::json()) : nlohmann::json();
  if (sc && name != sc->name) {
    report.problems.insert(report.problems.begin(), "scenario: its name " + name.dump() + " is not the bound scenario's \"" +
                                                        sc->name + "\"");
  }
  return PrintReport(report);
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

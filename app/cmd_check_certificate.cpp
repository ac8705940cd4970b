// auvform check-certificate FILE [--scenario PATH]: re-checks certificate.json without
// searching, bound to its scenario (the text it embeds, PATH, or the built-in default known
// by its hash): docs/theory.md §6.8.
// --threads N re-checks that many obligations at once.
// Exit 0: accepted (also a partial certificate, said so) · 1: rejected (reasons printed) ·
// 2: not a readable certificate (one line; verification/certificate_input.hpp).
#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.hpp"
#include "common/one_line.hpp"
#include "run/certificate_run.hpp"
#include "verification/certificate_input.hpp"

namespace auvform::cli {
namespace {

/// REJECTED and ok lines printed at most (a file of millions of wrong leaves or copied
/// obligations gives a short report: the first ones and a count). verify writes about 13
/// obligations per vehicle group.
constexpr std::size_t kMaxListedLines = 50;
constexpr std::size_t kMaxOkLines = 1000;

/// Reads and parses the file strictly (run/certificate_run.hpp); nullopt after printing the
/// one line of why not.
std::optional<nlohmann::json> ReadCertificate(const std::string& path) {
  try {
    return ReadCertificateFile(path);
  } catch (const verification::CertificateInputError& e) {
    std::cerr << "auvform: error: " << e.what() << "\n";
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

int CheckCertificateFile(const std::string& path, const std::string& scenario_path, int threads) {
  const std::optional<nlohmann::json> read = ReadCertificate(path);
  if (!read) return kExitBadInput;
  const verification::CheckReport report = CheckScenarioCertificate(*read, scenario_path, threads);
  if (report.malformed) {  // one line when there is one reason (every strict-input refusal)
    if (report.problems.size() == 1) {
      std::cerr << "auvform: error: " << path << " is malformed: " << OneLine(report.problems.front()) << "\n";
    } else {
      PrintCapped("REJECTED  ", report.problems, kMaxListedLines);
      std::cerr << "auvform: error: " << path << " is malformed (" << report.problems.size() << " problems)\n";
    }
    return kExitBadInput;
  }
  return PrintReport(report);
}

}  // namespace

void RegisterCheckCertificate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "check-certificate", "Re-check a certificate.json box by box (exit 0 accepted, 1 rejected, 2 malformed)");
  auto path = std::make_shared<std::string>();
  auto scenario = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(2);
  cmd->add_option("FILE", *path, "certificate.json written by 'auvform verify'")->required();
  cmd->add_option("--scenario", *scenario,
                  "the scenario file the certificate was made from (default: the text the certificate "
                  "embeds, or the built-in default when its hash matches); every obligation is "
                  "re-derived from it (docs/theory.md §6.8)");
  cmd->add_option("--threads", *threads,
                  "Threads that re-check obligations at once (as verify's --threads; the report does not "
                  "depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->callback([path, scenario, threads] {
    if (!OnRankZeroOnly("check-certificate")) return;
    const int code = CheckCertificateFile(*path, *scenario, *threads);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli

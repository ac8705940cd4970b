// auvform check-certificate FILE: re-checks certificate.json without searching.
// Exit 0: accepted · 1: rejected (reasons printed) · 2: not a readable certificate.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "common/one_line.hpp"
#include "verification/certificate.hpp"

namespace auvform::cli {
namespace {

int CheckCertificateFile(const std::string& path) {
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
  const verification::CheckReport report = verification::CheckCertificate(cert);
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
  std::cout << "certificate accepted: " << report.accepted.size() << " obligations re-checked\n";
  return kExitOk;
}

}  // namespace

void RegisterCheckCertificate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "check-certificate", "Re-check a certificate.json box by box (exit 0 accepted, 1 rejected, 2 malformed)");
  auto path = std::make_shared<std::string>();
  cmd->add_option("FILE", *path, "certificate.json written by 'auvform verify'")->required();
  cmd->callback([path] {
    const int code = CheckCertificateFile(*path);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli

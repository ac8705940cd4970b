#pragma once
/// @file
/// The contract the witness fuzzer checks (fuzz/witness_fuzzer.cpp): the reader of
/// `auvform replay` (adversary/witness.hpp, ReadSidecar + ReadWitness), shared
/// with the regression test of tests/reliability.
///
/// Input layout: byte 0 picks the problem (bit 0 clear: the built-in scenario's adversary
/// section; set: the same with initial_offset and parameter_perturbation searched, so the
/// sidecar's extra_variables are read too) and, with bit 1 set, replaces every "@HASH@" of
/// the sidecar by the scenario's SHA-256 (so saved inputs get past the hash check however
/// the scenario changes); then the sidecar JSON, a NUL byte and the CSV. Without a NUL the
/// rest is the CSV and the sidecar is a valid one.
/// Contract: a bad witness is rejected with a WitnessError whose message is one line
/// "FILE:LINE:COL: ..."; an accepted one gives p of the problem's size inside its bounds.
/// Any other exception is a finding.

#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "scenario/scenario.hpp"
#include "scenario/scenario_adversary.hpp"
#include "fuzz/fuzz_support.hpp"
#include "adversary/witness.hpp"

namespace auvform::fuzz {
namespace witness_detail {

struct Target {
  std::unique_ptr<adversary::AdversaryProblem> problem;
  std::string hash;
};

inline Target MakeTarget(bool extras) {
  const Scenario sc = LoadBuiltinScenario();
  adversary::AdversaryConfig config = AdversaryConfigOf(sc);
  if (extras) {
    config.initial_offset = 0.5;
    config.parameter_perturbation = 0.1;
  }
  Target t;
  t.problem = std::make_unique<adversary::AdversaryProblem>(sc.fleet, sc.formation, sc.integrator, config);
  t.hash = sc.hash;
  return t;
}

/// The two problems, built once (the plain one simulates the cached prefix).
inline const Target& GetTarget(bool extras) {
  static const Target plain = MakeTarget(false);
  static const Target with_extras = MakeTarget(true);
  return extras ? with_extras : plain;
}

/// The sidecar of p, with scenario_hash `hash`.
inline std::string SidecarText(const Target& t, const Eigen::VectorXd& p, const std::string& hash) {
  const adversary::WitnessInfo info{"paper_default", hash, "ipopt", 0.125};
  return adversary::WitnessSidecar(*t.problem, p, info).dump(2) + "\n";
}

inline constexpr const char* kHashPlaceholder = "@HASH@";

inline std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

inline std::optional<std::string> CheckAccepted(const adversary::AdversaryProblem& problem,
                                                const Eigen::VectorXd& p) {
  if (p.size() != problem.size()) return "ReadWitness accepted a p of the wrong size";
  const Eigen::VectorXd lo = problem.Lower(), hi = problem.Upper();
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    if (!(p[j] >= lo[j] && p[j] <= hi[j])) return "ReadWitness accepted a p outside the bounds";
  }
  return std::nullopt;
}

}  // namespace witness_detail

/// Valid inputs (three points of each problem's box), for the seed corpus.
inline void WriteWitnessSeeds(const std::string& dir) {
  int n = 0;
  for (bool extras : {false, true}) {
    const witness_detail::Target& t = witness_detail::GetTarget(extras);
    const Eigen::VectorXd lo = t.problem->Lower(), hi = t.problem->Upper();
    for (double s : {0.5, 0.0, 1.0}) {
      const Eigen::VectorXd p = lo + s * (hi - lo);
      const std::string body = witness_detail::SidecarText(t, p, witness_detail::kHashPlaceholder) +
                               std::string(1, '\0') + adversary::WitnessCsv(*t.problem, p);
      WriteBytes(dir + "/witness-" + std::to_string(n++), std::string(1, extras ? '\3' : '\2') + body);
    }
  }
}

/// What is wrong with how the reader treated `input`, or nullopt when the contract holds;
/// *accepted (if given) tells whether the reader accepted the witness.
inline std::optional<std::string> CheckWitnessInput(std::string_view input, bool* accepted = nullptr) {
  using namespace witness_detail;
  if (accepted) *accepted = false;
  if (input.empty()) return std::nullopt;
  const unsigned char flags = static_cast<unsigned char>(input[0]);
  const Target& target = GetTarget((flags & 1) != 0);
  const std::string_view rest = input.substr(1);
  const std::size_t nul = rest.find('\0');
  const std::string dir = ScratchDir();
  const std::string csv = dir + "/worst_disturbance.csv", side = dir + "/worst_disturbance.json";
  if (nul == std::string_view::npos) {
    const Eigen::VectorXd mid = 0.5 * (target.problem->Lower() + target.problem->Upper());
    WriteBytes(side, SidecarText(target, mid, target.hash));
    WriteBytes(csv, rest);
  } else {
    const std::string sidecar(rest.substr(0, nul));
    WriteBytes(side, (flags & 2) ? ReplaceAll(sidecar, kHashPlaceholder, target.hash) : sidecar);
    WriteBytes(csv, rest.substr(nul + 1));
  }
  try {
    const adversary::Sidecar sidecar = adversary::ReadSidecar(adversary::SidecarPath(csv), target.hash);
    const Eigen::VectorXd p = adversary::ReadWitness(*target.problem, csv, sidecar);
    if (accepted) *accepted = true;
    return CheckAccepted(*target.problem, p);
  } catch (const adversary::WitnessError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos) return "WitnessError is not one line: " + message;
    if (message.rfind(dir + "/worst_disturbance.", 0) != 0) {
      return "WitnessError does not start with the file name: " + message;
    }
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string("the witness reader threw a non-WitnessError: ") + e.what();
  }
}

}  // namespace auvform::fuzz

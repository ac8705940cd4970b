#pragma once
/// @file
/// The replayable witness of the search (theory §7): worst_disturbance.csv holds, for each
/// knot time t = start + jΔt_k, the control point of every selected vehicle and channel
///   t[s],leader.u[N],follower1.u[N],...
/// (17 significant digits, so the values round-trip exactly; the signal between knots is
/// the linear interpolation), and the JSON sidecar worst_disturbance.json the grid, the
/// objective, J, the scenario hash and any initial-offset / parameter variables. Replay
/// rejects a malformed or mismatched witness with one line "FILE:LINE:COL: ...".

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "common/one_line.hpp"
#include "adversary/problem.hpp"

namespace auvform {
namespace adversary {

/// A malformed or mismatched witness: what() is one line "FILE:LINE:COL: message" (the
/// control characters of quoted values are escaped, common/one_line.hpp).
class WitnessError : public std::runtime_error {
 public:
  explicit WitnessError(const std::string& message) : std::runtime_error(OneLine(message)) {}
};

/// "DIR/name.csv" → "DIR/name.json".
std::string SidecarPath(const std::string& csv_path);

/// The CSV header names: "t[s]" then "<vehicle>.<channel>[<unit>]" per selected channel.
std::vector<std::string> WitnessColumns(const AdversaryProblem& problem);
std::string WitnessCsv(const AdversaryProblem& problem, const Eigen::VectorXd& p);

struct WitnessInfo {
  std::string scenario;       ///< scenario name
  std::string scenario_hash;  ///< SHA-256 of the scenario file
  std::string optimizer;      ///< the method that found it
  double J{0.0};              ///< [m²]
};
nlohmann::ordered_json WitnessSidecar(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                                      const WitnessInfo& info);

/// The sidecar as read back: the objective to rebuild the problem with, and J.
struct Sidecar {
  WitnessInfo info;
  ObjectiveKind objective{ObjectiveKind::kMean};
  int peak_exponent{8};
  nlohmann::json json;
};
/// Reads `path`, checks its format and that it belongs to the scenario with
/// `scenario_hash`. Throws WitnessError.
Sidecar ReadSidecar(const std::string& path, const std::string& scenario_hash);

/// Reads the CSV and the sidecar's extra variables into p for `problem` (whose grid and
/// bounds it must match: columns, knot times, horizon, |p| ≤ d̄). Throws WitnessError.
Eigen::VectorXd ReadWitness(const AdversaryProblem& problem, const std::string& csv_path,
                            const Sidecar& sidecar);

}  // namespace adversary
}  // namespace auvform

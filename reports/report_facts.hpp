#pragma once
/// @file
/// What the report states, derived from its data: the verdict rows of O1–O7, the
/// ultimate bound to draw, the theorem's bounds against what simulation and the adversary
/// found (tightness), and the assumptions measured on the run.

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

#include "reports/report_model.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace report {

/// "PROVED", "REFUTED", "INCONCLUSIVE", "NOT REFUTED" (theory §6) or "NOT RUN" (the stage
/// is missing).
inline constexpr const char* kNotRun = "NOT RUN";

struct VerdictRow {
  std::string group;       ///< "O1" … "O8"
  std::string id;          ///< "O3.tau_u", "O5.envelope"
  std::string verdict;
  bool sampled{false};     ///< measured on this run, not proved for all runs
  std::string given;       ///< "given A_NN, A0" when a PROVED rests on ASSUMED hypotheses
  double margin{0.0};      ///< NaN when there is none
  std::string margin_unit;
  std::string method, arithmetic, hypothesis, statement;
  double seconds{0.0};
  std::string reason;      ///< INCONCLUSIVE / NOT RUN: why; REFUTED: what the witness shows
  nlohmann::json witness;  ///< null, or the refuting point
  std::string replay;      ///< REFUTED: the command that replays the witness
};

/// The row's verdict in the one display form of every command (common/verdict.hpp
/// VerdictDisplay: "NOT REFUTED (sampled)", bare INCONCLUSIVE), then what a PROVED assumes
/// ("PROVED given A_NN"); "NOT RUN" for a missing stage.
std::string VerdictWords(const VerdictRow& row);
/// Whether the row's reason is shown next to its verdict: every INCONCLUSIVE and NOT RUN
/// (its reason is never empty), and a REFUTED's witness summary.
bool ShowsReason(const VerdictRow& row);

struct GroupVerdict {
  std::string group, title, verdict;  ///< verdict: worst over the group's rows
  int rows{0};
};

/// The full run's refutation of A_NN with A_rho's budget, in the words `auvform lyapunov`
/// prints it ("A_NN with A_rho's budget REFUTED by the run ...: at t = ... s VEHICLE has
/// ||F_free|| = ... N > ... N + ... N"); "" without the monitor or when no sample refutes it.
std::string RunBudgetRefutation(const ReportData& data);
/// Whether a certified obligation states A_NN (O4.nn_budget) or rests on it (O4's bound):
/// a PROVED of it is not shown as holding where the run refutes A_NN.
bool RestsOnNn(const verification::StoredObligation& o);

/// Every obligation row in the order O1 … O7; O4 holds, after O4.nn_budget, the run's
/// sampled budget test (O4.nn_budget.run).
std::vector<VerdictRow> CollectVerdicts(const ReportData& data);
/// One line per group O1 … O7 (REFUTED > INCONCLUSIVE > NOT RUN > NOT REFUTED > PROVED).
std::vector<GroupVerdict> SummariseGroups(const std::vector<VerdictRow>& rows);
/// The description of group "O3" etc.
std::string GroupTitle(const std::string& group);

/// O4's ultimate error bound (upper ends of the certified e_∞), if it exists.
struct UltimateBound {
  bool available{false};
  Eigen::Vector3d e_inf{Eigen::Vector3d::Zero()};  ///< [m]
  double error_norm{0.0};                          ///< ‖e_∞‖₂ [m]
  std::string reason;                              ///< why not, when unavailable
};
UltimateBound FindUltimateBound(const ReportData& data);

/// A bound of the theory against the value measured or searched.
struct TightnessRow {
  std::string quantity;
  std::string bound;     ///< the bound's value with unit, or why there is none
  std::string found;     ///< the measured / searched value with unit
  double ratio{0.0};     ///< found / bound; NaN without a bound
  std::string source;    ///< where the two numbers come from
  /// A run beyond a bound whose hypotheses are all PROVED: a bug of the tool (shown in red).
  bool bug{false};
};

/// How a window bound and the largest error found in the same window meet.
enum class MeetingKind {
  kNoBound,       ///< some O4 states no e_bound_window (no level, or no window)
  kCertified,     ///< every O4 PROVED, found ≤ bound
  kConditional,   ///< a bound exists but O4 is not PROVED, found ≤ bound
  kContradicted,  ///< found > bound, O4 not PROVED: a hypothesis fails on this run
  kBug            ///< found > bound with every O4 PROVED: the tool is wrong somewhere
};

/// O4's e_bound_window (the largest over the groups) against the largest max_i ‖e_i‖ found.
struct WindowMeeting {
  MeetingKind kind{MeetingKind::kNoBound};
  double bound{0.0};       ///< [m], when a bound exists
  double found{0.0};       ///< [m]
  std::string text;        ///< the bound column: value and status, or why there is none
};
/// Classifies `found` [m] against the e_bound_window claims of the O4 obligations `o4s`.
WindowMeeting MeetWindowBound(const std::vector<verification::StoredObligation>& o4s, double found);
/// The "Bounds vs findings" row of max_i ‖e_i‖ over the adversary window (the worst case found)
/// against O4's e_bound_window; `bug` when every O4 is PROVED and the worst case exceeds it.
TightnessRow CollectWindowTightness(const ReportData& data);
std::vector<TightnessRow> CollectTightness(const ReportData& data);

/// One assumption measured on the run (theory §2 A0, §5 H_sat and the NN assumptions).
struct AssumptionRow {
  std::string vehicle, assumption, measured, required;
  /// "NOT REFUTED (sampled)", "REFUTED (sampled)" (common/verdict.hpp) or "measured" (no
  /// requirement to compare with).
  std::string status;
};
std::vector<AssumptionRow> CollectAssumptions(const ReportData& data);

/// The obligations of the certificate with the given recipe (verification::recipe), in order.
std::vector<verification::StoredObligation> CertificateObligations(const ReportData& data,
                                                                   const std::string& recipe);

/// The commands of the report's reproduction notes, e.g. "./auvform verify SCENARIO".
std::string Command(const ReportData& data, const std::string& subcommand,
                    const std::string& extra = "");
/// DIR/relative, with DIR as the user gave it.
std::string OutputPath(const ReportData& data, const std::string& relative);

}  // namespace report
}  // namespace auvform

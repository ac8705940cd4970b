#pragma once
/// @file
/// `auvform adversary`'s outputs and `auvform replay`'s check (docs/theory.md §7, O6): the
/// files a finished or an interrupted worst-case search writes, its progress line, and the
/// re-simulation of a witness. Shared by the CLI and the Python module.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "adversary/o6.hpp"
#include "adversary/problem.hpp"
#include "adversary/report.hpp"
#include "adversary/search.hpp"
#include "scenario/scenario.hpp"

namespace auvform {

/// O4's e_bound_window for the search's window against the witness's largest ‖e_i‖ there.
struct WindowBoundMeeting {
  double window_start{0.0}, horizon{0.0};  ///< the window [s]
  double found{0.0};                       ///< max_i ‖e_i‖ of the witness over the window [m]
  bool has_bound{false};                   ///< every group's O4 derives a window bound
  double bound{0.0};                       ///< the largest over the groups [m]
  /// O4's own verdict before its hypotheses, of every group PROVED: the bound is then the
  /// theorem's for these gains; `verify` decides the hypotheses it rests on.
  bool derivation_proved{false};
  std::string reason;                      ///< why there is no bound, when none
  nlohmann::ordered_json ToJson() const;   ///< adversary.json's "window_bound"
};

/// The meeting of a finished search on `scenario` (O4 derived with the problem's window).
WindowBoundMeeting MeetAdversaryWindow(const Scenario& scenario, const adversary::AdversaryProblem& problem,
                                       const adversary::WitnessRun& witness);

/// The witness run and O6 of a finished search.
struct AdversaryOutcome {
  adversary::WitnessRun witness;  ///< the best point re-simulated
  adversary::O6Result o6;         ///< obligation O6 on it
  WindowBoundMeeting window;      ///< O4's window bound against the witness
};

/// The settings of a search with `config`'s starts, budget, seed, iterations and gradient
/// check (off also when `gradient_check` is false), over `optimizers`; Ipopt's logs go to
/// DIR/.ipopt-start-K.log (none when DIR is empty).
adversary::SearchSettings AdversarySettings(const adversary::AdversaryConfig& config,
                                            std::vector<adversary::Optimizer> optimizers, bool gradient_check,
                                            const std::string& dir);

/// adversary.json's origin fields for `scenario` (file names worst_disturbance.csv/.json).
adversary::ReportContext AdversaryContext(const Scenario& scenario);

/// adversary.json of a finished search: AdversaryJson with the outcome's `window_bound`.
nlohmann::ordered_json FinishedAdversaryJson(const Scenario& scenario, const adversary::AdversaryProblem& problem,
                                             const adversary::SearchSettings& settings,
                                             const adversary::SearchReport& report, const AdversaryOutcome& outcome);

/// Runs the witness and O6 of a finished search and writes DIR/worst_disturbance.csv, its
/// .json sidecar, DIR/ipopt.log (when Ipopt logged) and DIR/adversary.json atomically; DIR
/// empty: writes nothing.
AdversaryOutcome FinishAdversary(const std::string& dir, const Scenario& scenario,
                                 const adversary::AdversaryProblem& problem,
                                 const adversary::SearchSettings& settings, const adversary::SearchReport& report);

/// A search stopped by Ctrl-C: the best point so far becomes the witness (its J was
/// evaluated, so replay reproduces it), without the witness run and O6; adversary.json is
/// marked "partial": true, "interrupted": true. Removes the Ipopt logs left open.
void WriteInterruptedAdversary(const std::string& dir, const Scenario& scenario,
                               const adversary::AdversaryProblem& problem,
                               const adversary::SearchSettings& settings, const adversary::SearchReport& report);

/// "adversary: ipopt start 2/4, best J = 0.22 m^2, 31 s elapsed, ETA 90 s" on stderr:
/// rewritten in place on a terminal, one line per phase or start otherwise.
class AdversaryProgressPrinter {
 public:
  /// `tty`: stderr is a terminal.
  explicit AdversaryProgressPrinter(bool tty) : tty_(tty) {}
  ~AdversaryProgressPrinter() { Finish(); }
  /// Clears the in-place line before other output.
  void Finish();
  /// Prints `p` (off a terminal only when the phase or start changed).
  void operator()(const adversary::Progress& p);

 private:
  bool tty_;
  bool shown_{false};
  std::string last_;
};

/// Relative tolerance of a replayed J.
inline constexpr double kReplayTolerance = 1e-9;

/// A witness re-simulated (`auvform replay`).
struct ReplayOutcome {
  adversary::ObjectiveKind objective{};  ///< the J it was found for (from the sidecar)
  double J{0.0};                     ///< replayed [m²]
  double recorded{0.0};              ///< the sidecar's [m²]
  double relative{0.0};              ///< |J - recorded| / |recorded|
  bool reproduced{false};            ///< relative <= kReplayTolerance
  adversary::WitnessRun run;         ///< the replayed run
};

/// Reads DISTURBANCE.csv and its sidecar for `scenario` and re-simulates it; throws
/// adversary::WitnessError for a witness that does not fit the scenario or cannot be read.
ReplayOutcome ReplayWitness(const Scenario& scenario, const std::string& csv_path);

}  // namespace auvform

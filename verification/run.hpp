#pragma once
/// @file
/// Runs every obligation of theory §6 handled here (O1–O4, O7) on a scenario's inputs.

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "common/task_farm.hpp"
#include "verification/inputs.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

/// Budget and threads of `auvform verify`.
struct VerifyOptions {
  double budget_seconds{60.0};  ///< total wall-time budget shared by the searches [s]
  /// Worker threads of each branch-and-bound search.
  int threads{2};
  /// How the tasks run: task 0 is O1's general lemmas, task g + 1 vehicle group g. Empty:
  /// one after the other in this process. Under mpirun the CLI gives its session's
  /// mpi::Session::FarmMap(), which hands tasks to ranks; every rank serves VerifyTask. The certificate is the same
  /// either way (the verdicts of a search do not depend on who runs it, only a budget that
  /// runs out does).
  mpi::TaskMap map;
};

/// Every obligation that was run, with the total time.
struct VerifyResult {
  /// The obligations, in the order they ran.
  std::vector<Obligation> obligations;
  /// Total wall time [s].
  double seconds{0.0};
  /// Vehicle groups whose obligations were not run because Ctrl-C arrived first (the
  /// searches already started end at once with their boxes undecided); their vehicles.
  std::vector<std::string> groups_not_evaluated;
  /// Ctrl-C arrived before the run ended (searches cut short, groups left out): partial.
  bool interrupted{false};
};

/// O2 and O3 per vehicle group, O4 (hypothesis from O3), O7, then O1 with the sector box
/// of the first group: the semi-global level box of O4 when it exists, else O7's box B.
VerifyResult RunAllObligations(const VerificationInputs& in, const VerifyOptions& options);

/// Task k of RunAllObligations (see VerifyOptions::map) as text: the obligations as
/// TransferJson, before their hypotheses are derived (that happens in order on rank 0).
/// The budget's deadline counts from the first task the function runs.
mpi::Task VerifyTask(const VerificationInputs& in, const VerifyOptions& options);

/// The name of a vehicle group in "groups_not_evaluated": its tag, or "vehicles 0,1,…".
std::string GroupName(const VehicleGroup& group);

/// The obligations RunAllObligations produces for `in`, in the same order, described
/// without their searches (verification/obligations.hpp Describe*): what check-certificate
/// compares a certificate with (docs/theory.md §6.8). `verdict_of(id)` gives the verdict of
/// an earlier obligation where the order or the inputs depend on it (O3's verdicts enter
/// O4's inputs, O4's the O1 sector box), and `claims_of(id)` its claims (O8's box enters
/// O4.nn_budget's Omega; unset: null claims); groups named in `skipped` are left out (a
/// certificate cut short by Ctrl-C).
std::vector<Obligation> DescribeAllObligations(
    const VerificationInputs& in, const std::function<Verdict(const std::string&)>& verdict_of,
    const std::set<std::string>& skipped = {},
    const std::function<nlohmann::json(const std::string&)>& claims_of = {});

}  // namespace verification
}  // namespace auvform

#pragma once
/// @file
/// Runs every obligation of theory §6 handled here (O1–O4, O7) on a scenario's inputs.

#include <string>
#include <vector>

#include "verification/inputs.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

/// Budget and threads of `auvform verify`.
struct VerifyOptions {
  double budget_seconds{60.0};  ///< total wall-time budget shared by the searches [s]
  /// Worker threads of each branch-and-bound search.
  int threads{2};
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
};

/// O2 and O3 per vehicle group, O4 (hypothesis from O3), O7, then O1 with the sector box
/// of the first group: the semi-global level box of O4 when it exists, else O7's box B.
VerifyResult RunAllObligations(const VerificationInputs& in, const VerifyOptions& options);

}  // namespace verification
}  // namespace auvform

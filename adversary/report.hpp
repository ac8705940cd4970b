#pragma once
/// @file
/// adversary.json: the comparison table of theory §7 at equal measured budget,
/// the Ipopt starts, the gradient check and cost, the witness run and obligation O6; and
/// the same table as text for the terminal.

#include <nlohmann/json.hpp>

#include <string>

#include "adversary/o6.hpp"
#include "adversary/search.hpp"

namespace auvform {
namespace adversary {

struct ReportContext {
  std::string scenario;       ///< name
  std::string scenario_file;  ///< as given
  std::string scenario_hash;
  std::string version;
  std::string witness_csv;    ///< file names as written
  std::string witness_json;
};

nlohmann::ordered_json AdversaryJson(const AdversaryProblem& problem, const SearchSettings& settings,
                                     const SearchReport& report, const WitnessRun& witness,
                                     const O6Result& o6, const ReportContext& context);

/// The comparison table: method, best J, J / random, simulations, evaluations, wall time.
std::string FormatComparisonTable(const SearchReport& report);

/// What the table does not show about the start every method shares (the scenario's own
/// disturbance), one line each: a method that did not improve on its start (and whether its
/// budget ended inside its initial sample), the scenario's disturbance outside the search's
/// class, and a worst case `witness_J` below the scenario's own J. Empty when none applies.
std::string FormatStartNotes(const AdversaryProblem& problem, const SearchReport& report, double witness_J);

}  // namespace adversary
}  // namespace auvform

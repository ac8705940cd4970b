#pragma once
/// @file
/// `auvform tune` as a pipeline (docs/theory.md §8.8–8.9, README "auvform tune"): the six
/// stages from a typed request to the typed tune.json (tuning/tune_report.hpp). The CLI
/// (app/cmd_tune.cpp) parses the options, calls RunTunePipeline and prints the report.
///
/// Stages, each with a progress line on stderr: [1/6] the fitted ‖W*‖_F on a monitored run
/// of the scenario; [2/6] the certified solve; [3/6] the A0 check of its point and the outer
/// search (and --sweep); [4/6] `verify` on tuned.yaml; [5/6] its run with the Lyapunov
/// monitor; [6/6] the budgeted adversary. It writes DIR/tune.json always, DIR/tuned.yaml and
/// DIR/certificate.json when a configuration exists, DIR/pareto.svg through `draw_pareto`.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "tuning/tune_report.hpp"

namespace auvform {
namespace tuning {

/// What `auvform tune` was asked.
struct TuneRequest {
  Scenario scenario;                  ///< the scenario to tune (a formation scenario)
  std::optional<std::uint64_t> seed;  ///< --seed, applied to tuned.yaml as to the scenario
  std::string out_dir{"out/tune"};    ///< an existing, writable directory
  std::string objective{"certified"};  ///< "certified" or "tracking"
  int sweep{0};                       ///< weightings of --sweep (0: none)
  int evaluations{60};                ///< outer-search evaluations per minimisation
  std::vector<std::string> marks;     ///< scenario files marked on the Pareto figure
  double verify_budget{60.0};         ///< [s]
  double adversary_budget{20.0};      ///< wall-time cap [s]; 0: skip
  int adversary_iterations{10};
  bool w_star_floor{false};           ///< W_M ≥ (1 + margin) the fitted ‖W*‖_F
  /// Draws the Pareto figure of the report (with --sweep) and returns its path; throws when
  /// it cannot (the reason is recorded in tune.json). Empty: no figure.
  std::function<std::string(const TuneReport&)> draw_pareto;
};

/// A request the pipeline cannot run (not a formation scenario, vehicles that differ, a
/// --w-star-floor without a fitted W*): the user's to fix.
struct TuneInputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Runs `auvform tune` and returns what it wrote to DIR/tune.json. Throws TuneInputError
/// for a request it cannot run; other errors (a failed write, Ctrl-C) propagate.
TuneReport RunTunePipeline(const TuneRequest& request);

/// Why tune cannot search this scenario (a declared model-uncertainty class, which the
/// certificate does not cover, or the nominal-model compensation, whose obligations its
/// search does not read), or empty. RunTunePipeline throws TuneInputError with it.
std::string TuneUncoveredBy(const Scenario& scenario);

}  // namespace tuning
}  // namespace auvform

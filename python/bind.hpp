#pragma once
/// @file
/// The pieces of the Python module _auvform (python/module.cpp) shared by its binding files:
/// each Bind* adds one part of the API, and LongCall runs library work with the GIL released
/// and Ctrl-C turned into the library's interrupt request.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace auvform::python {

namespace py = pybind11;

/// auvform.Scenario, ScenarioError (python/bind_scenario.cpp).
void BindScenario(py::module_& m);
/// auvform.simulate, SimulationResult, lyapunov (python/bind_simulate.cpp).
void BindSimulate(py::module_& m);
/// auvform.verify, Certificate, check_certificate (python/bind_verify.cpp).
void BindVerify(py::module_& m);
/// auvform.adversary, replay (python/bind_adversary.cpp).
void BindAdversary(py::module_& m);
/// auvform.tune, campaign (python/bind_tune.cpp).
void BindTuneCampaign(py::module_& m);

/// The scenario a function was given: a Scenario, a path (str or os.PathLike) of a scenario
/// file, or None for the built-in default.
std::shared_ptr<const Scenario> ScenarioArgument(const py::object& scenario);

/// `value` when it is one of `names`; otherwise throws ValueError "WHAT 'value' is unknown;
/// did you mean 'nearest'? (expected one of: ...)" (common/nearest_name.hpp).
std::string CheckName(const std::string& what, const std::string& value,
                             const std::vector<std::string>& names);

/// An existing, writable output directory (created if missing), as the CLI's --out.
std::string OutputDirectory(const py::object& out_dir);

/// A JSON document as Python objects (dict, list, ...), through the json module.
py::object JsonToPython(const std::string& json_text);

/// Scope of a long library call made with the GIL held: releases the GIL, and while it lasts
/// SIGINT sets the library's interrupt flag (common/interrupt.hpp) instead of Python's, so
/// the simulator and the searches stop as they do for the CLI. Nested and concurrent scopes
/// (several threads) share one handler; the last one out restores Python's and clears the
/// flag. RaiseIfInterrupted, called with the GIL held again, raises KeyboardInterrupt.
class LongCall {
 public:
  /// Raises a KeyboardInterrupt that was already pending, then installs the handler.
  LongCall();
  ~LongCall();
  LongCall(const LongCall&) = delete;
  LongCall& operator=(const LongCall&) = delete;

  /// Runs `work` without the GIL.
  template <class Work>
  auto Run(Work&& work) {
    py::gil_scoped_release release;
    return work();
  }
  /// Whether Ctrl-C arrived during the scope so far.
  bool Interrupted() const;
};

/// Raises KeyboardInterrupt with `message` (the library's outputs, if any, are written).
[[noreturn]] void RaiseKeyboardInterrupt(const std::string& message);

}  // namespace auvform::python

// auvform.adversary / AdversaryResult and auvform.replay / ReplayResult (python/bind.hpp).
#include <unistd.h>

#include <sstream>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "adversary/witness.hpp"
#include "python/bind.hpp"
#include "run/adversary_run.hpp"
#include "scenario/scenario_adversary.hpp"

namespace auvform::python {
namespace {

using namespace auvform::adversary;

const std::vector<Optimizer> kOptimizers{Optimizer::kIpopt, Optimizer::kRandom, Optimizer::kNelderMead,
                                         Optimizer::kCrs2, Optimizer::kEsch, Optimizer::kIsres};

/// The searches named (a list of names, or "all"); unknown names name the nearest one.
std::vector<Optimizer> Optimizers(const std::vector<std::string>& names) {
  if (names.size() == 1 && names[0] == "all") return SearchSettings{}.optimizers;
  std::vector<std::string> known;
  for (Optimizer o : kOptimizers) known.push_back(OptimizerName(o));
  std::vector<Optimizer> out;
  for (const std::string& name : names) {
    const std::string n = CheckName("optimizer", name, known);
    for (Optimizer o : kOptimizers) {
      if (n == OptimizerName(o) && std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
    }
  }
  return out;
}

/// A witness of `auvform adversary`: the search, its best point and the files' content.
struct AdversaryResult {
  SearchReport report;
  AdversaryOutcome outcome;
  std::vector<std::string> columns;  ///< worst_disturbance.csv's header
  std::vector<double> rows;          ///< its rows, row-major
  std::string json;                  ///< adversary.json
};

/// worst_disturbance.csv as its header and numbers.
void ParseCsv(const std::string& csv, AdversaryResult* r) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) r->columns.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    while (std::getline(row, cell, ',')) r->rows.push_back(std::stod(cell));
  }
}

struct AdversaryArgs {
  std::optional<int> starts;
  std::optional<int> max_iter;
  std::optional<double> time_limit;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> objective;
  std::vector<std::string> optimizers;
  bool gradient_check{true};
  bool progress{false};
};

AdversaryResult Adversary(const py::object& scenario, const py::object& out_dir, const AdversaryArgs& a) {
  const std::shared_ptr<const Scenario> sc = ScenarioArgument(scenario);
  AdversaryConfig config = AdversaryConfigOf(*sc);
  if (a.starts) config.starts = *a.starts;
  if (a.max_iter) {
    if (*a.max_iter < 1) throw py::value_error("max_iter: " + std::to_string(*a.max_iter) + " — expected an integer >= 1");
    config.max_iter = *a.max_iter;
  }
  if (a.time_limit) {
    if (!(*a.time_limit > 0)) {
      throw py::value_error("time_limit: " + std::to_string(*a.time_limit) + " — expected a positive number [s]");
    }
    config.budget = *a.time_limit;
  }
  if (a.seed) config.seed = *a.seed;
  if (a.objective) config.objective = *ParseObjective(CheckName("objective", *a.objective, {"mean", "terminal", "peak", "late"}));
  const std::string dir = out_dir.is_none() ? "" : OutputDirectory(out_dir);
  SearchSettings s = AdversarySettings(config, Optimizers(a.optimizers), a.gradient_check, dir);
  AdversaryProgressPrinter printer(::isatty(2));
  if (a.progress) s.progress = [&printer](const Progress& p) { printer(p); };
  LongCall call;
  AdversaryResult r;
  const bool interrupted = call.Run([&] {
    const AdversaryProblem problem(sc->fleet, sc->formation, sc->integrator, config);
    r.report = RunSearch(problem, s);
    printer.Finish();
    if (r.report.interrupted) {
      if (!dir.empty()) WriteInterruptedAdversary(dir, *sc, problem, s, r.report);
      return true;
    }
    r.outcome = FinishAdversary(dir, *sc, problem, s, r.report);
    ParseCsv(WitnessCsv(problem, r.report.best_p), &r);
    r.json = FinishedAdversaryJson(*sc, problem, s, r.report, r.outcome).dump();
    return false;
  });
  if (interrupted) RaiseKeyboardInterrupt("adversary interrupted" + (dir.empty() ? "" : ": partial " + dir + "/adversary.json written"));
  return r;
}

void BindAdversaryResult(py::module_& m) {
  py::class_<AdversaryResult>(m, "AdversaryResult", "The worst-case disturbance search's result (`auvform adversary`).")
      .def_property_readonly("J", [](const AdversaryResult& r) { return r.outcome.witness.J; },
                             "J* of the witness run [m^2] (docs/theory.md §7).")
      .def_property_readonly("best_method", [](const AdversaryResult& r) { return OptimizerName(r.report.best_method); },
                             "The search that found it.")
      .def_property_readonly("saturated", [](const AdversaryResult& r) { return r.outcome.witness.saturated; },
                             "The witness run saturates (H_sat void).")
      .def_property_readonly("o6_verdict", [](const AdversaryResult& r) { return VerdictName(r.outcome.o6.verdict); },
                             "O6's verdict (sampled evidence).")
      .def_property_readonly("o6_reason", [](const AdversaryResult& r) { return r.outcome.o6.reason; }, "Why.")
      .def_property_readonly("parameters", [](const AdversaryResult& r) { return Eigen::VectorXd(r.report.best_p); },
                             "The witness's parameters p (the knots' values, |p| <= d_bar).")
      .def_readonly("witness_columns", &AdversaryResult::columns, "worst_disturbance.csv's header (with units).")
      .def_property_readonly("witness", [](const AdversaryResult& r) {
        const auto cols = static_cast<py::ssize_t>(std::max<std::size_t>(1, r.columns.size()));
        py::array_t<double> a({static_cast<py::ssize_t>(r.rows.size()) / cols, cols});
        std::copy(r.rows.begin(), r.rows.end(), a.mutable_data());
        return a;
      }, "worst_disturbance.csv as an array, rows × witness_columns.")
      .def("to_json", [](const AdversaryResult& r) { return JsonToPython(r.json); }, "adversary.json as a dict.");
}

void BindReplay(py::module_& m) {
  py::class_<ReplayOutcome>(m, "ReplayResult", "A witness re-simulated (`auvform replay`).")
      .def_readonly("J", &ReplayOutcome::J, "The replayed J [m^2].")
      .def_readonly("recorded", &ReplayOutcome::recorded, "The sidecar's J [m^2].")
      .def_readonly("relative", &ReplayOutcome::relative, "|J - recorded| / |recorded|.")
      .def_readonly("reproduced", &ReplayOutcome::reproduced, "relative <= 1e-9.")
      .def_property_readonly("objective", [](const ReplayOutcome& r) { return ObjectiveName(r.objective); }, "J's kind.")
      .def_property_readonly("saturated", [](const ReplayOutcome& r) { return r.run.saturated; }, "The run saturates.");
  m.def("replay", [](const py::object& scenario, const std::string& disturbance) {
    const std::shared_ptr<const Scenario> sc = ScenarioArgument(scenario);
    LongCall call;
    return call.Run([&] { return ReplayWitness(*sc, disturbance); });
  }, py::arg("scenario"), py::arg("disturbance"),
  "Re-simulates worst_disturbance.csv (its sidecar .json next to it) on the scenario it was found for, as `auvform "
  "replay`; returns a ReplayResult (reproduced: J within 1e-9 relative). WitnessError for a witness that does not fit.");
}

}  // namespace

void BindAdversary(py::module_& m) {
  py::register_exception<WitnessError>(m, "WitnessError", PyExc_ValueError);
  BindAdversaryResult(m);
  BindReplay(m);
  m.def("adversary", [](const py::object& scenario, const py::object& out_dir, std::optional<int> starts,
                        std::optional<int> max_iter, std::optional<double> time_limit, std::optional<std::uint64_t> seed,
                        std::optional<std::string> objective, const py::object& optimizers, bool gradient_check,
                        bool progress) {
    AdversaryArgs a{starts, max_iter, time_limit, seed, objective, {}, gradient_check, progress};
    a.optimizers = py::isinstance<py::str>(optimizers) ? std::vector<std::string>{optimizers.cast<std::string>()}
                                                       : optimizers.cast<std::vector<std::string>>();
    return Adversary(scenario, out_dir, a);
  }, py::arg("scenario") = py::none(), py::arg("out_dir") = py::none(), py::arg("starts") = py::none(),
  py::arg("max_iter") = py::none(), py::arg("time_limit") = py::none(), py::arg("seed") = py::none(),
  py::arg("objective") = py::none(),
  py::arg("optimizers") = "all", py::arg("gradient_check") = true, py::arg("progress") = false,
  "The worst-case disturbance search (docs/theory.md §7, O6), as `auvform adversary`: starts, max_iter (Ipopt "
  "iterations per start, the search's budget), time_limit (its wall-time cap [s]), seed and objective ('mean', 'terminal', 'peak', 'late') override the scenario's adversary section; optimizers: "
  "'all' or a list of 'ipopt', 'random', 'neldermead', 'crs2', 'esch', 'isres'. With out_dir writes "
  "adversary.json and worst_disturbance.csv (+ .json sidecar). Returns an AdversaryResult.");
}

}  // namespace auvform::python

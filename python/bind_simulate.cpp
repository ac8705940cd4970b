// auvform.simulate / SimulationResult and auvform.lyapunov / LyapunovResult (python/bind.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/atomic_file.hpp"
#include "lyapunov/monitor_output.hpp"
#include "python/bind.hpp"
#include "run/lyapunov_run.hpp"

namespace auvform::python {
namespace {

/// A run and the scenario it ran (the arrays of the result view the recorder's buffer).
struct SimulationResult {
  std::shared_ptr<const Scenario> scenario;
  RunResult run;
};

struct LyapunovResult {
  std::shared_ptr<SimulationResult> simulation;
  lyapunov::MonitorResult monitor;
};

/// A read-only view of the recorder's row-major table that keeps `owner` (the Python result)
/// alive: rows × vehicles × count columns from `field` on (count 0: rows × vehicles).
py::array TableView(const py::object& owner, const TrajectoryRecorder& rec, const std::string& field, int count) {
  const std::vector<std::string>& columns = rec.columns();
  const auto vehicles = static_cast<py::ssize_t>(rec.vehicle_names().size());
  const auto block = static_cast<py::ssize_t>((columns.size() - 1) / std::max<py::ssize_t>(1, vehicles));
  const std::string prefix = rec.vehicle_names().empty() ? "" : rec.vehicle_names()[0] + "." + field;
  std::size_t first = field.empty() && columns.size() > 1 ? 1 : columns.size();  // "": the block's start
  for (std::size_t i = 1; i < columns.size() && !prefix.empty() && !field.empty(); ++i) {
    if (columns[i].rfind(prefix, 0) == 0) {
      first = i;
      break;
    }
  }
  if (first == columns.size()) {
    throw py::attribute_error("this run has no '" + field + "' columns (a formation run has them; this one is " +
                              (rec.vehicle_names().empty() ? "empty" : "open loop") + ")");
  }
  const auto row = static_cast<py::ssize_t>(columns.size() * sizeof(double));
  const auto rows = static_cast<py::ssize_t>(rec.row_count());
  std::vector<py::ssize_t> shape{rows, vehicles}, strides{row, block * static_cast<py::ssize_t>(sizeof(double))};
  if (count > 0) {
    shape.push_back(count);
    strides.push_back(sizeof(double));
  }
  py::array view(py::dtype::of<double>(), shape, strides, rec.data().data() + first, owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

/// RunOptions with the CLI's progress line and, when `callback` is callable, a call
/// callback(t) (with the GIL) about every 1 % of the simulated time.
RunOptions OptionsOf(const Scenario& sc, bool progress, const py::object& callback, double* next_call) {
  RunOptions options;
  options.progress = progress;
  if (callback.is_none()) return options;
  const double step = sc.integrator.t_final / 100.0;
  options.extra_observer = [callback, step, next_call](double t, const Eigen::VectorXd&, const FleetProbe&, bool) {
    if (t < *next_call) return;
    while (*next_call <= t) *next_call += step;
    py::gil_scoped_acquire gil;
    callback(t);
  };
  return options;
}

std::shared_ptr<SimulationResult> Simulate(const py::object& scenario, const py::object& out_dir, bool progress,
                                           const py::object& callback) {
  auto result = std::make_shared<SimulationResult>();
  result->scenario = ScenarioArgument(scenario);
  const std::string dir = out_dir.is_none() ? "" : OutputDirectory(out_dir);
  double next_call = 0.0;
  const RunOptions options = OptionsOf(*result->scenario, progress, callback, &next_call);
  LongCall call;
  result->run = call.Run([&] {
    RunResult run = RunScenario(*result->scenario, options);
    if (!dir.empty()) WriteRunOutputs(dir, *result->scenario, run);
    return run;
  });
  if (result->run.interrupted) {
    RaiseKeyboardInterrupt(result->run.error + (dir.empty() ? "" : ": partial outputs written to " + dir +
                                                                    " (status \"interrupted\")"));
  }
  return result;
}

std::shared_ptr<LyapunovResult> Lyapunov(const py::object& scenario, const py::object& out_dir, bool progress,
                                         const py::object& callback) {
  auto sim = std::make_shared<SimulationResult>();
  sim->scenario = ScenarioArgument(scenario);
  if (sim->scenario->controller != ControllerKind::kFormation) {
    throw py::value_error("lyapunov needs a formation scenario; " + sim->scenario->display_path +
                          " uses controller open_loop");
  }
  const std::string dir = out_dir.is_none() ? "" : OutputDirectory(out_dir);
  double next_call = 0.0;
  const RunOptions options = OptionsOf(*sim->scenario, progress, callback, &next_call);
  LongCall call;
  LyapunovRun run = call.Run([&] {
    LyapunovRun r = RunLyapunov(*sim->scenario, options);
    if (!dir.empty()) WriteLyapunovOutputs(dir, *sim->scenario, r);
    return r;
  });
  sim->run = std::move(run.run);
  if (sim->run.interrupted) RaiseKeyboardInterrupt(sim->run.error + (dir.empty() ? "" : ": partial outputs written"));
  return std::make_shared<LyapunovResult>(LyapunovResult{sim, std::move(run.monitor)});
}

py::object Optional(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); }

/// Per-vehicle figures of summary.json as lists (one entry per vehicle).
template <class Get>
py::list PerVehicle(const SimulationResult& r, Get get) {
  py::list out;
  for (std::size_t i = 0; i < r.scenario->fleet.size(); ++i) out.append(get(r.run.recorder->stats(static_cast<int>(i))));
  return out;
}

void BindArrays(py::class_<SimulationResult, std::shared_ptr<SimulationResult>>& c) {
  const struct {
    const char* name;
    const char* field;
    int count;
    const char* doc;
  } views[] = {
      {"states", "", kPlantSize, "Plant states, rows × vehicles × 10: x, y, z [m], theta, psi [rad], u, v, w [m/s], q, r [rad/s]."},
      {"tau_c", "tau_c_", 3, "Commanded torques, rows × vehicles × 3: tau_u [N], tau_q, tau_r [N*m]."},
      {"tau_s", "tau_s_", 3, "Applied (saturated) torques, rows × vehicles × 3 [N, N*m, N*m]."},
      {"tau_w", "tau_w_", 5, "Disturbances, rows × vehicles × 5: u, v, w [N], q, r [N*m]."},
      {"zeta", "zeta_x", 3, "Output points zeta, rows × vehicles × 3 [m]."},
      {"zeta_d", "zeta_d_", 3, "Desired output points, rows × vehicles × 3 [m]."},
      {"errors", "e_", 3, "Formation errors e = zeta - zeta_d, rows × vehicles × 3 [m]."},
      {"rfilt", "rfilt_", 3, "Filtered errors r, rows × vehicles × 3 [m/s]."},
      {"nn_norms", "W_norm", 2, "NN weight norms ||W||_F, ||V||_F, rows × vehicles × 2 [-]."},
      {"rho_hat", "rho_hat", 0, "Robust-gain estimate rho_hat, rows × vehicles [N]."},
      {"saturated", "sat_", 3, "Saturation flags of u, q, r (0/1), rows × vehicles × 3."},
  };
  for (const auto& v : views) {
    const std::string field = v.field;
    const int count = v.count;
    c.def_property_readonly(v.name, [field, count](const py::object& self) {
      return TableView(self, *self.cast<const SimulationResult&>().run.recorder, field, count);
    }, (std::string(v.doc) + " A read-only view of the result's buffer (no copy).").c_str());
  }
  c.def_property_readonly("time", [](const py::object& self) {
    const TrajectoryRecorder& rec = *self.cast<const SimulationResult&>().run.recorder;
    py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(rec.row_count())},
                   {static_cast<py::ssize_t>(rec.columns().size() * sizeof(double))}, rec.data().data(), self);
    view.attr("setflags")(py::arg("write") = false);
    return view;
  }, "Sample times t [s] (one per trajectory.csv row; a view, no copy).");
  c.def_property_readonly("table", [](const py::object& self) {
    const TrajectoryRecorder& rec = *self.cast<const SimulationResult&>().run.recorder;
    const auto cols = static_cast<py::ssize_t>(rec.columns().size());
    py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(rec.row_count()), cols},
                   {cols * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                   rec.data().data(), self);
    view.attr("setflags")(py::arg("write") = false);
    return view;
  }, "All of trajectory.csv as rows × columns (see columns; a view, no copy).");
}

void BindFigures(py::class_<SimulationResult, std::shared_ptr<SimulationResult>>& c) {
  c.def_property_readonly("columns", [](const SimulationResult& r) { return r.run.recorder->columns(); },
                          "Column names of table, with units, e.g. 'leader.e_x[m]' (trajectory.csv's header).");
  c.def_property_readonly("vehicle_names", [](const SimulationResult& r) { return r.run.recorder->vehicle_names(); },
                          "The vehicles, in the order of the arrays' second axis.");
  c.def_property_readonly("late_error", [](const SimulationResult& r) { return Optional(r.run.recorder->FleetLateErrorMax()); },
                          "The fleet's late error: max over vehicles of max ||e|| over t >= t_final/2 [m]; None when "
                          "the run ended before t_final/2 or is open loop.");
  c.def_property_readonly("late_error_max", [](const SimulationResult& r) {
    return PerVehicle(r, [](const VehicleRunStats& s) { return Optional(s.late_error_max); });
  }, "Per vehicle, max ||e|| over t >= t_final/2 [m] (None: not reached).");
  c.def_property_readonly("settle_time", [](const SimulationResult& r) {
    return PerVehicle(r, [](const VehicleRunStats& s) { return Optional(s.settle_time); });
  }, "Per vehicle, the time after which ||e|| < 0.5 m to the end [s] (None: never).");
  c.def_property_readonly("peak_tau", [](const SimulationResult& r) {
    return PerVehicle(r, [](const VehicleRunStats& s) { return std::vector<double>(s.peak_tau_commanded.data(), s.peak_tau_commanded.data() + 3); });
  }, "Per vehicle, max |tau_c| of u, q, r [N, N*m, N*m].");
  c.def_property_readonly("saturated_time", [](const SimulationResult& r) {
    return PerVehicle(r, [](const VehicleRunStats& s) { return std::vector<double>(s.saturated_time.data(), s.saturated_time.data() + 3); });
  }, "Per vehicle, time spent saturated in u, q, r [s].");
  c.def_property_readonly("status", [](const SimulationResult& r) {
    return r.run.interrupted ? "interrupted" : r.run.failed ? "failed" : "ok";
  }, "'ok', or 'failed' when the simulation stopped early (error holds why; the arrays hold the steps before).");
  c.def_property_readonly("ok", [](const SimulationResult& r) { return !r.run.failed; }, "status == 'ok'.");
  c.def_property_readonly("error", [](const SimulationResult& r) { return r.run.failed ? py::object(py::str(r.run.error)) : py::object(py::none()); },
                          "Why the run failed, or None.");
  c.def_property_readonly("wall_time", [](const SimulationResult& r) { return r.run.wall_time; }, "Wall time of the simulation [s].");
  c.def_property_readonly("steps", [](const SimulationResult& r) { return r.run.stats.steps; }, "Integration steps taken.");
  c.def_property_readonly("t_end", [](const SimulationResult& r) { return r.run.stats.t_end; }, "Time reached [s].");
  c.def_property_readonly("scenario", [](const SimulationResult& r) { return *r.scenario; }, "The scenario that ran (a copy).");
  c.def("summary", [](const SimulationResult& r) { return JsonToPython(MakeSummary(*r.scenario, r.run).dump()); },
        "summary.json as a dict (its wall_time is this run's).");
  c.def("write", [](const SimulationResult& r, const py::object& out_dir) {
    WriteRunOutputs(OutputDirectory(out_dir), *r.scenario, r.run);
  }, py::arg("out_dir"), "Writes OUT_DIR/trajectory.csv and OUT_DIR/summary.json (atomically), as `auvform simulate`.");
}

}  // namespace

void BindSimulate(py::module_& m) {
  py::class_<SimulationResult, std::shared_ptr<SimulationResult>> c(m, "SimulationResult",
      "One simulation: the trajectory as NumPy views of the C++ buffer (no copy; they keep the result "
      "alive) and the summary figures of summary.json.");
  BindArrays(c);
  BindFigures(c);
  c.def("__repr__", [](const SimulationResult& r) {
    return "<auvform.SimulationResult '" + r.scenario->name + "': " + (r.run.failed ? "failed" : "ok") + ", " +
           std::to_string(r.run.recorder->row_count()) + " rows>";
  });
  m.def("simulate", &Simulate, py::arg("scenario") = py::none(), py::arg("out_dir") = py::none(),
        py::arg("progress") = false, py::arg("callback") = py::none(),
        R"(Simulates a scenario, as `auvform simulate`.

scenario: an auvform.Scenario, a scenario file path, or None (the built-in default).
out_dir: if given, writes exactly the files `auvform simulate --out OUT_DIR` writes
  (trajectory.csv, summary.json; atomically).
progress: the CLI's progress line on stderr (shown only when stderr is a terminal).
callback: callable(t) called about every 1 % of simulated time t [s] (with the GIL).
The GIL is released while the simulation runs; Ctrl-C stops it (the files then written
are marked "interrupted") and raises KeyboardInterrupt. A simulation error does not raise:
the result has status 'failed' and error set. Returns a SimulationResult.)");
  py::class_<LyapunovResult, std::shared_ptr<LyapunovResult>> l(m, "LyapunovResult",
      "`auvform lyapunov`'s checks (obligation O5) along one run: the run and lyapunov.json.");
  l.def_property_readonly("simulation", [](const LyapunovResult& r) { return r.simulation; }, "The run (a SimulationResult).");
  l.def("to_json", [](const LyapunovResult& r) {
    return JsonToPython(LyapunovJson(*r.simulation->scenario, r.simulation->run, r.monitor).dump());
  }, "lyapunov.json as a dict.");
  l.def_property_readonly("fleet_verdicts", [](const LyapunovResult& r) {
    const lyapunov::FleetVerdicts f = lyapunov::SummarizeFleet(r.monitor);
    py::dict d;
    d["envelope"] = VerdictName(f.envelope);
    d["A0"] = VerdictName(f.a0);
    d["A_NN"] = VerdictName(f.a_nn);
    d["A_rho"] = VerdictName(f.a_rho);
    return d;
  }, "The fleet's sampled checks: envelope, A0, A_NN, A_rho -> 'NOT_REFUTED' / 'REFUTED' / ... (sampled evidence).");
  m.def("lyapunov", &Lyapunov, py::arg("scenario") = py::none(), py::arg("out_dir") = py::none(),
        py::arg("progress") = false, py::arg("callback") = py::none(),
        "Checks the Lyapunov analysis (docs/theory.md §5, O5) along a run, as `auvform lyapunov`; with out_dir "
        "writes lyapunov.csv and lyapunov.json. Arguments as simulate. Returns a LyapunovResult.");
}

}  // namespace auvform::python

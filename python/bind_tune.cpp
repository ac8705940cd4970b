// auvform.tune / TuneResult and auvform.campaign / CampaignResult (python/bind.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fstream>
#include <iterator>

#include "campaign/campaign.hpp"
#include "common/interrupt.hpp"
#include "python/bind.hpp"
#include "reports/figures_tune.hpp"
#include "tuning/tune_pipeline.hpp"

namespace auvform::python {
namespace {

/// out_dir, or a new temporary directory when it is None (the pipelines write their files).
std::string DirectoryOrTemporary(const py::object& out_dir, const char* prefix) {
  if (!out_dir.is_none()) return OutputDirectory(out_dir);
  return py::module_::import("tempfile").attr("mkdtemp")(py::arg("prefix") = prefix).cast<std::string>();
}

/// What `auvform tune` wrote: tune.json typed, and where.
struct TuneResult {
  tuning::TuneReport report;
  std::string out_dir;
};

TuneResult Tune(const py::object& scenario, const py::object& out_dir, tuning::TuneRequest rq) {
  const std::shared_ptr<const Scenario> sc = ScenarioArgument(scenario);
  rq.scenario = rq.seed ? LoadScenarioText(sc->text, sc->display_path, rq.seed) : *sc;  // as --seed
  CheckName("objective", rq.objective, {"certified", "tracking"});
  if (rq.sweep < 0 || rq.sweep > 100) throw py::value_error("sweep: expected 0..100");
  if (rq.evaluations < 4) throw py::value_error("evaluations: expected at least 4");
  rq.out_dir = DirectoryOrTemporary(out_dir, "auvform-tune-");
  const std::string out = rq.out_dir;
  rq.draw_pareto = report::ParetoDrawer(out);
  LongCall call;
  try {
    return call.Run([&] { return TuneResult{tuning::RunTunePipeline(rq), out}; });
  } catch (const tuning::TuneInputError& e) {
    throw py::value_error(e.what());
  } catch (const Interrupted& e) {
    RaiseKeyboardInterrupt(e.what());
  }
}

/// What `auvform campaign` wrote: the samples and the directory of campaign.json.
struct CampaignResult {
  campaign::RunOutcome outcome;
  std::string out_dir;
};

CampaignResult Campaign(const std::string& path, const py::object& out_dir, const std::string& shard, bool resume) {
  const campaign::CampaignConfig c = campaign::LoadCampaignFile(path);
  campaign::RunSettings settings;
  settings.out_dir = DirectoryOrTemporary(out_dir, "auvform-campaign-");
  settings.resume = resume;
  try {
    settings.shard = campaign::ParseShard(shard);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  LongCall call;
  CampaignResult r{call.Run([&] { return campaign::RunCampaign(c, settings); }), settings.out_dir};
  if (r.outcome.interrupted) {
    RaiseKeyboardInterrupt("campaign interrupted: " + r.out_dir + " holds the " + std::to_string(r.outcome.samples.size()) +
                           " samples that finished (\"partial\": true); resume=True continues it");
  }
  return r;
}

py::object ReadJson(const std::string& path) {
  std::ifstream in(path);
  return JsonToPython(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
}

void BindTune(py::module_& m) {
  py::class_<TuneResult>(m, "TuneResult", "What `auvform tune` found and wrote (tune.json typed).")
      .def_readonly("out_dir", &TuneResult::out_dir, "Where tuned.yaml, certificate.json and tune.json are.")
      .def_property_readonly("found", [](const TuneResult& r) { return r.report.tuned.has_value(); },
                             "A configuration was found (tuned.yaml written).")
      .def_property_readonly("tuned_scenario", [](const TuneResult& r) {
        if (!r.report.tuned) throw py::value_error("no configuration found: no tuned scenario");
        return LoadScenarioText(r.report.tuned->tuned_yaml, r.out_dir + "/tuned.yaml");
      }, "The tuned scenario (tuned.yaml) as a Scenario.")
      .def_property_readonly("goal_met", [](const TuneResult& r) { return r.report.tuned && r.report.tuned->goal.met; },
                             "The tuned gains meet the goal (e_inf, late error, no refuted assumption).")
      .def_property_readonly("certified_e_inf", [](const TuneResult& r) {
        return r.report.tuned ? r.report.tuned->verify.certified_e_inf_m : std::nan("");
      }, "The certified ultimate error bound e_inf of the tuned gains [m] (NaN: none).")
      .def_property_readonly("late_error", [](const TuneResult& r) {
        return r.report.tuned ? r.report.tuned->simulate.late_error_max_m : std::nan("");
      }, "The tuned run's late error [m].")
      .def("to_json", [](const TuneResult& r) { return JsonToPython(r.report.ToJson().dump()); }, "tune.json as a dict.");
  m.def("tune", [](const py::object& scenario, const py::object& out_dir, const std::string& objective, int sweep,
                   int evaluations, double budget, double adversary_time_limit, int adversary_iterations,
                   std::optional<std::uint64_t> seed, bool w_star_floor) {
    tuning::TuneRequest rq;
    rq.objective = objective;
    rq.sweep = sweep;
    rq.evaluations = evaluations;
    rq.verify_budget = budget;
    rq.adversary_budget = adversary_time_limit;
    rq.adversary_iterations = adversary_iterations;
    rq.seed = seed;
    rq.w_star_floor = w_star_floor;
    return Tune(scenario, out_dir, std::move(rq));
  }, py::arg("scenario") = py::none(), py::arg("out_dir") = py::none(), py::arg("objective") = "certified",
  py::arg("sweep") = 0, py::arg("evaluations") = 60, py::arg("budget") = 60.0, py::arg("adversary_time_limit") = 20.0,
  py::arg("adversary_iterations") = 10, py::arg("seed") = py::none(), py::arg("w_star_floor") = false,
  "Finds gains the proof covers (docs/theory.md §8.8-8.9), as `auvform tune`: objective 'certified' (smallest "
  "certified e_inf) or 'tracking' (smallest late error under the same constraints); writes tuned.yaml, "
  "certificate.json, tune.json (and with sweep > 0 pareto.svg) to out_dir (a new temporary directory when None). "
  "Returns a TuneResult. Slow: tens of seconds at the defaults.");
}

void BindCampaign(py::module_& m) {
  py::class_<CampaignResult>(m, "CampaignResult", "What `auvform campaign` ran and wrote.")
      .def_readonly("out_dir", &CampaignResult::out_dir, "Where campaign.json, samples.csv and samples.jsonl are.")
      .def_property_readonly("late_errors", [](const CampaignResult& r) {
        py::array_t<double> a(static_cast<py::ssize_t>(r.outcome.samples.size()));
        for (std::size_t i = 0; i < r.outcome.samples.size(); ++i) a.mutable_at(i) = r.outcome.samples[i].late_error;
        return a;
      }, "Each sample's late error [m] (NaN: none), in sample order.")
      .def_property_readonly("samples", [](const CampaignResult& r) {
        py::list l;
        for (const auto& s : r.outcome.samples) l.append(JsonToPython(s.ToJson().dump()));
        return l;
      }, "Each sample's result as a dict (a line of samples.jsonl).")
      .def_property_readonly("ok", [](const CampaignResult& r) {
        int n = 0;
        for (const auto& s : r.outcome.samples) n += s.ok ? 1 : 0;
        return n;
      }, "How many samples ran without failure.")
      .def_property_readonly("wall_seconds", [](const CampaignResult& r) { return r.outcome.wall_seconds; }, "[s]")
      .def("to_json", [](const CampaignResult& r) { return ReadJson(r.out_dir + "/campaign.json"); },
           "campaign.json as a dict.");
  m.def("campaign", &Campaign, py::arg("path"), py::arg("out_dir") = py::none(), py::arg("shard") = "0/1",
        py::arg("resume") = false,
        "Runs a Monte Carlo campaign file (docs/theory.md §8.10) in this process, as `auvform campaign`: writes "
        "campaign.json, samples.csv and samples.jsonl to out_dir (a new temporary directory when None); shard "
        "'I/N' runs the samples k with k mod N = I; resume keeps the samples already in out_dir. Returns a "
        "CampaignResult.");
}

}  // namespace

void BindTuneCampaign(py::module_& m) {
  BindTune(m);
  BindCampaign(m);
}

}  // namespace auvform::python

// The adversarial stage of the report (theory §7, O6 of §6): a budgeted search for the
// worst-case disturbance, its witness files, and the nominal and worst time series of the
// disturbance figure (the witness re-simulated with the trajectory recorder).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "scenario/scenario_adversary.hpp"
#include "common/version.hpp"
#include "controller/formation_controller.hpp"
#include "reports/gnuplot.hpp"
#include "reports/report_stages.hpp"
#include "reports/report_text.hpp"
#include "adversary/o6.hpp"
#include "adversary/report.hpp"
#include "adversary/search.hpp"
#include "adversary/simulation.hpp"
#include "adversary/witness.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace report {
namespace {

using Clock = std::chrono::steady_clock;
namespace adv = adversary;

adv::AdversarySource<double> WitnessSource(const adv::AdversaryProblem& problem, const Eigen::VectorXd& p,
                                           const Fleet& witness_fleet) {
  adv::AdversarySource<double> s;
  s.start = problem.config().start;
  s.slot.assign(problem.fleet().size(), {-1, -1, -1, -1, -1});
  for (const VehicleConfig& v : witness_fleet) s.params.push_back(v.params);
  const int knots = problem.config().KnotCount();
  for (const adv::SelectedChannel& c : problem.channels()) {
    s.slot[static_cast<std::size_t>(c.vehicle)][static_cast<std::size_t>(c.channel)] = static_cast<int>(s.signals.size());
    PiecewiseLinearSignal<double> signal;
    signal.knot_dt = problem.config().knot_dt;
    signal.points.assign(p.data() + c.offset, p.data() + c.offset + knots);
    s.signals.push_back(std::move(signal));
  }
  return s;
}

/// Σ_i ‖e_i‖² at the output samples of a recorded run up to T_h [m²].
std::vector<double> SquaredErrors(const TrajectoryRecorder& rec, std::size_t rows) {
  std::vector<double> out(rows, 0.0);
  const auto& cols = rec.columns();
  const std::size_t width = cols.size();
  for (std::size_t c = 0; c < width; ++c) {
    const std::string& name = cols[c];
    if (name.find(".e_") == std::string::npos || name.find("[m]") == std::string::npos) continue;
    for (std::size_t r = 0; r < rows; ++r) out[r] += rec.data()[r * width + c] * rec.data()[r * width + c];
  }
  return out;
}

/// The nominal and worst time series for the figure: the witness re-simulated to T_h.
void FillSeries(const ReportData& data, const adv::AdversaryProblem& problem, const Eigen::VectorXd& p,
                AdversarySection* out) {
  const Fleet witness_fleet = problem.WitnessFleet(p);
  IntegratorSettings settings = problem.integrator();
  settings.t_final = problem.config().horizon;
  const adv::AdversarialSystem<double> system(witness_fleet, FormationController(problem.formation(), problem.fleet()),
                                              WitnessSource(problem, p, witness_fleet));
  TrajectoryRecorder worst(witness_fleet, true, settings.t_final);
  Eigen::VectorXd y = system.InitialState();
  Simulate(system, &y, settings, worst.AsObserver());
  const TrajectoryRecorder& nominal = *data.runs.front().result.recorder;
  const std::size_t rows = std::min(worst.row_count(), nominal.row_count());
  out->nominal_error = SquaredErrors(nominal, rows);
  out->worst_error = SquaredErrors(worst, rows);
  for (std::size_t r = 0; r < rows; ++r) out->t.push_back(worst.data()[r * worst.columns().size()]);
  for (std::size_t c = 0; c < problem.channels().size(); ++c) {
    const adv::SelectedChannel& ch = problem.channels()[c];
    const VehicleConfig& veh = problem.fleet()[static_cast<std::size_t>(ch.vehicle)];
    out->channel_labels.push_back(EnhancedLiteral(veh.name) + " τ_{w," + kDisturbanceNames[ch.channel] + "} [" +
                                  (ch.channel < 3 ? "N" : "N·m") + "]");
    out->channel_bounds.push_back(ch.bound);
    out->channel_kinds.push_back(ch.channel);
    std::vector<double> nominal_values, worst_values;
    for (const double t : out->t) {
      nominal_values.push_back(veh.disturbance.channel[ch.channel].Eval(t));
      worst_values.push_back(problem.ChannelValue(p, static_cast<int>(c), t));
    }
    out->nominal_channel.push_back(std::move(nominal_values));
    out->worst_channel.push_back(std::move(worst_values));
  }
  out->attack_start = problem.config().start;
  out->horizon = problem.config().horizon;
  out->window_start = problem.config().horizon - problem.config().window;
}

void Search(const ReportOptions& options, ReportData* data) {
  const Scenario& sc = data->scenario;
  adv::AdversaryConfig config = AdversaryConfigOf(sc);  // the scenario's adversary: section
  if (const std::string note = AdversaryDefaultsNote(sc); !note.empty()) {
    std::fprintf(stderr, "auvform report:       %s\n", note.c_str());
  }
  config.starts = std::min(config.starts, options.adversary_starts);
  config.budget = std::min(config.budget, options.adversary_budget);
  if (options.adversary_max_iter > 0) config.max_iter = std::min(config.max_iter, options.adversary_max_iter);
  if (const auto problem = adv::CheckConfig(config, sc.fleet, sc.integrator)) {
    throw std::invalid_argument("adversary." + problem->key + ": " + problem->message);
  }
  std::fprintf(stderr,
               "auvform report:       search of [%g, %g] s: Ipopt %d iterations per start (wall-time cap %g s), "
               "%d start%s, then the baselines\n",
               config.start, config.horizon, config.max_iter, config.budget, config.starts, config.starts == 1 ? "" : "s");
  const adv::AdversaryProblem problem(sc.fleet, sc.formation, sc.integrator, config);
  adv::SearchSettings settings;
  settings.starts = config.starts;
  settings.budget_seconds = config.budget;
  settings.seed = config.seed;
  settings.max_iter = config.max_iter;
  settings.gradient_check = config.gradient_check;
  auto last = std::make_shared<std::pair<std::string, double>>("", -1e9);
  settings.progress = [last](const adv::Progress& p) {  // a line per phase and every 5 s
    if (p.phase == last->first && p.elapsed < last->second + 5.0) return;
    *last = {p.phase, p.elapsed};
    char best[40] = "none yet";
    if (std::isfinite(p.best_J)) std::snprintf(best, sizeof best, "%.4g m^2", p.best_J);
    char left[48] = "";  // no rate measured yet in this stage
    if (std::isfinite(p.eta)) std::snprintf(left, sizeof left, " (about %.0f s left)", p.eta);
    std::fprintf(stderr, "auvform report:       search: %s, best J %s so far, %.0f s%s\n",
                 p.phase.c_str(), best, p.elapsed, left);
  };
  const adv::SearchReport search = adv::RunSearch(problem, settings);
  if (search.interrupted) throw std::runtime_error("the search was interrupted");
  const adv::WitnessRun witness = problem.RunWitness(search.best_p);
  const adv::O6Result o6 = adv::EvaluateO6(problem, search.best_p, witness);
  AdversarySection section;
  const adv::ReportContext context{sc.name, sc.display_path, sc.hash, AuvformVersion(), section.witness_file,
                                   section.witness_sidecar_file};
  section.result = adv::AdversaryJson(problem, settings, search, witness, o6, context);
  section.o6 = o6;
  section.witness_csv = adv::WitnessCsv(problem, search.best_p);
  section.witness_sidecar = adv::WitnessSidecar(problem, search.best_p,
                                                {sc.name, sc.hash, adv::OptimizerName(search.best_method), witness.J})
                                .dump(2) + "\n";
  FillSeries(*data, problem, search.best_p, &section);
  section.worst_window_max_error = witness.window_max_error;
  data->adversary = std::move(section);
}

}  // namespace

void RunAdversaryStage(const ReportOptions& options, ReportData* data) {
  const auto start = Clock::now();
  const std::string name = "adversarial search O6";
  std::fprintf(stderr, "auvform report: [4/4] %s ...\n", name.c_str());
  std::string status = "ok";
  try {
    Search(options, data);
  } catch (const ScenarioError& e) {  // no usable adversary: section: a skipped stage
    data->adversary.reset();
    data->adversary_absence = {"auvform adversary", std::string("the scenario has no usable adversary search: ") + e.what()};
    status = std::string("skipped: ") + e.what();
  } catch (const std::exception& e) {
    data->adversary.reset();
    data->adversary_absence = {"auvform adversary", std::string("the adversarial search failed: ") + e.what()};
    status = std::string("failed: ") + e.what();
  }
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  data->timings.push_back({name, s, status});
  std::fprintf(stderr, "auvform report:       %s: %s in %s\n", name.c_str(), status.c_str(), Duration(s).c_str());
}

}  // namespace report
}  // namespace auvform

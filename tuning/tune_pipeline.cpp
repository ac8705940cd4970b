// `auvform tune` as a pipeline (tuning/tune_pipeline.hpp): each stage a function that fills
// its part of the typed tune.json.
#include "tuning/tune_pipeline.hpp"
#include "run/certificate_run.hpp"

#include "controller/gains.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "common/atomic_file.hpp"
#include "lyapunov/trajectory_monitor.hpp"
#include "run/budgeted_adversary.hpp"
#include "run/run_scenario.hpp"
#include "scenario/scenario_adversary.hpp"
#include "common/version.hpp"
#include "tuning/search.hpp"
#include "verification/certificate.hpp"
#include "verification/inputs.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace tuning {
namespace {

using Clock = std::chrono::steady_clock;

// ---- runs and progress ----

/// The Lyapunov monitor along a run of `sc` (as `auvform lyapunov`).
lyapunov::MonitorResult MonitorRun(const Scenario& sc, bool* failed, std::string* error = nullptr) {
  lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, sc.integrator);
  RunOptions options;
  options.progress = true;
  options.extra_observer = monitor.AsObserver();
  const RunResult run = RunScenario(sc, options);
  *failed = run.failed;
  if (error != nullptr) *error = run.error;
  return monitor.Finish(!run.failed);
}

double FittedWStar(const lyapunov::MonitorResult& mr) {
  double w = 0.0;
  for (const auto& v : mr.vehicles) {
    if (v.assumptions.nn_fitted) w = std::max(w, v.assumptions.w_star.frobenius);
  }
  return w;
}

/// Late error of a plain run (NaN when the run fails or ends before its late window).
double LateError(const Scenario& sc) {
  const RunResult rr = RunScenario(sc);
  if (rr.failed) return NAN;
  return rr.recorder->FleetLateErrorMax().value_or(NAN);
}

/// Progress of the outer search: a "\r" line on a terminal, else every 10th evaluation.
std::function<void(const Candidate&, int)> SearchProgress(const char* phase) {
  const bool tty = ::isatty(2) != 0;
  return [tty, phase](const Candidate& c, int count) {
    if (!tty && count % 10 != 0) return;
    char line[200];
    if (c.counts()) {
      std::snprintf(line, sizeof line, "auvform tune: %s evaluation %d: e_inf %.4g m (O4 derivation), late error %.4g m",
                    phase, count, c.certified_e_inf, c.late_error);
    } else {
      std::snprintf(line, sizeof line, "auvform tune: %s evaluation %d: %s", phase, count,
                    c.nn_budget_excess > 0.0   ? "A_NN refuted at a start state (O4.nn_budget)"
                    : c.saturation.excess > 0.0 ? "H_sat refuted (O3)"
                    : !c.certified              ? "no certified configuration"
                                            : "run left the envelope (A0)");
    }
    std::cerr << (tty ? "\r\033[K" : "") << line << (tty ? "" : "\n") << std::flush;
  };
}

void EndProgressLine() {
  if (::isatty(2)) std::cerr << "\n";
}

const Candidate& At(const OuterSearch& search, int i) { return search.evaluated()[static_cast<std::size_t>(i)]; }

/// A candidate as tune.json has it: nulls (NaN) where a value does not apply.
CandidateReport CandidateOf(const OuterSearch& search, const Candidate& c) {
  CandidateReport r;
  for (std::size_t i = 0; i < search.names().size(); ++i) {
    const std::string& name = search.names()[i];
    r.z.emplace_back(FindGain(name)->PerAxis() ? name + "_scale" : name, c.z[i]);  // a per-axis gain is scaled
  }
  r.certified = c.certified;
  r.certified_e_inf_m = c.certified ? c.certified_e_inf : NAN;
  r.ran = c.ran;
  r.run_failed = c.run_failed;
  r.fail_time_s = c.run_failed ? c.fail_time : NAN;
  if (c.run_failed) r.run_error = c.run_error;
  r.late_error_m = c.counts() ? c.late_error : NAN;
  r.seconds = c.seconds;
  return r;
}

// ---- [1/6] and [2/6]: the fitted W* and the certified solve ----

/// [1/6] ‖W*‖_F fitted on a monitored run of the scenario; NaN when the run fails.
double FitWStar(const Scenario& sc) {
  std::cerr << "auvform tune: [1/6] fitting W* on a run of " << sc.display_path << "\n";
  bool failed = false;
  const lyapunov::MonitorResult before = MonitorRun(sc, &failed);
  return failed ? NAN : FittedWStar(before);
}

/// [2/6] The certified solve over every parameter, and the outer search around it.
struct CertifiedSolve {
  TuneResult full;
  std::unique_ptr<OuterSearch> search;
};

CertifiedSolve SolveCertified(const Scenario& sc, double w_star_floor) {
  std::cerr << "auvform tune: [2/6] the certified solve over every parameter (Ipopt, exact derivatives)\n";
  try {
    CertifiedSolve s;
    s.full = RunTune(sc, w_star_floor);
    s.search = std::make_unique<OuterSearch>(sc, w_star_floor);
    return s;
  } catch (const TuneInputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw TuneInputError(e.what());
  }
}

/// tune.json's head: the scenario, the fitted W* and its floor, the solve.
TuneReport ReportHead(const TuneRequest& rq, double w_star, double floor, const TuneResult& full) {
  const Scenario& sc = rq.scenario;
  TuneReport r;
  r.scenario = sc.name;
  r.scenario_sha256 = sc.hash;
  r.objective = rq.objective;
  r.seed = sc.seed;
  r.w_star_fitted_before = w_star;
  r.w_star_floor_in_solve = floor;
  // The minimum-norm fit W* of the run is the sampled check of A_NN. On the scenarios of
  // scenarios/ it is ill-conditioned (||W*||_F ~ 1e6..1e15, docs/theory.md §8.8), so as a
  // floor of W_M it rules out every configuration; this says by how much.
  if (std::isfinite(w_star) && w_star > 0.0) {
    TuneConstants k = full.constants;
    k.w_star = w_star;
    r.w_star_floor_argument = SaturationArgumentAt(sc, k);
  }
  r.solve = SolveReport::Of(full);
  return r;
}

// ---- [3/6]: the A0 check of the solve's point, the search and the sweep ----

/// Evaluates the solve's point and, unless it already answers the objective, minimises
/// it; returns the chosen evaluation (−1: none).
int SearchFromSolvePoint(const TuneRequest& rq, const std::vector<double>& z_full, OuterSearch* search,
                         SearchStage* stage) {
  std::cerr << "auvform tune: [3/6] simulating the solve's gains (A0) and the " << rq.objective << " search\n";
  search->progress = SearchProgress("[3/6]");
  const int start = search->Evaluate(z_full);
  stage->solve_point = CandidateOf(*search, At(*search, start));
  const bool tracking = rq.objective == "tracking";
  SearchReport& s = stage->search;
  s.outer_variables = search->names();
  s.weight = tracking ? 0.0 : 1.0;
  int chosen = -1;
  // The solve's point is the certified optimum: when its run stays in the envelope, the
  // certified objective has nothing left to search.
  if (!tracking && At(*search, start).counts()) {
    chosen = start;
    s.status = "the solve's point keeps A0: no search needed";
    s.evaluations = 1;
  } else {
    const SearchOutcome o =
        search->Minimise(s.weight, {z_full, search->ScenarioPoint()}, 8, rq.scenario.seed, rq.evaluations);
    chosen = o.best;
    s.status = o.status;
    s.evaluations = o.evaluations + 1;
    s.seconds = o.seconds;
  }
  EndProgressLine();
  return chosen;
}

/// The scenarios of --mark at their own certified e_∞ and late error.
std::vector<ParetoMark> MarkScenarios(const std::vector<std::string>& files) {
  std::vector<ParetoMark> marks;
  for (const auto& file : files) {
    std::cerr << "auvform tune: marking " << file << "\n";
    const Scenario m = file.empty() ? LoadBuiltinScenario(std::nullopt) : LoadScenarioFile(file, std::nullopt);
    const double e_inf = CertifiedEInf(m);
    marks.push_back({m.name, file, e_inf, LateError(m)});
  }
  return marks;
}

/// --sweep: the optimum of each weighting from certified (w = 1) to tracking (w = 0), the
/// counted points, their front and the marked scenarios.
SweepReport RunSweep(const TuneRequest& rq, const std::vector<double>& z_full, OuterSearch* search) {
  std::cerr << "auvform tune: sweep of " << rq.sweep << " weightings\n";
  search->progress = SearchProgress("[sweep]");
  SweepReport s;
  s.weights_from_certified_to_tracking = rq.sweep;
  std::vector<double> from = z_full;
  for (int i = 0; i < rq.sweep; ++i) {
    const double w = rq.sweep == 1 ? 1.0 : 1.0 - static_cast<double>(i) / (rq.sweep - 1);
    const SearchOutcome o = search->Minimise(w, {from}, i == 0 ? 8 : 0, rq.scenario.seed + static_cast<std::uint64_t>(i),
                                             rq.evaluations / 2);
    SweepOptimum optimum{w, o.status, o.evaluations, o.seconds, std::nullopt};
    if (o.best >= 0 && At(*search, o.best).counts()) {
      optimum.point = CandidateOf(*search, At(*search, o.best));
      from = At(*search, o.best).z;
    }
    s.optima.push_back(optimum);
  }
  EndProgressLine();
  for (const auto& c : search->evaluated()) {
    if (c.counts()) s.evaluated.push_back({c.certified_e_inf, c.late_error});
  }
  for (int i : ParetoFront(search->evaluated())) s.front.push_back(CandidateOf(*search, At(*search, i)));
  s.marks = MarkScenarios(rq.marks);
  s.evaluations = static_cast<std::int64_t>(search->evaluated().size());
  return s;
}

/// The best evaluation of all (search and sweep) for the objective's weight.
int BestOfAll(const OuterSearch& search, double weight, int chosen) {
  for (int i = 0; i < static_cast<int>(search.evaluated().size()); ++i) {
    if (chosen < 0 || WeightedObjective(At(search, i), weight) < WeightedObjective(At(search, chosen), weight)) {
      chosen = i;
    }
  }
  return chosen;
}

/// [3/6] as a whole: the search stage of tune.json and the chosen evaluation (−1: none).
int RunOuterSearch(const TuneRequest& rq, const TuneResult& full, OuterSearch* search, SearchStage* stage) {
  const std::vector<double> z_full = search->PointOf(full);
  int chosen = SearchFromSolvePoint(rq, z_full, search, stage);
  if (rq.sweep > 0) {  // the sweep's evaluations are part of the search: the best of all for the objective
    stage->sweep = RunSweep(rq, z_full, search);
    chosen = BestOfAll(*search, stage->search.weight, chosen);
    stage->search.chosen_over = "every evaluation of the search and the sweep";
  }
  return chosen;
}

// ---- [4/6] to [6/6]: tuned.yaml re-verified, simulated and attacked ----

/// The chosen point's solve stated against the scenario, written to DIR/tuned.yaml and read
/// back (validated like any scenario).
Scenario WriteTunedScenario(const TuneRequest& rq, const OuterSearch& search, const Candidate& pick, TunedStage* t) {
  t->chosen = CandidateOf(search, pick);
  const TuneResult r = search.ResultOf(pick);
  t->chosen_solve = SolveReport::Of(r);
  // A_ρ's margin: what ρ_M leaves for the NN's approximation error ε_N once the certified
  // disturbance part d_F is covered (docs/theory.md §6.4).
  for (const auto& p : r.parameters) {
    if (p.name == "rho_max") t->chosen_solve.rho_margin_left_for_eps_N_N = p.new_value - r.constants.d_f;
  }
  const std::string text = TunedScenarioText(rq.scenario, r);
  t->tuned_yaml = rq.out_dir + "/tuned.yaml";
  Scenario tuned = LoadScenarioText(text, t->tuned_yaml, rq.seed);
  WriteFileAtomic(t->tuned_yaml, text);
  return tuned;
}

/// The verdicts of `verify` as tune.json has them, and O4's e_∞ (the largest): certified
/// when every O4 is PROVED, else conditional.
VerifyReport VerifyReportOf(const verification::VerifyResult& result) {
  VerifyReport v;
  v.certified_e_inf_m = NAN;
  bool o4_proved = true;
  for (const auto& o : result.obligations) {
    VerdictReport verdict{o.id, VerdictName(o.verdict), verification::VerdictText(o.verdict, o.hypotheses), {},
                          o.verdict == Verdict::kProved ? "" : verification::VerdictReason(o)};
    for (const auto& h : o.hypotheses) {
      verdict.hypotheses.emplace_back(h.name, verification::HypothesisStatusName(h.status));
      v.any_refuted_hypothesis = v.any_refuted_hypothesis || h.status == verification::HypothesisStatus::kRefuted;
    }
    v.all_proved = v.all_proved && o.verdict == Verdict::kProved;
    v.obligations.push_back(verdict);
    if (o.recipe == verification::recipe::kO4UltimateBound) {
      o4_proved = o4_proved && o.verdict == Verdict::kProved;
      const verification::O4Claims c = verification::O4Claims::FromJson(o.claims);
      if (c.e_inf) {
        for (const auto& e : *c.e_inf) {
          v.certified_e_inf_m = std::isnan(v.certified_e_inf_m) ? e.hi : std::max(v.certified_e_inf_m, e.hi);
        }
      }
    }
  }
  if (!o4_proved) std::swap(v.certified_e_inf_m, v.conditional_e_inf_m);
  return v;
}

/// [4/6] `verify` on tuned.yaml: DIR/certificate.json and its verdicts.
VerifyReport VerifyTuned(const TuneRequest& rq, const Scenario& tuned, const std::string& yaml_path) {
  std::cerr << "auvform tune: [4/6] verify on " << yaml_path << "\n";
  const auto inputs = ScenarioVerificationInputs(tuned);
  verification::VerifyOptions options;
  options.budget_seconds = rq.verify_budget;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  const verification::CertificateMeta meta{tuned.name, tuned.hash, AuvformVersion(), verification::UtcTimestamp(),
                                           tuned.text};
  WriteFileAtomic(rq.out_dir + "/certificate.json", verification::MakeCertificate(result, meta).dump(1) + "\n");
  return VerifyReportOf(result);
}

/// [5/6] The tuned run with the Lyapunov monitor; `late`: its late error even without a late
/// window (the Pareto mark's), NaN when the run failed.
SimulateReport SimulateTuned(const Scenario& tuned, const std::string& yaml_path, double certified_e_inf,
                             double* mark_late) {
  std::cerr << "auvform tune: [5/6] simulate with the Lyapunov monitor on " << yaml_path << "\n";
  SimulateReport s;
  std::string error;
  const lyapunov::MonitorResult after = MonitorRun(tuned, &s.failed, &error);
  double late = 0.0;
  bool late_reached = true;
  s.envelope_first_violation_s = NAN;
  for (const auto& v : after.vehicles) {
    if (v.envelope.violated && !s.envelope_violated) s.envelope_first_violation_s = v.envelope.t_violation;
    s.envelope_violated = s.envelope_violated || v.envelope.violated;
    s.envelope_max_ratio = std::max(s.envelope_max_ratio, v.envelope.max_ratio);
    late = std::max(late, v.late_error_max);
    s.saturation_events += v.saturation.events.sum();
    s.w_star_within_W_M = s.w_star_within_W_M && v.assumptions.w_held;
    s.rho_needed_within_rho_M = s.rho_needed_within_rho_M && v.assumptions.rho_held;
    s.rho_needed_N = std::max(s.rho_needed_N, v.assumptions.rho_needed);
    late_reached = late_reached && v.late_window_reached;
  }
  if (s.failed) s.error = error;
  s.late_error_max_m = late_reached && !s.failed ? late : NAN;
  s.w_star_fitted = FittedWStar(after);
  // ‖e‖ ≤ √3 max_k |e_k|: the late error against the bound it would have under the hypotheses.
  if (std::isfinite(certified_e_inf) && !s.failed && late_reached) {
    const double bound = std::sqrt(3.0) * certified_e_inf;
    s.bound = SimulateReport::BoundCheck{late / bound, late > bound};
  }
  *mark_late = s.failed ? NAN : late;
  return s;
}

/// [6/6] A budgeted Ipopt-only search for the worst-case disturbance (theory §7).
AdversaryReport AttackTuned(const Scenario& tuned, const std::string& yaml_path, double budget, int max_iter) {
  std::cerr << "auvform tune: [6/6] budgeted adversary on " << yaml_path << "\n";
  if (const std::string note = AdversaryDefaultsNote(tuned); !note.empty()) std::cerr << "auvform tune: " << note << "\n";
  const BudgetedAdversary a = RunBudgetedAdversary(tuned, budget, max_iter);
  AdversaryReport r;
  r.run = a.ran;
  if (!a.ran) {
    r.why = a.why_not;
    return r;
  }
  r.variables = a.variables;
  r.budget_s = budget;
  r.max_iter = a.max_iter;
  r.iterations = a.iterations;
  r.ipopt_status = a.ipopt_status ? optim::StatusName(*a.ipopt_status) : "";
  r.stopped_by_wall_time_cap = StoppedByWallTimeCap(a.ipopt_status);
  r.nominal_J_m2 = a.nominal_j;
  r.J_star_m2 = a.j_star;
  r.witness_saturated = a.witness_saturated;
  r.O6 = VerdictName(a.o6);
  r.O6_reason = a.o6_reason;
  r.simulations = a.simulations;
  r.wall_seconds = a.wall_seconds;
  r.how = "Ipopt, one start, no baselines; the full search is `auvform adversary`";
  return r;
}

/// [4/6]–[6/6] on the chosen point; with a sweep, the tuned configuration joins its marks.
TunedStage ReverifyChosen(const TuneRequest& rq, const OuterSearch& search, const Candidate& pick,
                          Clock::time_point t_start, SweepReport* sweep) {
  TunedStage t;
  const Scenario tuned = WriteTunedScenario(rq, search, pick, &t);
  t.verify = VerifyTuned(rq, tuned, t.tuned_yaml);
  double mark_late = NAN;
  // The run is compared with O4's bound, certified or conditional (a conditional bound the
  // run exceeds shows which way the undecided hypotheses go).
  const double e_inf = std::isfinite(t.verify.certified_e_inf_m) ? t.verify.certified_e_inf_m : t.verify.conditional_e_inf_m;
  t.simulate = SimulateTuned(tuned, t.tuned_yaml, e_inf, &mark_late);
  t.adversary = AttackTuned(tuned, t.tuned_yaml, rq.adversary_budget, rq.adversary_iterations);
  t.goal = GoalReport::Of(kTuneGoal, t.verify, t.simulate);
  t.wall_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  if (sweep != nullptr) {
    sweep->marks.push_back({"tuned (" + rq.objective + ")", t.tuned_yaml, t.verify.certified_e_inf_m, mark_late});
  }
  return t;
}

/// DIR/pareto.svg through the request's drawer; a failure is recorded, not thrown.
void DrawPareto(const TuneRequest& rq, TuneReport* report) {
  SweepReport& sweep = *report->searched->sweep;
  SweepReport::FigureOutcome figure;
  try {
    figure.path = rq.draw_pareto(*report);
  } catch (const std::exception& e) {
    figure.error = e.what();
    std::fprintf(stderr, "auvform tune: the Pareto figure was not drawn: %s\n", e.what());
  }
  sweep.figure = figure;
}

const TuneReport& WriteTuneJson(const TuneRequest& rq, const TuneReport& report) {
  WriteFileAtomic(rq.out_dir + "/tune.json", report.ToJson().dump(2) + "\n");
  return report;
}

/// Why no evaluated configuration counts, in numbers: how many failed for each reason, the
/// constraints the closest uncertified solve violates (and by how much), the smallest start-
/// state excess of O4.nn_budget, the smallest O3 refutation of H_sat and the latest time a
/// run left the envelope.
std::string InfeasibilityArgument(const OuterSearch& search) {
  int no_solve = 0, budget = 0, saturation = 0, envelope = 0;
  const Candidate* closest = nullptr;
  const Candidate* least_sat = nullptr;
  double least_excess = NAN, latest_exit = NAN;
  for (const Candidate& c : search.evaluated()) {
    if (c.nn_budget_excess > 0.0) {
      ++budget;
      least_excess = std::isnan(least_excess) ? c.nn_budget_excess : std::min(least_excess, c.nn_budget_excess);
    } else if (c.saturation.excess > 0.0) {
      ++saturation;
      if (least_sat == nullptr || c.saturation.excess < least_sat->saturation.excess) least_sat = &c;
    } else if (!c.certified) {
      ++no_solve;
      if (closest == nullptr || c.violation < closest->violation) closest = &c;
    } else if (c.run_failed) {
      ++envelope;
      latest_exit = std::isnan(latest_exit) ? c.fail_time : std::max(latest_exit, c.fail_time);
    }
  }
  char buf[200];
  std::string out = "of the " + std::to_string(search.evaluated().size()) + " configurations evaluated, " +
                    std::to_string(no_solve) + " have no certified solve";
  if (closest != nullptr) {
    std::string violated;
    for (const auto& s : closest->solve.slacks) {
      if (s.slack >= 0.0) continue;
      std::snprintf(buf, sizeof buf, "%s by %.3g", s.name.c_str(), -s.slack);
      violated += (violated.empty() ? "" : ", ") + std::string(buf);
    }
    if (!violated.empty()) out += " (the closest violates " + violated + ")";
  }
  std::snprintf(buf, sizeof buf, ", %d are refuted by O4.nn_budget at a start state", budget);
  out += buf;
  if (!std::isnan(least_excess)) {
    std::snprintf(buf, sizeof buf, " (||F_free|| beyond W_M sqrt(N_h+1) + rho_M - d_F by %.4g N at least)", least_excess);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, ", %d have H_sat refuted by O3", saturation);
  out += buf;
  if (least_sat != nullptr) {
    std::snprintf(buf, sizeof buf, " (%s REFUTED, sup|tau_c| beyond tau_bar by %.4g %s at least)",
                  least_sat->saturation.id.c_str(), least_sat->saturation.excess, least_sat->saturation.unit.c_str());
    out += buf;
  }
  std::snprintf(buf, sizeof buf, ", %d leave the attitude envelope on the run (A0)", envelope);
  out += buf;
  if (!std::isnan(latest_exit)) {
    std::snprintf(buf, sizeof buf, " (at t = %.3g s at the latest)", latest_exit);
    out += buf;
  }
  return out;
}

}  // namespace

std::string TuneUncoveredBy(const Scenario& sc) {
  if (std::string why = verification::UncoveredBy(sc.fleet, sc.formation); !why.empty()) return why;
  for (std::size_t i = 0; i < sc.formation.vehicles.size() && i < sc.fleet.size(); ++i) {
    if (sc.formation.vehicles[i].compensation) {
      return "vehicle " + sc.fleet[i].name + " uses 'compensation: nominal'; tune searches the gains of the "
             "paper's law only (verify certifies the compensated law, docs/theory.md section 4.10)";
    }
  }
  return "";
}

TuneReport RunTunePipeline(const TuneRequest& rq) {
  const auto t_start = Clock::now();
  const Scenario& sc = rq.scenario;
  if (sc.controller != ControllerKind::kFormation) {
    throw TuneInputError("tune needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  if (const std::string why = TuneUncoveredBy(sc); !why.empty()) throw TuneInputError("tune: " + why);
  EnsureWritableDirectory(rq.out_dir);
  // By default the solve gets no floor from the fitted W* (ReportHead says why) and the
  // check is reported on the tuned run instead.
  const double w_star = FitWStar(sc);
  if (rq.w_star_floor && !std::isfinite(w_star)) {
    throw TuneInputError("--w-star-floor: the run of " + sc.display_path + " failed, so there is no fitted W*");
  }
  const double floor = rq.w_star_floor ? w_star : 0.0;
  CertifiedSolve solve = SolveCertified(sc, floor);
  TuneReport report = ReportHead(rq, w_star, floor, solve.full);
  if (!solve.full.solved || !solve.full.feasible) return WriteTuneJson(rq, report);

  report.searched.emplace();
  OuterSearch& search = *solve.search;
  const int chosen = RunOuterSearch(rq, solve.full, &search, &*report.searched);
  if (chosen < 0 || !At(search, chosen).counts()) {
    report.searched->infeasibility = InfeasibilityArgument(search);
    return WriteTuneJson(rq, report);
  }
  SweepReport* sweep = report.searched->sweep ? &*report.searched->sweep : nullptr;
  report.tuned = ReverifyChosen(rq, search, At(search, chosen), t_start, sweep);
  if (sweep != nullptr && rq.draw_pareto) DrawPareto(rq, &report);
  return WriteTuneJson(rq, report);
}

}  // namespace tuning
}  // namespace auvform

#include "run/adversary_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "adversary/witness.hpp"
#include "run/certificate_run.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"
#include "common/atomic_file.hpp"
#include "common/version.hpp"
#include "scenario/scenario_adversary.hpp"

namespace auvform {

using namespace auvform::adversary;

SearchSettings AdversarySettings(const AdversaryConfig& c, std::vector<Optimizer> optimizers, bool gradient_check,
                                 const std::string& dir) {
  SearchSettings s;
  s.optimizers = std::move(optimizers);
  s.starts = c.starts;
  s.budget_seconds = c.budget;
  s.seed = c.seed;
  s.max_iter = c.max_iter;
  s.gradient_check = c.gradient_check && gradient_check;
  if (!dir.empty()) s.log_stem = dir + "/.ipopt-start";
  return s;
}

ReportContext AdversaryContext(const Scenario& sc) {
  return ReportContext{sc.name, sc.display_path, sc.hash, std::string(AuvformVersion()),
                       "worst_disturbance.csv", "worst_disturbance.json"};
}

WindowBoundMeeting MeetAdversaryWindow(const Scenario& sc, const AdversaryProblem& problem, const WitnessRun& witness) {
  WindowBoundMeeting m;
  m.horizon = problem.config().horizon;
  m.window_start = m.horizon - problem.config().window;
  m.found = witness.window_max_error;
  if (sc.controller != ControllerKind::kFormation) {
    m.reason = "not a formation scenario";
    return m;
  }
  verification::VerificationInputs in = ScenarioVerificationInputs(sc);
  verification::SetWindowStart(&in, m.window_start);
  m.has_bound = true;
  m.derivation_proved = true;
  for (const verification::VehicleGroup& g : in.groups) {
    const verification::Obligation o4 = verification::RunO4(g, false);
    const verification::O4Claims c = verification::O4Claims::FromJson(o4.claims);
    if (!c.e_bound_window) {
      m.has_bound = false;
      m.reason = o4.id + ": no certified level {V <= V_bar}" +
                 (c.criterion != Tribool::kTrue ? " (c >= min lambda * min k_p)" : std::string());
      return m;
    }
    m.bound = std::max(m.bound, c.e_bound_window->hi);
    m.derivation_proved = m.derivation_proved && o4.verdict == Verdict::kProved;
  }
  return m;
}

nlohmann::ordered_json WindowBoundMeeting::ToJson() const {
  nlohmann::ordered_json j;
  j["window"] = {window_start, horizon};
  j["found_max_error"] = found;
  j["bound"] = has_bound ? nlohmann::ordered_json(bound) : nlohmann::ordered_json(nullptr);
  if (!has_bound) {
    j["reason"] = reason;
    return j;
  }
  j["bound_over_found"] = found > 0.0 ? nlohmann::ordered_json(bound / found) : nlohmann::ordered_json(nullptr);
  j["beyond"] = found > bound;
  j["derivation"] = derivation_proved ? "PROVED" : "INCONCLUSIVE";
  j["hypotheses"] = "not decided here: `auvform verify` decides H_sat, A_rho, A_NN and A0; the bound is "
                    "certified only where verify's O4 is PROVED";
  return j;
}

nlohmann::ordered_json FinishedAdversaryJson(const Scenario& sc, const AdversaryProblem& problem,
                                             const SearchSettings& settings, const SearchReport& report,
                                             const AdversaryOutcome& outcome) {
  nlohmann::ordered_json j = AdversaryJson(problem, settings, report, outcome.witness, outcome.o6, AdversaryContext(sc));
  j["window_bound"] = outcome.window.ToJson();
  return j;
}

AdversaryOutcome FinishAdversary(const std::string& dir, const Scenario& sc, const AdversaryProblem& problem,
                                 const SearchSettings& settings, const SearchReport& report) {
  AdversaryOutcome out;
  out.witness = problem.RunWitness(report.best_p);
  out.o6 = EvaluateO6(problem, report.best_p, out.witness);
  out.window = MeetAdversaryWindow(sc, problem, out.witness);
  if (dir.empty()) return out;
  WriteFileAtomic(dir + "/worst_disturbance.csv", WitnessCsv(problem, report.best_p));
  const WitnessInfo info{sc.name, sc.hash, OptimizerName(report.best_method), out.witness.J};
  WriteFileAtomic(dir + "/worst_disturbance.json", WitnessSidecar(problem, report.best_p, info).dump(2) + "\n");
  if (!report.ipopt_log.empty()) WriteFileAtomic(dir + "/ipopt.log", report.ipopt_log);
  WriteFileAtomic(dir + "/adversary.json", FinishedAdversaryJson(sc, problem, settings, report, out).dump(2) + "\n");
  return out;
}

void WriteInterruptedAdversary(const std::string& dir, const Scenario& sc, const AdversaryProblem& problem,
                               const SearchSettings& settings, const SearchReport& report) {
  const bool has_best = std::isfinite(report.best_J);
  WitnessRun witness;
  witness.J = has_best ? report.best_J : 0.0;
  O6Result o6;
  o6.reason = "not evaluated: the search was interrupted";
  nlohmann::ordered_json j = AdversaryJson(problem, settings, report, witness, o6, AdversaryContext(sc));
  j["status"] = "interrupted";
  j["partial"] = true;
  j["interrupted"] = true;
  if (has_best) {
    WriteFileAtomic(dir + "/worst_disturbance.csv", WitnessCsv(problem, report.best_p));
    const WitnessInfo info{sc.name, sc.hash, OptimizerName(report.best_method), report.best_J};
    WriteFileAtomic(dir + "/worst_disturbance.json", WitnessSidecar(problem, report.best_p, info).dump(2) + "\n");
  } else {
    j["witness"] = nullptr;
  }
  WriteFileAtomic(dir + "/adversary.json", j.dump(2) + "\n");
  for (int k = 0; k < settings.starts; ++k) {  // an Ipopt log left open by the interruption
    std::remove((settings.log_stem + "-" + std::to_string(k) + ".log").c_str());
  }
}

void AdversaryProgressPrinter::Finish() {
  if (tty_ && shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

void AdversaryProgressPrinter::operator()(const Progress& p) {
  const std::string key = p.phase + std::to_string(p.start);
  if (!tty_ && key == last_) return;
  last_ = key;
  char where[64] = "";
  if (p.starts > 0 && p.start > 0) std::snprintf(where, sizeof where, " start %d/%d", p.start, p.starts);
  char best[48] = "-";
  if (std::isfinite(p.best_J)) std::snprintf(best, sizeof best, "%.6g m^2", p.best_J);
  char eta[48] = "ETA not yet measured";  // before the stage's first unit of work
  if (std::isfinite(p.eta)) std::snprintf(eta, sizeof eta, "ETA %.0f s", p.eta);
  std::fprintf(stderr, "%sadversary: %s%s, best J = %s, %.0f s elapsed, %s%s", tty_ ? "\r\033[K" : "",
               p.phase.c_str(), where, best, p.elapsed, eta, tty_ ? "" : "\n");
  std::fflush(stderr);
  shown_ = true;
}

ReplayOutcome ReplayWitness(const Scenario& sc, const std::string& csv_path) {
  AdversaryConfig config = AdversaryConfigOf(sc);
  const Sidecar sidecar = ReadSidecar(SidecarPath(csv_path), sc.hash);
  config.objective = sidecar.objective;
  config.peak_exponent = sidecar.peak_exponent;
  const AdversaryProblem problem(sc.fleet, sc.formation, sc.integrator, config);
  const Eigen::VectorXd p = ReadWitness(problem, csv_path, sidecar);
  ReplayOutcome out;
  out.objective = config.objective;
  out.run = problem.RunWitness(p);
  out.J = out.run.J;
  out.recorded = sidecar.info.J;
  out.relative = std::fabs(out.J - out.recorded) / std::max(std::fabs(out.recorded), 1e-300);
  out.reproduced = out.relative <= kReplayTolerance;
  return out;
}

}  // namespace auvform

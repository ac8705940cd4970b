// One campaign sample (campaign/sample.hpp).
#include "campaign/sample.hpp"
#include "run/certificate_run.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common/interrupt.hpp"
#include "controller/gains.hpp"
#include "lyapunov/trajectory_monitor.hpp"
#include "run/budgeted_adversary.hpp"
#include "run/run_scenario.hpp"
#include "verification/inputs.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The channel's sinusoid with every amplitude scaled (kAmplitudeScale) or every phase
/// shifted (kPhaseOffset); other signal classes have neither and are left as they are.
void ChangeChannel(VehicleDisturbance* d, int channel, FieldKind kind, double value, double horizon) {
  SignalSpec spec = d->channel[channel].spec();
  auto* s = std::get_if<SinusoidSignal>(&spec);
  if (s == nullptr) return;
  for (auto& term : s->terms) {
    if (kind == FieldKind::kAmplitudeScale) term.amplitude *= value;
    if (kind == FieldKind::kPhaseOffset) term.phase += value;
  }
  d->channel[channel] = DisturbanceChannel(spec, d->bound[channel], horizon);  // throws above the bound
}

}  // namespace

Scenario SampleScenario(const CampaignConfig& c, int k, std::vector<double>* values) {
  Scenario sc = c.base;
  std::mt19937_64 gen(DeriveSeed(c.seed, static_cast<std::uint64_t>(k), 0));
  values->clear();
  for (const Variation& v : c.vary) {
    double shared = 0.0;
    if (v.shared) {
      shared = v.distribution.Draw(gen);
      values->push_back(shared);
    }
    for (int i : v.vehicles) {
      double x = shared;
      if (!v.shared) {
        x = v.distribution.Draw(gen);
        values->push_back(x);
      }
      VehicleConfig& vc = sc.fleet[static_cast<std::size_t>(i)];
      switch (v.kind) {
        case FieldKind::kInitialOffset: vc.initial[v.index] += x; break;
        case FieldKind::kParameterScale:
          // The plant changes; the controller's nominal model stays the scenario's.
          if (!vc.nominal) vc.nominal = vc.params;
          vc.params.*kAuvParams[v.index].field *= x;
          break;
        case FieldKind::kAmplitudeScale:
        case FieldKind::kPhaseOffset:
          ChangeChannel(&vc.disturbance, v.index, v.kind, x, sc.integrator.t_final);
          break;
        case FieldKind::kGain: SetGainEverywhere(sc.formation.vehicles[static_cast<std::size_t>(i)], kGains[v.index], x); break;
      }
    }
  }
  // Gauss–Markov currents keep their scenario seeds: a campaign varies what its file
  // names, nothing else.
  return sc;
}

namespace {

/// The run's peak commanded torques and saturated time over the fleet, and its late error.
void RecordRun(const RunResult& run, int vehicles, SampleResult* r) {
  for (int v = 0; v < vehicles; ++v) {
    const VehicleRunStats& s = run.recorder->stats(v);
    for (int ch = 0; ch < 3; ++ch) {
      r->peak_tau[ch] = std::max(r->peak_tau[ch], s.peak_tau_commanded[ch]);
      r->saturated_time += s.saturated_time[ch];
    }
  }
  r->late_error = run.recorder->FleetLateErrorMax().value_or(kNaN);
}

/// The run's sample that refutes A_NN with A_rho's budget, the line `auvform lyapunov` prints.
void RecordBudgetRefutation(const lyapunov::FleetVerdicts& f, SampleResult* r) {
  if (f.budget_vehicle.empty()) return;
  r->budget_refutation = BudgetRefutation{f.budget_vehicle, f.budget.t, f.budget.free_force_norm,
                                          f.budget.nn_cover, f.budget.rho_max, f.budget.excess};
}

/// The Lyapunov monitor's sampled checks over the fleet, the verdicts `auvform lyapunov`
/// prints for the same run (the envelope INCONCLUSIVE when no envelope exists).
void RecordMonitor(const lyapunov::MonitorResult& m, SampleResult* r) {
  const lyapunov::FleetVerdicts f = lyapunov::SummarizeFleet(m);
  RecordBudgetRefutation(f, r);
  r->verdicts[check::LyapunovEnvelope()] = f.envelope;
  if (f.envelope == Verdict::kInconclusive) r->reasons[check::LyapunovEnvelope()] = f.envelope_reason;
  r->verdicts[check::LyapunovA0()] = f.a0;
  r->verdicts[check::LyapunovANN()] = f.a_nn;
  r->verdicts[check::LyapunovARho()] = f.a_rho;
}

/// A PROVED that rests on A_NN (O4's bound) or states it (O4.nn_budget) is INCONCLUSIVE for
/// a sample whose own run refutes A_NN with A_rho's budget: no bound of a configuration is
/// counted as certified where its run refutes the hypothesis.
Verdict RunAllowed(const verification::Obligation& o, const SampleResult& r) {
  if (o.verdict != Verdict::kProved || !r.budget_refutation) return o.verdict;
  bool rests = o.recipe == verification::recipe::kO4NnBudget;
  for (const verification::Hypothesis& h : o.hypotheses) rests = rests || h.name == "A_NN";
  return rests ? Verdict::kInconclusive : o.verdict;
}

/// Every obligation's verdict of the drawn scenario, within the campaign's budget.
void RecordVerify(const CampaignConfig& c, const Scenario& sc, SampleResult* r) {
  const auto in = ScenarioVerificationInputs(sc);
  verification::VerifyOptions vo;
  vo.budget_seconds = c.verify_budget;
  vo.threads = 1;  // one sample per process: the ranks are the parallelism
  const verification::VerifyResult vr = verification::RunAllObligations(in, vo);
  for (const auto& o : vr.obligations) {
    const CheckId id = check::Verify(o.id);
    r->verdicts[id] = RunAllowed(o, *r);
    if (r->verdicts[id] != Verdict::kInconclusive) continue;
    r->reasons[id] = o.verdict == Verdict::kInconclusive
                         ? verification::VerdictReason(o)
                         : "certified PROVED, but it states or rests on A_NN, which this sample's run refutes with "
                           "A_rho's budget";
  }
}

/// The budgeted adversary's J* and O6; false (with r->error) when it could not run.
bool RecordAdversary(const CampaignConfig& c, const Scenario& sc, SampleResult* r) {
  const BudgetedAdversary a = RunBudgetedAdversary(sc, c.adversary_budget, c.adversary_iterations);
  if (!a.ran) {
    r->error = "adversary not run: " + a.why_not;
    return false;
  }
  r->j_star = a.j_star;
  r->adversary_status = a.ipopt_status;
  r->verdicts[check::AdversaryO6()] = a.o6;
  if (a.o6 == Verdict::kInconclusive) r->reasons[check::AdversaryO6()] = a.o6_reason;
  return true;
}

}  // namespace

SampleResult RunSample(const CampaignConfig& c, int k) {
  const auto start = std::chrono::steady_clock::now();
  SampleResult r;
  r.k = k;
  r.late_error = kNaN;
  r.j_star = kNaN;
  auto finish = [&]() {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  Scenario sc;
  try {
    sc = SampleScenario(c, k, &r.values);
  } catch (const std::invalid_argument& e) {
    r.error = std::string("the drawn scenario is invalid: ") + e.what();
    return finish();
  }
  std::unique_ptr<lyapunov::TrajectoryMonitor> monitor;
  RunOptions options;
  try {
    if (c.Has(Analysis::kLyapunov)) {
      monitor = std::make_unique<lyapunov::TrajectoryMonitor>(sc.fleet, sc.formation, sc.integrator);
      options.extra_observer = monitor->AsObserver();
    }
  } catch (const std::invalid_argument& e) {
    r.error = std::string("the drawn controller is invalid: ") + e.what();
    return finish();
  }
  const RunResult run = RunScenario(sc, options);
  if (run.interrupted) throw Interrupted(run.error);
  RecordRun(run, static_cast<int>(sc.fleet.size()), &r);
  if (run.failed) {
    // What the monitor sampled before the stop are states of this configuration too.
    if (monitor) RecordBudgetRefutation(lyapunov::SummarizeFleet(monitor->Finish(false)), &r);
    r.error = run.error.substr(0, run.error.find('\n'));
    return finish();
  }
  try {
    if (monitor) RecordMonitor(monitor->Finish(true), &r);
    if (c.Has(Analysis::kVerify)) RecordVerify(c, sc, &r);
    if (c.Has(Analysis::kAdversary) && !RecordAdversary(c, sc, &r)) return finish();
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    r.error = std::string("analysis failed: ") + e.what();
    return finish();
  }
  r.ok = true;
  return finish();
}

std::string RerunCommand(const CampaignConfig& c, int k) {
  return "./auvform campaign " + c.display_path + " --sample " + std::to_string(k) + " --out out/sample-" +
         std::to_string(k);
}

}  // namespace campaign
}  // namespace auvform

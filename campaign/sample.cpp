// One campaign sample (campaign/sample.hpp).
#include "campaign/sample.hpp"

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
#include "verification/run.hpp"

namespace auvform {
namespace campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double AuvParams<double>::*const kParamFields[10] = {
    &AuvParams<double>::m11, &AuvParams<double>::m22, &AuvParams<double>::m33, &AuvParams<double>::m55,
    &AuvParams<double>::m66, &AuvParams<double>::d11, &AuvParams<double>::d22, &AuvParams<double>::d33,
    &AuvParams<double>::d55, &AuvParams<double>::d66};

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

/// null for NaN (JSON has no NaN), the number otherwise.
nlohmann::json JsonOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double NumberOf(const nlohmann::json& j) { return j.is_null() ? kNaN : j.get<double>(); }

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
        case FieldKind::kParameterScale: vc.params.*kParamFields[v.index] *= x; break;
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

nlohmann::json SampleResult::ToJson() const {
  nlohmann::json v = nlohmann::json::array();
  for (double x : values) v.push_back(JsonOrNull(x));
  return {{"k", k},
          {"ok", ok},
          {"error", ok ? nlohmann::json(nullptr) : nlohmann::json(error)},
          {"values", v},
          {"late_error_m", JsonOrNull(late_error)},
          {"peak_tau", {JsonOrNull(peak_tau[0]), JsonOrNull(peak_tau[1]), JsonOrNull(peak_tau[2])}},
          {"saturated_time_s", JsonOrNull(saturated_time)},
          {"verdicts", verdicts},
          {"J_star_m2", JsonOrNull(j_star)},
          {"adversary_ipopt_status", adversary_status.empty() ? nlohmann::json(nullptr) : nlohmann::json(adversary_status)},
          {"seconds", seconds}};
}

SampleResult SampleResult::FromJson(const nlohmann::json& j) {
  SampleResult r;
  r.k = j.at("k").get<int>();
  r.ok = j.at("ok").get<bool>();
  if (!r.ok) r.error = j.at("error").get<std::string>();
  for (const auto& x : j.at("values")) r.values.push_back(NumberOf(x));
  r.late_error = NumberOf(j.at("late_error_m"));
  for (int c = 0; c < 3; ++c) r.peak_tau[c] = NumberOf(j.at("peak_tau").at(static_cast<std::size_t>(c)));
  r.saturated_time = NumberOf(j.at("saturated_time_s"));
  r.verdicts = j.at("verdicts").get<std::map<std::string, std::string>>();
  r.j_star = NumberOf(j.at("J_star_m2"));
  const auto status = j.find("adversary_ipopt_status");  // absent in logs of earlier versions
  if (status != j.end() && status->is_string()) r.adversary_status = status->get<std::string>();
  r.seconds = j.at("seconds").get<double>();
  return r;
}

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
  for (int v = 0; v < static_cast<int>(sc.fleet.size()); ++v) {
    const VehicleRunStats& s = run.recorder->stats(v);
    for (int ch = 0; ch < 3; ++ch) {
      r.peak_tau[ch] = std::max(r.peak_tau[ch], s.peak_tau_commanded[ch]);
      r.saturated_time += s.saturated_time[ch];
    }
  }
  r.late_error = run.recorder->FleetLateErrorMax().value_or(kNaN);
  if (run.failed) {
    r.error = run.error.substr(0, run.error.find('\n'));
    return finish();
  }
  try {
    if (monitor) {
      const lyapunov::MonitorResult m = monitor->Finish(true);
      bool envelope = true, a0 = true, w = true, rho = true;
      for (const auto& v : m.vehicles) {
        envelope = envelope && !v.envelope.violated;
        a0 = a0 && v.a0.held;
        w = w && v.assumptions.w_held;
        rho = rho && v.assumptions.rho_held;
      }
      auto sampled = [](bool held) { return std::string(held ? "NOT REFUTED" : "REFUTED"); };
      r.verdicts["lyapunov.envelope"] = sampled(envelope);
      r.verdicts["lyapunov.A0"] = sampled(a0);
      r.verdicts["lyapunov.A_NN"] = sampled(w);
      r.verdicts["lyapunov.A_rho"] = sampled(rho);
    }
    if (c.Has(Analysis::kVerify)) {
      const auto in = verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
      verification::VerifyOptions vo;
      vo.budget_seconds = c.verify_budget;
      vo.threads = 1;  // one sample per process: the ranks are the parallelism
      const verification::VerifyResult vr = verification::RunAllObligations(in, vo);
      for (const auto& o : vr.obligations) r.verdicts["verify." + o.id] = VerdictName(o.verdict);
    }
    if (c.Has(Analysis::kAdversary)) {
      const BudgetedAdversary a = RunBudgetedAdversary(sc, c.adversary_budget, c.adversary_iterations);
      if (a.ran) {
        r.j_star = a.j_star;
        r.adversary_status = a.ipopt_status;
        r.verdicts["adversary.O6"] = a.o6;
      } else {
        r.error = "adversary not run: " + a.why_not;
        return finish();
      }
    }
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

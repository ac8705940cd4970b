#include "tests/reliability/baseline_figures.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "verification/obligation.hpp"
#include "verification/results.hpp"

namespace auvform::baseline {
namespace {

using nlohmann::json;

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return json::parse(in);
}

void RunCommand(const std::string& binary, const std::string& args, const std::string& log) {
  const std::string cmd = "'" + binary + "' " + args + " >'" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("'auvform " + args + "' failed (exit status " + std::to_string(status) +
                             "); its output is in " + log);
  }
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void AddSimulation(const json& summary, std::vector<Figure>* out) {
  for (const json& v : summary.at("vehicles")) {
    const std::string p = "simulate." + v.at("name").get<std::string>() + ".";
    out->push_back({p + "late_error_max", v.at("late_error_max"), "m"});
    out->push_back({p + "settle_time", v.at("settle_time"), "s"});
    for (const char* k : {"u", "q", "r"}) {
      const std::string unit = std::string(k) == "u" ? "N" : "N*m";
      out->push_back({p + "peak_tau." + k, v.at("peak_tau").at(k), unit});
      out->push_back({p + "saturated_time." + k, v.at("saturated_time").at(k), "s"});
    }
  }
}

void AddLyapunov(const json& lyapunov, std::vector<Figure>* out) {
  for (const json& v : lyapunov.at("vehicles")) {
    const std::string p = "lyapunov." + v.at("name").get<std::string>() + ".";
    const json& sg = v.at("semi_global");
    out->push_back({p + "verdict", sg.at("verdict"), ""});
    out->push_back({p + "c", sg.at("c"), "W"});
    out->push_back({p + "threshold", sg.at("threshold"), "W"});
    out->push_back({p + "r_inf", v.at("r_inf"), "m/s"});
    const json& e = v.at("e_inf");
    out->push_back({p + "e_inf_max", e.is_array() ? json(*std::max_element(e.begin(), e.end())) : e, "m"});
  }
}

void AddVerification(const json& certificate, std::vector<Figure>* out) {
  namespace ver = verification;
  for (const ver::StoredObligation& o : ver::StoredObligationsOf(certificate)) {
    const std::string p = "verify." + o.id + ".";
    out->push_back({p + "verdict", VerdictName(o.verdict), ""});
    if (o.IsO3()) {
      const ver::O3Claims c = o.o3_claims();
      out->push_back({p + "attained", c.attained, o.margin_unit});
      out->push_back({p + "certified_sup", c.certified_sup, o.margin_unit});
    } else if (o.recipe == ver::recipe::kO4UltimateBound) {
      const ver::O4Claims c = o.o4_claims();
      out->push_back({p + "c", ver::NumberJson(c.c.hi), "W"});
      out->push_back({p + "threshold", ver::NumberJson(c.threshold.lo), "W"});
      if (c.r_inf) out->push_back({p + "r_inf", ver::NumberJson(c.r_inf->hi), "m/s"});
    } else if (o.recipe == ver::recipe::kO7Core) {
      const ver::O7Claims claims = o.o7_claims();
      for (const char* part : {"m2", "m1"}) {
        const ver::O7Level& m = claims.Of(part);
        out->push_back({p + part + ".certified", m.certified, ""});
        out->push_back({p + part + ".level", m.level, "W"});
        out->push_back({p + part + ".error_bound", m.error_bound, "m"});
      }
    }
  }
}

std::string Show(const json& j) { return j.is_null() ? "null" : j.dump(); }

}  // namespace

Outputs RunDefaultScenario(const std::string& binary, const std::string& dir) {
  Outputs o;
  o.verify_budget = kVerifyBudget;
  RunCommand(binary, "simulate --out '" + dir + "/simulate'", dir + "/simulate.log");
  RunCommand(binary, "lyapunov --out '" + dir + "/lyapunov'", dir + "/lyapunov.log");
  char budget[32];
  std::snprintf(budget, sizeof budget, "%g", kVerifyBudget);
  RunCommand(binary, std::string("verify --budget ") + budget + " --out '" + dir + "/verify'", dir + "/verify.log");
  o.summary = ReadJson(dir + "/simulate/summary.json");
  o.lyapunov = ReadJson(dir + "/lyapunov/lyapunov.json");
  o.certificate = ReadJson(dir + "/verify/certificate.json");
  return o;
}

std::vector<Figure> CollectFigures(const Outputs& outputs) {
  std::vector<Figure> figures;
  AddSimulation(outputs.summary, &figures);
  AddLyapunov(outputs.lyapunov, &figures);
  AddVerification(outputs.certificate, &figures);
  return figures;
}

Tolerance DefaultTolerance(const std::string& name) {
  if (EndsWith(name, ".verdict") || EndsWith(name, ".certified")) return {0.0, 0.0, "exact"};
  if (Contains(name, ".saturated_time.") || EndsWith(name, ".settle_time")) {
    return {0.02, 0.0, "a sum of 0.01 s RK4 steps: two steps for a torque or error that grazes its threshold"};
  }
  if (name.rfind("simulate.", 0) == 0) {
    return {1e-9, 1e-6, "deterministic fixed-step RK4 (bit-identical across runs, determinism_test); the "
                        "margin absorbs only last-bit changes of another compiler or flags"};
  }
  if (name.rfind("lyapunov.", 0) == 0 || EndsWith(name, ".attained") ||
      (Contains(name, "O4.") && !EndsWith(name, ".verdict"))) {
    return {1e-12, 1e-9, "closed-form values of the scenario's constants, or a point evaluation"};
  }
  if (EndsWith(name, ".certified_sup") || EndsWith(name, ".level") || EndsWith(name, ".error_bound")) {
    return {0.0, 1e-9, "an interval search that ends well inside its wall-time budget (O3 < 0.1 s, O7 ~1 s "
                       "of 5 s on 2 cores), so its bound is reproducible; a machine slow enough to hit the "
                       "budget certifies a looser bound, which is flagged"};
  }
  return {0.0, 1e-9, "default"};
}

nlohmann::ordered_json MakeBaseline(const Outputs& outputs, const std::vector<Figure>& figures,
                                    const json& previous) {
  nlohmann::ordered_json list = nlohmann::ordered_json::object();
  for (const Figure& f : figures) {
    Tolerance t = DefaultTolerance(f.name);
    if (previous.is_object() && previous.contains("figures") && previous["figures"].contains(f.name)) {
      const json& old = previous["figures"][f.name];
      t = {old.value("abs", t.abs), old.value("rel", t.rel), old.value("why", t.why)};
    }
    list[f.name] = {{"value", f.value}, {"unit", f.unit}, {"abs", t.abs}, {"rel", t.rel}, {"why", t.why}};
  }
  return {{"format", "auvform-baseline/1"},
          {"scenario", outputs.summary.at("scenario")},
          {"scenario_hash", outputs.summary.at("scenario_hash")},
          {"generated_by", outputs.summary.at("version")},
          {"commands", {"auvform simulate", "auvform lyapunov",
                        "auvform verify --budget " + std::to_string(static_cast<int>(outputs.verify_budget))}},
          {"rule", "a figure passes when |new - old| <= abs + rel * |old|; verdicts, booleans and null "
                   "must match exactly. Regenerate on purpose with scripts/update-baseline; the test "
                   "(tests/reliability/baseline_test.cpp) never writes this file."},
          {"figures", list}};
}

std::vector<std::string> CompareWithBaseline(const json& baseline, const std::vector<Figure>& figures) {
  std::vector<std::string> drift;
  const json& old = baseline.at("figures");
  std::map<std::string, const Figure*> now;
  for (const Figure& f : figures) now[f.name] = &f;
  for (const auto& [name, entry] : old.items()) {
    const auto it = now.find(name);
    if (it == now.end()) {
      drift.push_back(name + ": in the baseline (" + Show(entry.at("value")) + ") but no longer computed");
      continue;
    }
    const json& a = entry.at("value");
    const json& b = it->second->value;
    const double abs = entry.value("abs", 0.0), rel = entry.value("rel", 0.0);
    bool ok = a == b;
    if (a.is_number() && b.is_number()) {
      const double x = a.get<double>(), y = b.get<double>();
      ok = std::fabs(y - x) <= abs + rel * std::fabs(x);
    }
    if (!ok) {
      std::ostringstream s;
      s.precision(10);
      s << name << ": baseline " << Show(a) << ", now " << Show(b) << " (tolerance abs " << abs << " + rel "
        << rel << " * |old|; " << entry.value("why", std::string()) << ")";
      drift.push_back(s.str());
    }
  }
  for (const Figure& f : figures) {
    if (!old.contains(f.name)) drift.push_back(f.name + ": new figure " + Show(f.value) + ", not in the baseline");
  }
  return drift;
}

}  // namespace auvform::baseline

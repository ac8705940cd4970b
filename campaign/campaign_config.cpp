// Campaign files (campaign/campaign_config.hpp).
#include "campaign/campaign_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "controller/gains.hpp"
#include "verification/inputs.hpp"
#include "scenario/node_reader.hpp"
#include "common/sha256.hpp"

namespace auvform {
namespace campaign {
namespace {

const std::vector<std::string> kStates = {"x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r"};
const char* const kStateUnits[10] = {"m", "m", "m", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s"};
/// The masses and linear dampings of kAuvParams (its first ten entries), by key.
const std::vector<std::string> kParams = [] {
  std::vector<std::string> keys;
  for (int k = 0; k < 10; ++k) keys.push_back(kAuvParams[k].key);
  return keys;
}();
const std::vector<std::string> kChannels = {"u", "v", "w", "q", "r"};

/// A scale of a plant parameter must keep every sample inside a vehicle's declared
/// model-uncertainty class: base plant × the support's ends within nominal·[1 + lo, 1 + hi].
void CheckInsideClass(const Variation& v, const Scenario& base, const NodeReader& n) {
  const Distribution& d = v.distribution;
  const double a = d.kind == Distribution::Kind::kUniform ? d.a : *std::min_element(d.choices.begin(), d.choices.end());
  const double b = d.kind == Distribution::Kind::kUniform ? d.b : *std::max_element(d.choices.begin(), d.choices.end());
  const auto k = static_cast<std::size_t>(v.index);
  for (int i : v.vehicles) {
    const VehicleConfig& veh = base.fleet[static_cast<std::size_t>(i)];
    if (!veh.uncertainty.Declared()) continue;
    const double plant = veh.params.*kAuvParams[k].field;
    const double nominal = (veh.nominal ? *veh.nominal : veh.params).*kAuvParams[k].field;
    const double lo = nominal * (1.0 + veh.uncertainty.lo[k]), hi = nominal * (1.0 + veh.uncertainty.hi[k]);
    if (plant * a >= lo && plant * b <= hi) continue;
    n.Get("distribution", "").Fail(
        "scale factors that keep " + veh.name + "'s " + kAuvParams[k].key + " inside its uncertainty class [" +
        PlainDecimal(lo) + ", " + PlainDecimal(hi) + "] " + kAuvParams[k].unit + " (plant " +
        PlainDecimal(plant) + "): factors in [" + PlainDecimal(lo / plant) + ", " + PlainDecimal(hi / plant) + "]");
  }
}
/// The gains a campaign samples (controller/gains.hpp), by key.
const std::vector<std::string> kSampledGains = [] {
  std::vector<std::string> keys;
  for (const GainSpec& g : kGains) {
    if (g.Has(gain_use::kCampaign)) keys.push_back(g.key);
  }
  return keys;
}();

/// The 53 high bits as a double in [0, 1).
double Unit(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

std::string Num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

Distribution ReadDistribution(const NodeReader& n) {
  if (!n.IsMap()) n.Fail("a mapping with one of uniform: [lo, hi], normal: [mean, sd], choice: [v1, v2, ...]");
  n.CheckKeys({"uniform", "normal", "choice"});
  Distribution d;
  int count = 0;
  if (const auto u = n.Find("uniform")) {
    const std::vector<double> v = u->Numbers(AnyNumber(""), 2);
    if (!(v[0] < v[1])) u->Fail("[lo, hi] with lo < hi");
    d = {Distribution::Kind::kUniform, v[0], v[1], {}};
    ++count;
  }
  if (const auto nn = n.Find("normal")) {
    const std::vector<double> v = nn->Numbers(AnyNumber(""), 2);
    if (!(v[1] > 0.0)) nn->Fail("[mean, sd] with sd > 0");
    d = {Distribution::Kind::kNormal, v[0], v[1], {}};
    ++count;
  }
  if (const auto c = n.Find("choice")) {
    d = {Distribution::Kind::kChoice, 0.0, 0.0, c->Numbers(AnyNumber(""), 0, 1)};
    ++count;
  }
  if (count != 1) n.Fail("exactly one of uniform, normal, choice");
  return d;
}

Variation ReadVariation(const NodeReader& n, const Scenario& base) {
  if (!n.IsMap()) n.Fail("a mapping with field, distribution and optionally vehicles, shared");
  n.CheckKeys({"field", "distribution", "vehicles", "shared"});
  Variation v;
  const NodeReader field = n.Get("field", "initial.S, params.P, disturbance.C.amplitude, disturbance.C.phase or gains.G");
  v.field = field.String();
  const auto dot = v.field.find('.');
  const std::string group = v.field.substr(0, dot);
  const std::string rest = dot == std::string::npos ? "" : v.field.substr(dot + 1);
  auto index_of = [](const std::vector<std::string>& names, const std::string& s) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == s) return static_cast<int>(i);
    }
    return -1;
  };
  auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (const auto& x : names) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (group == "initial" && index_of(kStates, rest) >= 0) {
    v.kind = FieldKind::kInitialOffset;
    v.index = index_of(kStates, rest);
    v.unit = kStateUnits[v.index];
  } else if (group == "params" && index_of(kParams, rest) >= 0) {
    v.kind = FieldKind::kParameterScale;
    v.index = index_of(kParams, rest);
    v.unit = "-";
  } else if (group == "disturbance" && rest.size() > 2 && index_of(kChannels, rest.substr(0, 1)) >= 0 &&
             (rest.substr(1) == ".amplitude" || rest.substr(1) == ".phase")) {
    v.kind = rest.substr(1) == ".amplitude" ? FieldKind::kAmplitudeScale : FieldKind::kPhaseOffset;
    v.index = index_of(kChannels, rest.substr(0, 1));
    v.unit = v.kind == FieldKind::kAmplitudeScale ? "-" : "rad";
  } else if (group == "gains" && index_of(kSampledGains, rest) >= 0) {
    if (base.controller != ControllerKind::kFormation) field.Fail("a field of a formation scenario (gains.*)");
    v.kind = FieldKind::kGain;
    v.index = static_cast<int>(FindGain(rest) - kGains);  // its entry of kGains
    v.unit = "as in the control block";
  } else {
    field.Fail("initial.{" + list(kStates) + "}, params.{" + list(kParams) + "}, disturbance.{" + list(kChannels) +
               "}.{amplitude, phase} or gains.{" + list(kSampledGains) + "}");
  }
  v.distribution = ReadDistribution(n.Get("distribution", "uniform: [lo, hi], normal: [mean, sd] or choice: [...]"));
  if (v.kind == FieldKind::kParameterScale || v.kind == FieldKind::kAmplitudeScale) {
    const Distribution& d = v.distribution;
    const bool positive = d.kind == Distribution::Kind::kUniform ? d.a >= 0.0
                          : d.kind == Distribution::Kind::kChoice
                              ? std::all_of(d.choices.begin(), d.choices.end(), [](double c) { return c >= 0.0; })
                              : false;
    if (!positive) n.Get("distribution", "").Fail("a distribution of scale factors >= 0 (uniform or choice)");
  }
  const int count = static_cast<int>(base.fleet.size());
  if (const auto vs = n.Find("vehicles")) {
    if (vs->IsWord("all")) {
      for (int i = 0; i < count; ++i) v.vehicles.push_back(i);
    } else {
      for (const NodeReader& item : vs->Items("all or a list of vehicle names or indices")) {
        int found = -1;
        const std::string s = item.String("a vehicle name or index");
        for (int i = 0; i < count; ++i) {
          if (base.fleet[static_cast<std::size_t>(i)].name == s || std::to_string(i) == s) found = i;
        }
        if (found < 0) item.Fail("one of the base scenario's vehicles (a name or an index 0.." + std::to_string(count - 1) + ")");
        v.vehicles.push_back(found);
      }
    }
  } else {
    for (int i = 0; i < count; ++i) v.vehicles.push_back(i);
  }
  if (const auto s = n.Find("shared")) v.shared = s->Bool();
  if (v.kind == FieldKind::kParameterScale) CheckInsideClass(v, base, n);
  return v;
}

}  // namespace

double Distribution::Draw(std::mt19937_64& gen) const {
  switch (kind) {
    case Kind::kUniform:
      return a + (b - a) * Unit(gen);
    case Kind::kNormal: {
      const double u1 = 1.0 - Unit(gen);  // (0, 1]
      const double u2 = Unit(gen);
      return a + b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }
    case Kind::kChoice:
      return choices[static_cast<std::size_t>(Unit(gen) * static_cast<double>(choices.size()))];
  }
  return 0.0;
}

std::string Distribution::Text() const {
  if (kind == Kind::kUniform) return "uniform [" + Num(a) + ", " + Num(b) + "]";
  if (kind == Kind::kNormal) return "normal(" + Num(a) + ", " + Num(b) + ")";
  std::string s;
  for (double c : choices) s += (s.empty() ? "" : ", ") + Num(c);
  return "choice {" + s + "}";
}

const char* AnalysisName(Analysis a) {
  switch (a) {
    case Analysis::kSimulate: return "simulate";
    case Analysis::kLyapunov: return "lyapunov";
    case Analysis::kVerify: return "verify";
    case Analysis::kAdversary: return "adversary";
  }
  return "?";
}

bool CampaignConfig::Has(Analysis a) const { return std::find(analyses.begin(), analyses.end(), a) != analyses.end(); }

std::vector<std::string> CampaignConfig::ValueNames() const {
  std::vector<std::string> names;
  for (const auto& v : vary) {
    if (v.shared) {
      names.push_back(v.field);
      continue;
    }
    for (int i : v.vehicles) names.push_back(v.field + "@" + base.fleet[static_cast<std::size_t>(i)].name);
  }
  return names;
}

CampaignConfig LoadCampaignText(const std::string& text, const std::string& display_path, const std::string& base_dir) {
  CampaignConfig c;
  c.display_path = display_path;
  c.text = text;
  c.hash = Sha256Hex(text);
  const YAML::Node root = LoadYamlText(text, display_path);
  if (!root.IsMap()) {
    throw ScenarioError(display_path + ":1:1: a campaign file is a YAML mapping with the key 'campaign'");
  }
  try {
    const NodeReader top = NodeReader::Root(root, display_path);
    top.CheckKeys({"campaign"});
    const NodeReader n = top.Get("campaign", "a mapping with name, scenario, samples, seed, analyses and vary");
    if (!n.IsMap()) n.Fail("a mapping with name, scenario, samples, seed, analyses and vary");
    n.CheckKeys({"name", "scenario", "samples", "seed", "t_final", "analyses", "verify_budget", "adversary_budget",
                 "adversary_iterations", "vary"});
    c.name = n.Get("name", "a string").String();
    const NodeReader sc = n.Get("scenario", "builtin or the path of a scenario file (relative to this file)");
    c.scenario_ref = sc.String();
    try {
      if (c.scenario_ref == "builtin") {
        c.base = LoadBuiltinScenario();
      } else {
        const std::string path = c.scenario_ref.front() == '/' || base_dir.empty() ? c.scenario_ref
                                                                                   : base_dir + "/" + c.scenario_ref;
        std::ifstream probe(path);
        if (!probe) sc.Fail("builtin or a readable scenario file (relative to this file's folder)");
        c.base = LoadScenarioFile(path);
      }
    } catch (const ScenarioError& e) {
      sc.FailKey(std::string("the base scenario does not load: ") + e.what());
    }
    c.samples = static_cast<int>(n.Get("samples", "an integer in [1, 1000000]").Integer(1, 1000000, "an integer in [1, 1000000]"));
    c.seed = n.Get("seed", "an integer >= 0").Unsigned();
    if (const auto t = n.Find("t_final")) {
      const double tf = t->Number(Positive("s"));
      if (tf > c.base.integrator.t_final) t->Fail("at most the base scenario's t_final (" + Num(c.base.integrator.t_final) + " s)");
      c.base.integrator.t_final = tf;
    }
    if (const auto a = n.Find("analyses")) {
      c.analyses.clear();
      for (const NodeReader& item : a->Items("a list of simulate, lyapunov, verify, adversary")) {
        const std::string s = item.Choice({"simulate", "lyapunov", "verify", "adversary"});
        const Analysis x = s == "simulate" ? Analysis::kSimulate : s == "lyapunov" ? Analysis::kLyapunov
                           : s == "verify" ? Analysis::kVerify : Analysis::kAdversary;
        if (c.Has(x)) item.Fail("each analysis once");
        c.analyses.push_back(x);
      }
      if (c.analyses.empty()) a->Fail("at least one analysis");
      if (!c.Has(Analysis::kSimulate)) c.analyses.insert(c.analyses.begin(), Analysis::kSimulate);
    }
    if ((c.Has(Analysis::kLyapunov) || c.Has(Analysis::kVerify) || c.Has(Analysis::kAdversary)) &&
        c.base.controller != ControllerKind::kFormation) {
      n.Get("analyses", "").Fail("simulate only: the base scenario is open_loop");
    }
    if (c.Has(Analysis::kVerify)) {
      if (const std::string why = verification::UncoveredBy(c.base.fleet, c.base.formation); !why.empty()) {
        n.Get("analyses", "").Fail("no verify: in the base scenario, " + why);
      }
    }
    if (const auto b = n.Find("verify_budget")) c.verify_budget = b->Number(Positive("s"));
    if (const auto b = n.Find("adversary_budget")) c.adversary_budget = b->Number(Positive("s"));
    if (const auto b = n.Find("adversary_iterations")) {
      c.adversary_iterations = static_cast<int>(b->Integer(1, 100000, "an integer in [1, 100000] (Ipopt iterations)"));
    }
    if (const auto v = n.Find("vary")) {
      for (const NodeReader& item : v->Items("a list of {field, distribution, vehicles, shared}")) {
        c.vary.push_back(ReadVariation(item, c.base));
      }
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(display_path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": " + e.msg);
  }
  return c;
}

CampaignConfig LoadCampaignFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot read the campaign file");
  std::stringstream s;
  s << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return LoadCampaignText(s.str(), path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace campaign
}  // namespace auvform

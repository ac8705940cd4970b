// The `tune:` section of a scenario (scenario_tune.hpp).
#include "scenario/scenario_tune.hpp"

#include <algorithm>

#include "scenario/scenario_parts.hpp"

namespace auvform {

const std::vector<std::string>& TuneParameterNames() {
  static const std::vector<std::string> names = {
      "L", "kp", "kd", "lambda", "gamma_w", "kappa_w", "w_max", "gamma_v", "kappa_v", "v_max",
      "gamma_rho", "kappa_rho", "rho_max", "epsilon"};
  return names;
}

std::array<double, 2> DefaultTuneRange(const std::string& name) {
  static const std::map<std::string, std::array<double, 2>> ranges = {
      {"L", {0.1, 10.0}},         {"kp", {1.0, 500.0}},       {"kd", {1.0, 500.0}},
      {"lambda", {0.01, 10.0}},   {"gamma_w", {0.1, 100.0}},  {"kappa_w", {1e-4, 10.0}},
      {"w_max", {0.0, 500.0}},    {"gamma_v", {0.1, 100.0}},  {"kappa_v", {1e-4, 10.0}},
      {"v_max", {0.1, 100.0}},    {"gamma_rho", {0.1, 100.0}}, {"kappa_rho", {1e-4, 10.0}},
      {"rho_max", {0.0, 500.0}},  {"epsilon", {0.05, 10.0}}};
  return ranges.at(name);
}

bool TuneConfig::IsFrozen(const std::string& name) const {
  return std::find(freeze.begin(), freeze.end(), name) != freeze.end();
}

std::array<double, 2> TuneConfig::RangeOf(const std::string& name) const {
  const auto it = ranges.find(name);
  return it != ranges.end() ? it->second : DefaultTuneRange(name);
}

namespace scenario_detail {

TuneConfig ReadTune(const NodeReader& n) {
  if (!n.IsMap()) n.Fail("a mapping with freeze, ranges, margins, max_iter");
  n.CheckKeys({"freeze", "ranges", "saturation_margin", "criterion_margin", "rho_margin",
               "w_star_margin", "max_iter"});
  TuneConfig c;
  const std::vector<std::string>& names = TuneParameterNames();
  if (const auto f = n.Find("freeze")) {
    for (const NodeReader& item : f->Items("a list of design parameters")) {
      const std::string name = item.Choice(names);
      if (!c.IsFrozen(name)) c.freeze.push_back(name);
    }
  }
  if (const auto r = n.Find("ranges")) {
    if (!r->IsMap()) r->Fail("a mapping from design parameter to [lo, hi]");
    r->CheckKeys(names);
    for (const std::string& name : names) {
      const auto v = r->Find(name);
      if (!v) continue;
      const std::vector<double> lohi = v->Numbers(NonNegative(""), 2);
      if (!(lohi[0] < lohi[1])) v->Fail("[lo, hi] with lo < hi");
      if (name == "L" && !(lohi[0] > 0.0)) v->Fail("[lo, hi] with 0 < lo < hi (m)");
      c.ranges[name] = {lohi[0], lohi[1]};
    }
  }
  NumberRule margin = NonNegative("1");
  margin.hi = 0.5;
  c.saturation_margin = NumberOr(n, "saturation_margin", margin, c.saturation_margin);
  c.criterion_margin = NumberOr(n, "criterion_margin", margin, c.criterion_margin);
  c.rho_margin = NumberOr(n, "rho_margin", margin, c.rho_margin);
  c.w_star_margin = NumberOr(n, "w_star_margin", margin, c.w_star_margin);
  if (const auto m = n.Find("max_iter")) {
    c.max_iter = static_cast<int>(m->Integer(1, 100000, "an integer in 1..100000"));
  }
  return c;
}

}  // namespace scenario_detail
}  // namespace auvform

// The `tune:` section of a scenario (scenario_tune.hpp).
#include "scenario/scenario_tune.hpp"

#include <algorithm>
#include <stdexcept>

#include "controller/gains.hpp"
#include "scenario/scenario_parts.hpp"

namespace auvform {

const std::vector<std::string>& TuneParameterNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const GainSpec& g : kGains) {
      if (g.Has(gain_use::kTuneVariable) || g.Has(gain_use::kTuneGrid)) n.push_back(g.key);
    }
    return n;
  }();
  return names;
}

std::array<double, 2> DefaultTuneRange(const std::string& name) {
  const GainSpec* g = FindGain(name);
  if (g == nullptr) throw std::out_of_range("no design parameter '" + name + "'");
  return {g->tune_lo, g->tune_hi};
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
  if (!n.IsMap()) n.Fail("a mapping with freeze, ranges, margins, max_iter, starts");
  n.CheckKeys({"freeze", "ranges", "saturation_margin", "criterion_margin", "rho_margin",
               "w_star_margin", "max_iter", "starts"});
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
      const GainSpec& g = *FindGain(name);
      if (g.Has(gain_use::kTuneGrid) && !(lohi[0] > 0.0)) {  // a geometric grid
        v->Fail(std::string("[lo, hi] with 0 < lo < hi (") + g.unit + ")");
      }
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
  if (const auto s = n.Find("starts")) c.starts = static_cast<int>(s->Integer(1, 64, "an integer in 1..64"));
  return c;
}

}  // namespace scenario_detail
}  // namespace auvform

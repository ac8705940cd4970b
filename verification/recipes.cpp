#include "verification/recipes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

std::vector<std::pair<std::string, Recipe>> BuildTable() {
  std::vector<std::pair<std::string, Recipe>> table;
  AddO1Recipes(&table);
  AddO2Recipes(&table);
  AddO3Recipes(&table);
  AddO4Recipes(&table);
  AddO7Recipes(&table);
  return table;
}

bool Bounded(const Box& box) {
  for (const Interval& side : box) {
    if (!std::isfinite(side.lower()) || !std::isfinite(side.upper())) return false;
  }
  return true;
}

}  // namespace

const Recipe* FindRecipe(const std::string& name) {
  static const std::vector<std::pair<std::string, Recipe>> table = BuildTable();
  for (const auto& entry : table) {
    if (entry.first == name) return &entry.second;
  }
  return nullptr;
}

json WitnessJson(const std::string& part, const Witness& w) {
  json point = json::array();
  for (double x : w.point) point.push_back(NumberJson(x));
  return {{"part", part}, {"point", point}, {"float_slack", NumberJson(w.float_slack)},
          {"reason", w.reason}};
}

Expectation ExpectAllParts(const json& obligation, const std::vector<PartSpec>& specs,
                           const std::vector<ReplayedPart>& replayed) {
  Expectation e;
  e.margin = std::numeric_limits<double>::infinity();
  bool all = true;
  for (const auto& p : replayed) {
    all = all && p.proved;
    e.margin = std::min(e.margin, p.margin);
  }
  e.verdict = all ? Verdict::kProved : Verdict::kInconclusive;
  const json& w = obligation.at("witness");
  if (w.is_null()) return e;
  const std::string part = w.at("part").get<std::string>();
  const auto spec = std::find_if(specs.begin(), specs.end(),
                                 [&](const PartSpec& s) { return s.name == part; });
  if (spec == specs.end()) {
    e.problems.push_back("witness names an unknown part '" + part + "'");
    return e;
  }
  Point point;
  for (const auto& x : w.at("point")) point.push_back(NumberFrom(x));
  if (point.size() != spec->domain.size()) {
    e.problems.push_back("witness point has the wrong dimension");
    return e;
  }
  if (ConfirmWitness(spec->predicate, point)) {
    e.verdict = Verdict::kRefuted;
  } else {
    e.problems.push_back("witness of part '" + part + "' is not confirmed: the claim holds there");
  }
  return e;
}

LeafCheck CheckLeaf(const Predicate& predicate, const Leaf& leaf) {
  LeafCheck c;
  const Tribool want = leaf.kind == LeafKind::kRefuted ? Tribool::kFalse : Tribool::kTrue;
  if (leaf.kind == LeafKind::kTangent) {
    if (predicate.tangent) {
      if (const auto t = predicate.tangent(leaf.box)) c.boost = *t;
    }
    c.has_arb = static_cast<bool>(predicate.tangent_arb);
    if (c.has_arb) {
      if (const auto t = predicate.tangent_arb(ToArb(leaf.box))) c.arb = *t;
    }
  } else {
    c.boost = predicate.evaluate(leaf.box);
    c.has_arb = static_cast<bool>(predicate.evaluate_arb);
    if (c.has_arb) c.arb = predicate.evaluate_arb(ToArb(leaf.box));
  }
  c.boost_ok = c.boost.value == want;
  c.arb_ok = c.has_arb && c.arb.value == want;
  return c;
}

BnbResult EvaluateSingleBox(const Box& domain, const Predicate& predicate) {
  const auto start = std::chrono::steady_clock::now();
  BnbResult r;
  r.domain = domain;
  BoxVerdict v = predicate.evaluate(domain);
  char kind = v.value == Tribool::kTrue ? 'T' : v.value == Tribool::kFalse ? 'F' : 'U';
  if (kind == 'U' && predicate.tangent) {
    if (auto t = predicate.tangent(domain); t && t->value == Tribool::kTrue) {
      v = *t;
      kind = 'H';
    }
  }
  r.tree = std::string(1, kind);
  r.leaves.push_back({domain, static_cast<LeafKind>(kind), v.slack, 0});
  r.evaluations = 1;
  r.margin = MinSlack(r.leaves);
  r.proved = kind == 'T';
  r.tangent = kind == 'H';
  r.refuted = kind == 'F';
  r.undecided = kind == 'U';
  if (kind == 'U' || kind == 'F') {
    r.blocking = v.blocking;
    r.blocking_box = domain;
  }
  r.verdict = (kind == 'T' || kind == 'H') ? Verdict::kProved : Verdict::kInconclusive;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void RunParts(const std::vector<PartSpec>& specs, const BnbOptions& options, Obligation* o) {
  o->parts.clear();
  o->witness = nullptr;
  bool all = true;
  o->margin = std::numeric_limits<double>::infinity();
  double seconds = 0.0;
  for (const auto& spec : specs) {
    BnbOptions opt = options;
    opt.label = o->id + "/" + spec.name;
    BnbResult r = Bounded(spec.domain) ? RunBranchAndBound(spec.domain, spec.predicate, opt)
                                       : EvaluateSingleBox(spec.domain, spec.predicate);
    all = all && r.verdict == Verdict::kProved;
    o->margin = std::min(o->margin, r.margin);
    seconds += r.seconds;
    if (r.witness && o->witness.is_null()) o->witness = WitnessJson(spec.name, *r.witness);
    o->parts.push_back({spec.name, std::move(r)});
  }
  o->seconds = seconds;
  o->verdict = !o->witness.is_null() ? Verdict::kRefuted
               : all                 ? Verdict::kProved
                                     : Verdict::kInconclusive;
}

}  // namespace verification
}  // namespace auvform

#include "verification/recipes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "verification/obligations_o8.hpp"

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
  AddO3CompRecipes(&table);
  AddNnBudgetRecipes(&table);
  AddO7Recipes(&table);
  AddO8Recipes(&table);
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

bool InBox(const Box& box, const Point& point) {
  if (box.size() != point.size()) return false;
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (!(box[i].lower() <= point[i] && point[i] <= box[i].upper())) return false;
  }
  return true;
}

WitnessCheck CheckWitness(const Predicate& predicate, const Point& point) {
  WitnessCheck c;
  c.boost = ConfirmWitness(predicate, point);
  if (predicate.evaluate_arb) {
    ArbBox box;
    for (double x : point) box.emplace_back(x);
    const BoxVerdict v = predicate.evaluate_arb(box);
    c.arb_false = v.value == Tribool::kFalse;
    c.arb_reason = v.value == Tribool::kTrue ? "the claim holds there" : v.blocking;
  } else {
    c.arb_reason = "the predicate has no Arb evaluation";
  }
  return c;
}

namespace {

/// Whether the stored witness refutes the part it names, re-checked like a proof: in the
/// part's domain, outside every leaf the part proves, its floating slack as stored, and
/// certainly false at the point in Boost.Interval and in Arb. Problems go to `e`.
bool WitnessRefutes(const json& w, const std::vector<PartSpec>& specs, const std::vector<ReplayedPart>& replayed,
                    Expectation* e) {
  const std::string part = w.at("part").get<std::string>();
  const auto spec = std::find_if(specs.begin(), specs.end(), [&](const PartSpec& s) { return s.name == part; });
  if (spec == specs.end()) {
    e->problems.push_back("witness names an unknown part '" + part + "'");
    return false;
  }
  Point point;
  for (const auto& x : w.at("point")) point.push_back(NumberFrom(x));
  const std::string where = "witness of part '" + part + "' at " + w.at("point").dump();
  if (point.size() != spec->domain.size()) {
    e->problems.push_back(where + " has the wrong dimension");
    return false;
  }
  if (!InBox(spec->domain, point)) {
    e->problems.push_back(where + " lies outside the part's domain " + BoxJson(spec->domain).dump() +
                          ": it refutes nothing this obligation claims");
    return false;
  }
  const WitnessCheck c = CheckWitness(spec->predicate, point);
  ++e->boost.witnesses;
  ++e->arb.witnesses;
  bool ok = true;
  if (c.boost) {  // the witness verify writes there (TryWitness names a blank reason)
    Witness again = *c.boost;
    if (again.reason.empty() && w.value("reason", json()) == kUndecidedWitnessReason) {
      again.reason = kUndecidedWitnessReason;
    }
    e->witness = WitnessJson(part, again);
    e->witness_derived = true;
  }
  if (!c.boost) {
    e->problems.push_back(where + " is not confirmed: the claim holds there (Boost.Interval)");
    ok = false;
  } else if (NumberFrom(w.at("float_slack")) != c.boost->float_slack) {
    e->problems.push_back(where + ": float_slack differs from its re-evaluation");
    ok = false;
  }
  if (c.boost && !c.arb_false) {
    e->problems.push_back(where + " is confirmed in Boost.Interval but not in Arb (" + c.arb_reason + ")");
    ok = false;
  }
  const std::size_t index = static_cast<std::size_t>(spec - specs.begin());
  if (index < replayed.size()) {
    const std::vector<Leaf>& leaves = replayed[index].leaves;
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      const bool proves = leaves[i].kind == LeafKind::kProved || leaves[i].kind == LeafKind::kTangent;
      if (proves && InBox(leaves[i].box, point)) {
        e->problems.push_back(where + " lies in leaf " + std::to_string(i) + ", which the part proves");
        ok = false;
        break;
      }
    }
  }
  return ok;
}

}  // namespace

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
  e.claims = json::object();  // verify writes none for these recipes
  e.details = json::object();
  const json& w = obligation.at("witness");
  if (!w.is_null() && WitnessRefutes(w, specs, replayed, &e)) e.verdict = Verdict::kRefuted;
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

// The checker's field-for-field comparisons (verification/checker_fields.hpp).
#include "verification/checker_fields.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

bool SameNumber(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

namespace {

bool SameBox(const Box& a, const Box& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].lower() != b[i].lower() || a[i].upper() != b[i].upper()) return false;
  }
  return true;
}

/// verify's blocking term of an undecided leaf it never evaluated (branch_and_bound.cpp).
bool NotEvaluatedTerm(const std::string& term) {
  for (const char* t : kNotEvaluatedTerms) {
    if (term == t) return true;
  }
  return false;
}

/// What a part's record must say, counted from its re-evaluated leaves.
struct PartRecord {
  long proved{0}, tangent{0}, refuted{0}, undecided{0};
  int max_depth{0};
  double undecided_volume{0.0};
  long unevaluated{0};  ///< U leaves Boost.Interval decides: verify cannot have evaluated them
  long widest{-1};      ///< the widest U leaf (the first of the widest, as verify picks it)
  double widest_volume{-1.0};
  std::string widest_term;  ///< Boost.Interval's blocking term there
  bool widest_unevaluated{false};
};

/// The replay of one part in progress: its problems (the first kLeafProblemsListed leaves).
struct LeafReplay {
  const PartSpec& spec;
  const std::string& where;
  std::vector<std::string>* problems;
  LeafTally* tally;
  PartRecord record;
  long failing{0};
  void Fail(const std::string& line) {
    if (++failing <= kLeafProblemsListed) problems->push_back(line);
  }
};

std::string Head(const LeafReplay& r, std::size_t i, const Leaf& leaf) {
  return r.where + ": leaf " + std::to_string(i) + " (" + std::string(1, static_cast<char>(leaf.kind)) + ")";
}

/// The stored slack of a leaf (when the boxes are listed) against the re-evaluated one.
void CheckSlack(LeafReplay* r, const std::string& head, const json* stored, double derived, bool or_unevaluated) {
  if (stored == nullptr) return;
  const double s = NumberFrom(*stored);
  if (SameNumber(s, derived) || (or_unevaluated && s == 0.0)) return;
  r->Fail(head + ": slack " + NumberJson(s).dump() + " stored, the re-evaluation gives " +
          NumberJson(derived).dump());
}

/// A T, H or F leaf: decided as stored in both arithmetics; returns its slack.
double ReplayDecided(LeafReplay* r, std::size_t i, const Leaf& leaf, const json* stored_slack) {
  const LeafCheck check = CheckLeaf(r->spec.predicate, leaf);
  ++r->tally->boost;
  const std::string head = Head(*r, i, leaf);
  const BoxVerdict& v = check.boost;
  if (!check.boost_ok) {
    r->Fail(head + " does not re-evaluate as claimed" + (v.blocking.empty() ? "" : ": " + v.blocking));
  } else if (!check.has_arb) {
    r->Fail(head + ": the predicate has no Arb evaluation");
  } else {
    ++r->tally->arb;
    if (!check.arb_ok) {
      r->Fail(head + " holds in Boost.Interval but not in Arb" +
              (check.arb.blocking.empty() ? "" : ": " + check.arb.blocking));
    }
  }
  CheckSlack(r, head, stored_slack, v.slack, false);
  return v.slack;
}

/// A U leaf, evaluated in both arithmetics: certainly violated in neither (that would hide
/// a refutation); one Boost.Interval decides was never evaluated by verify (slack 0, and
/// counted against the part's evaluations), else its slack is Boost's.
double ReplayUndecided(LeafReplay* r, std::size_t i, const Leaf& leaf, const json* stored_slack) {
  const Predicate& p = r->spec.predicate;
  const BoxVerdict b = p.evaluate(leaf.box);
  ++r->tally->boost;
  ++r->tally->undecided;
  const std::string head = Head(*r, i, leaf);
  BoxVerdict a;
  if (p.evaluate_arb) {
    a = p.evaluate_arb(ToArb(leaf.box));
    ++r->tally->arb;
  } else {
    r->Fail(head + ": the predicate has no Arb evaluation");
  }
  if (b.value == Tribool::kFalse || a.value == Tribool::kFalse) {
    const bool in_boost = b.value == Tribool::kFalse;
    r->Fail(head + " is certainly violated in " + (in_boost ? "Boost.Interval" : "Arb") + " (" +
            (in_boost ? b.blocking : a.blocking) + "): an undecided leaf may not hide a refutation");
  }
  bool decided = b.value != Tribool::kUnknown;
  if (!decided && p.tangent) {
    const auto t = p.tangent(leaf.box);
    decided = t && t->value == Tribool::kTrue;
  }
  if (decided) {  // verify stores such a leaf T or H, unless its budget left it unevaluated
    ++r->record.unevaluated;
    if (b.value != Tribool::kFalse && stored_slack != nullptr && NumberFrom(*stored_slack) != 0.0) {
      r->Fail(head + " is proved in Boost.Interval, so verify left it unevaluated, but its slack is " +
              stored_slack->dump() + " (an unevaluated leaf has 0)");
    }
  } else {
    CheckSlack(r, head, stored_slack, b.slack, true);
  }
  PartRecord& rec = r->record;
  ++rec.undecided;
  // A tail (an unbounded box, evaluated once) has no undecided volume (EvaluateSingleBox).
  const double volume = std::isfinite(Volume(leaf.box)) ? Volume(leaf.box) : 0.0;
  rec.undecided_volume += volume;
  if (rec.widest < 0 || volume > rec.widest_volume) {
    rec.widest_volume = volume;
    rec.widest = static_cast<long>(i);
    rec.widest_term = b.blocking;
    rec.widest_unevaluated = decided;
  }
  return decided ? 0.0 : b.slack;
}

/// The explicit box list against the tree's leaves (kind and bounds); false on a mismatch.
bool BoxesMatchTree(const json& stored, const std::vector<Leaf>& leaves, const std::string& where,
                    std::vector<std::string>* problems) {
  if (!stored.contains("boxes")) return true;
  const json& boxes = stored.at("boxes");
  if (boxes.size() != leaves.size()) {
    problems->push_back(where + ": " + std::to_string(boxes.size()) + " boxes listed but the split tree has " +
                        std::to_string(leaves.size()) + " leaves (a box was removed or added)");
    return false;
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string kind = boxes[i].at("kind").get<std::string>();
    if (!SameBox(BoxFrom(boxes[i].at("box")), leaves[i].box) ||
        kind != std::string(1, static_cast<char>(leaves[i].kind))) {
      problems->push_back(where + ": box " + std::to_string(i) + " differs from leaf " + std::to_string(i) +
                          " of the split tree (edited bound or kind)");
      return false;
    }
  }
  return true;
}

/// One stored count against the recount; a problem line naming both.
void RequireCount(const json& counts, const char* key, long derived, const std::string& where,
                  std::vector<std::string>* problems) {
  const json stored = counts.is_object() ? counts.value(key, json()) : json();
  if (!stored.is_number_integer() || stored.get<long>() != derived) {
    problems->push_back(where + ": counts." + key + " is " + stored.dump() + " but the leaves give " +
                        std::to_string(derived));
  }
}

/// The part's record (counts, evaluations, undecided volume, blocking) against the leaves.
void CheckRecord(const json& stored, const ReplayedPart& out, const PartRecord& rec, const std::string& where,
                 std::vector<std::string>* problems) {
  const json& counts = stored.at("counts");
  RequireCount(counts, "proved", rec.proved, where, problems);
  RequireCount(counts, "tangent", rec.tangent, where, problems);
  RequireCount(counts, "refuted", rec.refuted, where, problems);
  RequireCount(counts, "undecided", rec.undecided, where, problems);
  RequireCount(counts, "max_depth", rec.max_depth, where, problems);
  // Every split node was evaluated, and every leaf but those verify's budget left pending.
  const long nodes = 2 * static_cast<long>(out.leaves.size()) - 1;
  const long least = nodes - rec.undecided, most = nodes - rec.unevaluated;
  const json ev = counts.is_object() ? counts.value("evaluations", json()) : json();
  if (!ev.is_number_integer() || ev.get<long>() < least || ev.get<long>() > most) {
    problems->push_back(where + ": counts.evaluations is " + ev.dump() + " but the tree needs " +
                        (least == most ? std::to_string(least)
                                       : "between " + std::to_string(least) + " and " + std::to_string(most)));
  }
  const json vol = stored.value("undecided_volume", json());
  if (!vol.is_number() || !SameNumber(vol.get<double>(), rec.undecided_volume)) {
    problems->push_back(where + ": undecided_volume is " + vol.dump() + " but the undecided leaves give " +
                        NumberJson(rec.undecided_volume).dump());
  }
  const auto blocking = stored.find("blocking");
  if (rec.undecided == 0) {
    if (blocking != stored.end()) problems->push_back(where + ": a blocking entry, but no leaf is undecided");
    return;
  }
  if (blocking == stored.end() || !blocking->is_object()) {
    problems->push_back(where + ": no blocking entry, but " + std::to_string(rec.undecided) + " leaves are undecided");
    return;
  }
  const Box& widest = out.leaves[static_cast<std::size_t>(rec.widest)].box;
  if (!SameBox(BoxFrom(blocking->at("box")), widest)) {
    problems->push_back(where + ": blocking.box " + blocking->at("box").dump() + " is not the widest undecided leaf " +
                        std::to_string(rec.widest) + " " + BoxJson(widest).dump());
  }
  const json term = blocking->value("term", json());
  const bool ok = term.is_string() && ((!rec.widest_unevaluated && term == rec.widest_term) ||
                                       NotEvaluatedTerm(term.get<std::string>()));
  if (!ok) {
    problems->push_back(where + ": blocking.term " + term.dump() + " but Boost.Interval gives " +
                        json(rec.widest_term).dump() + " at leaf " + std::to_string(rec.widest));
  }
}

}  // namespace

ReplayedPart ReplayPart(const json& stored, const PartSpec& spec, const std::string& where,
                        std::vector<std::string>* problems, LeafTally* tally) {
  ReplayedPart out;
  out.name = spec.name;
  if (!SameBox(BoxFrom(stored.at("domain")), spec.domain)) {
    problems->push_back(where + ": domain does not match the one the inputs define");
    return out;
  }
  try {
    out.leaves = ReplayTree(spec.domain, stored.at("tree").get<std::string>());
  } catch (const std::invalid_argument& e) {
    problems->push_back(where + ": " + e.what());
    return out;
  }
  if (!BoxesMatchTree(stored, out.leaves, where, problems)) return out;
  const json* boxes = stored.contains("boxes") ? &stored.at("boxes") : nullptr;
  LeafReplay r{spec, where, problems, tally, {}, 0};
  bool all = true;
  for (std::size_t i = 0; i < out.leaves.size(); ++i) {
    Leaf& leaf = out.leaves[i];
    const json* slack = boxes != nullptr ? &(*boxes)[i].at("slack") : nullptr;
    r.record.max_depth = std::max(r.record.max_depth, leaf.depth);
    switch (leaf.kind) {
      case LeafKind::kProved: ++r.record.proved; break;
      case LeafKind::kTangent: ++r.record.tangent; break;
      case LeafKind::kRefuted: ++r.record.refuted; break;
      case LeafKind::kUndecided: break;
    }
    leaf.slack = leaf.kind == LeafKind::kUndecided ? ReplayUndecided(&r, i, leaf, slack)
                                                   : ReplayDecided(&r, i, leaf, slack);
    all = all && (leaf.kind == LeafKind::kProved || leaf.kind == LeafKind::kTangent);
  }
  if (r.failing > kLeafProblemsListed) {
    problems->push_back(where + ": " + std::to_string(r.failing - kLeafProblemsListed) + " more leaves (of " +
                        std::to_string(r.failing) + " failing) do not re-evaluate as stored; the first " +
                        std::to_string(kLeafProblemsListed) + " are listed");
  }
  out.proved = all;
  out.margin = MinSlack(out.leaves);
  if (!SameNumber(NumberFrom(stored.at("margin")), out.margin)) {
    problems->push_back(where + ": stored margin differs from the re-evaluated one");
  }
  CheckRecord(stored, out, r.record, where, problems);
  const json blocking = stored.value("blocking", json::object());
  out.blocking = blocking.is_object() && blocking.value("term", json()).is_string()
                     ? blocking.at("term").get<std::string>() : "";
  return out;
}

namespace {

/// Whether the midpoint of some F leaf (or, with `undecided`, of a U leaf whose floating
/// slack there is negative) is a confirmed witness, as verify's TryWitness tries them.
bool SomeLeafRefutes(const PartSpec& spec, const std::vector<Leaf>& leaves, bool undecided) {
  for (const Leaf& leaf : leaves) {
    const bool f = leaf.kind == LeafKind::kRefuted;
    if (!f && !(undecided && leaf.kind == LeafKind::kUndecided)) continue;
    Point mid;
    for (const Interval& side : leaf.box) mid.push_back(SplitPoint(side.lower(), side.upper()));
    if (!f && (!spec.predicate.point_slack || !(spec.predicate.point_slack(mid) < 0.0))) continue;
    if (ConfirmWitness(spec.predicate, mid)) return true;
  }
  return false;
}

}  // namespace

void CheckPartVerdict(const json& stored, const PartSpec& spec, const ReplayedPart& replayed, bool witness_names_it,
                      const std::string& where, std::vector<std::string>* problems) {
  const json v = stored.value("verdict", json());
  const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  std::string want;
  if (replayed.proved) {
    want = "PROVED";
  } else if (text == "REFUTED") {
    if (!witness_names_it && !SomeLeafRefutes(spec, replayed.leaves, true)) want = "INCONCLUSIVE";
  } else if (SomeLeafRefutes(spec, replayed.leaves, false)) {
    want = "REFUTED";
  } else {
    want = "INCONCLUSIVE";
  }
  if (!want.empty() && text != want) {
    problems->push_back(where + ": part verdict " + text + " but its leaves give " + want +
                        (want == "REFUTED" ? " (the midpoint of an F leaf is a confirmed witness)" : ""));
  }
}

std::optional<JsonDifference> FirstJsonDifference(const json& stored, const json& derived, const std::string& path,
                                                  const std::vector<std::string>& skip) {
  if (stored.is_object() && derived.is_object()) {
    for (const auto& item : derived.items()) {
      if (std::find(skip.begin(), skip.end(), item.key()) != skip.end()) continue;
      const std::string at = path + "." + item.key();
      if (!stored.contains(item.key())) return JsonDifference{at, json(), item.value()};
      if (auto d = FirstJsonDifference(stored.at(item.key()), item.value(), at)) return d;
    }
    for (const auto& item : stored.items()) {
      if (!derived.contains(item.key()) && std::find(skip.begin(), skip.end(), item.key()) == skip.end()) {
        return JsonDifference{path + "." + item.key(), item.value(), json()};
      }
    }
    return std::nullopt;
  }
  if (stored.is_array() && derived.is_array() && stored.size() == derived.size()) {
    for (std::size_t i = 0; i < stored.size(); ++i) {
      if (auto d = FirstJsonDifference(stored[i], derived[i], path + "[" + std::to_string(i) + "]")) return d;
    }
    return std::nullopt;
  }
  const bool numbers = (stored.is_number() || stored.is_string()) && (derived.is_number() || derived.is_string()) &&
                       (stored.is_number() || derived.is_number());
  if (numbers) {
    try {
      if (SameNumber(NumberFrom(stored), NumberFrom(derived))) return std::nullopt;
    } catch (const std::invalid_argument&) {
    }
  }
  if (stored == derived) return std::nullopt;
  return JsonDifference{path, stored, derived};
}

std::string DifferenceLine(const JsonDifference& d) {
  auto shown = [](const json& j) {
    const std::string s = j.is_null() ? "absent" : j.dump();
    return s.size() > 120 ? s.substr(0, 117) + "..." : s;
  };
  return "its " + d.path + " is " + shown(d.stored) + " where the re-check derives " + shown(d.derived) +
         (d.derived.is_null() ? " (not a key verify writes there)" : "");
}

}  // namespace verification
}  // namespace auvform

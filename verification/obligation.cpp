#include "verification/obligation.hpp"

#include <cstdint>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace auvform {
namespace verification {

using nlohmann::json;

const char* HypothesisStatusName(HypothesisStatus s) {
  switch (s) {
    case HypothesisStatus::kProved: return "PROVED";
    case HypothesisStatus::kRefuted: return "REFUTED";
    case HypothesisStatus::kInconclusive: return "INCONCLUSIVE";
    case HypothesisStatus::kAssumed: return "ASSUMED";
  }
  return "ASSUMED";
}

HypothesisStatus ParseHypothesisStatus(const std::string& text) {
  if (text == "PROVED") return HypothesisStatus::kProved;
  if (text == "REFUTED") return HypothesisStatus::kRefuted;
  if (text == "INCONCLUSIVE") return HypothesisStatus::kInconclusive;
  if (text == "ASSUMED") return HypothesisStatus::kAssumed;
  throw std::invalid_argument("unknown hypothesis status '" + text + "'");
}

Verdict VerdictGiven(Verdict derived, const std::vector<Hypothesis>& hypotheses) {
  if (derived != Verdict::kProved) return derived;
  for (const Hypothesis& h : hypotheses) {
    if (h.status == HypothesisStatus::kRefuted || h.status == HypothesisStatus::kInconclusive) {
      return Verdict::kInconclusive;
    }
  }
  return derived;
}

std::string VerdictText(Verdict verdict, const std::vector<Hypothesis>& hypotheses) {
  std::string text = VerdictName(verdict);
  if (verdict != Verdict::kProved) return text;
  std::string assumed;
  for (const Hypothesis& h : hypotheses) {
    if (h.status == HypothesisStatus::kAssumed) assumed += (assumed.empty() ? "" : ", ") + h.name;
  }
  return assumed.empty() ? text : text + " given " + assumed;
}

std::string DowngradeNote(Verdict derived, const std::vector<Hypothesis>& hypotheses) {
  std::string refuted, undecided;
  for (const Hypothesis& h : hypotheses) {
    std::string* list = h.status == HypothesisStatus::kRefuted        ? &refuted
                        : h.status == HypothesisStatus::kInconclusive ? &undecided
                                                                      : nullptr;
    if (list != nullptr) *list += (list->empty() ? "" : ", ") + h.name;
  }
  std::string out = std::string("the derivation gives ") + VerdictName(derived) + " but it rests on";
  if (!refuted.empty()) out += " REFUTED " + refuted + (undecided.empty() ? "" : " and on");
  if (!undecided.empty()) out += " INCONCLUSIVE (undecided) " + undecided;
  return out;
}

std::string HypothesisSummary(const std::vector<Hypothesis>& hypotheses) {
  std::string out;
  for (const Hypothesis& h : hypotheses) {
    out += (out.empty() ? "" : "; ") + h.name + " " + HypothesisStatusName(h.status) +
           (h.evidence.empty() ? "" : " (" + h.evidence + ")");
  }
  return out.empty() ? "none" : out;
}

namespace {

/// The undecided boxes of an obligation's parts and what stopped their search ("" if none).
std::string UndecidedReason(const Obligation& o) {
  long undecided = 0, evaluations = 0;
  bool exhausted = false;
  std::string blocking;
  for (const ProofPart& p : o.parts) {
    undecided += p.result.undecided;
    evaluations += p.result.evaluations;
    exhausted = exhausted || p.result.budget_exhausted;
    if (blocking.empty() && p.result.undecided > 0) blocking = p.result.blocking;
  }
  if (undecided == 0) return "";
  return std::to_string(undecided) + " boxes undecided after " + std::to_string(evaluations) + " evaluations (" +
         (exhausted ? "the box or time budget ran out" : "the depth or width limit was reached") +
         "; the margin is over the decided boxes only); widest: " + blocking;
}

}  // namespace

std::string VerdictReason(const Obligation& o) {
  const std::string text = VerdictText(o.verdict, o.hypotheses);
  const std::string word = VerdictName(o.verdict);
  std::string why = text.size() > word.size() ? text.substr(word.size() + 1) : "";
  if (o.details.contains("downgraded")) {
    for (const Hypothesis& h : o.hypotheses) {
      if (h.status == HypothesisStatus::kRefuted || h.status == HypothesisStatus::kInconclusive) {
        why += (why.empty() ? "" : "; ") + h.name + " " + HypothesisStatusName(h.status) + ": " + h.evidence;
      }
    }
    return why;
  }
  if (o.verdict == Verdict::kProved) return why;
  if (o.details.contains("reason") && o.details.at("reason").is_string()) return o.details.at("reason").get<std::string>();
  if (o.verdict == Verdict::kInconclusive) {
    const std::string undecided = UndecidedReason(o);
    if (!undecided.empty()) return undecided;
  }
  for (const char* key : {"blocking", "note"}) {
    if (o.details.contains(key) && o.details.at(key).is_string()) return o.details.at(key).get<std::string>();
  }
  return why;
}

json HypothesesJson(const std::vector<Hypothesis>& hypotheses) {
  json out = json::array();
  for (const Hypothesis& h : hypotheses) {
    out.push_back({{"name", h.name}, {"statement", h.statement},
                   {"status", HypothesisStatusName(h.status)}, {"evidence", h.evidence}});
  }
  return out;
}

std::vector<Hypothesis> HypothesesFrom(const json& j) {
  if (!j.is_array()) throw std::invalid_argument("hypotheses must be a list, got " + j.dump());
  std::vector<Hypothesis> out;
  for (const json& h : j) {
    out.push_back({h.at("name").get<std::string>(), h.at("statement").get<std::string>(),
                   ParseHypothesisStatus(h.at("status").get<std::string>()),
                   h.at("evidence").get<std::string>()});
  }
  return out;
}

long Obligation::BoxCount() const {
  long n = 0;
  for (const auto& p : parts) n += static_cast<long>(p.result.leaves.size());
  return n;
}

int Obligation::MaxDepth() const {
  int d = 0;
  for (const auto& p : parts) d = std::max(d, p.result.max_depth);
  return d;
}

json NumberJson(double x) {
  if (std::isnan(x)) throw std::invalid_argument("NaN in a certificate number");
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

double NumberFrom(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    if (j == "inf") return std::numeric_limits<double>::infinity();
    if (j == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw std::invalid_argument("expected a number or \"inf\"/\"-inf\", got " + j.dump());
}

json BoxJson(const Box& box) {
  json out = json::array();
  for (const Interval& side : box) out.push_back({NumberJson(side.lower()), NumberJson(side.upper())});
  return out;
}

Box BoxFrom(const json& j) {
  if (!j.is_array()) throw std::invalid_argument("a box must be a list of [lo, hi] pairs");
  Box box;
  for (const auto& side : j) {
    if (!side.is_array() || side.size() != 2) {
      throw std::invalid_argument("a box side must be [lo, hi], got " + side.dump());
    }
    box.emplace_back(NumberFrom(side[0]), NumberFrom(side[1]));
  }
  return box;
}

double MinSlack(const std::vector<Leaf>& leaves) {
  double m = std::numeric_limits<double>::infinity();
  for (const Leaf& l : leaves) {
    if (l.kind == LeafKind::kProved || l.kind == LeafKind::kTangent) m = std::min(m, l.slack);
  }
  return m;
}

namespace {

json PartJson(const ProofPart& p, bool explicit_boxes) {
  const BnbResult& r = p.result;
  json j = {{"name", p.name},
            {"domain", BoxJson(r.domain)},
            {"tree", r.tree},
            {"verdict", VerdictName(r.verdict)},
            {"margin", NumberJson(r.margin)},
            {"counts", {{"proved", r.proved}, {"tangent", r.tangent}, {"refuted", r.refuted},
                        {"undecided", r.undecided}, {"max_depth", r.max_depth},
                        {"evaluations", r.evaluations}}},
            {"undecided_volume", r.undecided_volume},
            {"seconds", r.seconds}};
  if (r.undecided > 0) {
    j["blocking"] = {{"term", r.blocking}, {"box", BoxJson(r.blocking_box)}};
  }
  if (explicit_boxes) {
    json boxes = json::array();
    for (const Leaf& l : r.leaves) {
      boxes.push_back({{"box", BoxJson(l.box)},
                       {"kind", std::string(1, static_cast<char>(l.kind))},
                       {"slack", NumberJson(l.slack)}});
    }
    j["boxes"] = std::move(boxes);
  } else {
    j["boxes_omitted"] = "rebuild them from 'tree' (split_tree.hpp)";
  }
  return j;
}

}  // namespace

json ToJson(const Obligation& o, long explicit_box_limit) {
  const bool explicit_boxes = o.BoxCount() <= explicit_box_limit;
  json parts = json::array();
  for (const auto& p : o.parts) parts.push_back(PartJson(p, explicit_boxes));
  return {{"id", o.id},
          {"recipe", o.recipe},
          {"verdict", VerdictName(o.verdict)},
          {"statement", o.statement},
          {"spec_section", o.spec_section},
          {"method", o.method},
          {"arithmetic", o.arithmetic},
          {"hypothesis", o.hypothesis},
          {"hypotheses", HypothesesJson(o.hypotheses)},
          {"verdict_text", VerdictText(o.verdict, o.hypotheses)},
          {"margin", NumberJson(o.margin)},
          {"margin_unit", o.margin_unit},
          {"seconds", o.seconds},
          {"counts", {{"boxes", o.BoxCount()}, {"depth", o.MaxDepth()}}},
          {"inputs", o.inputs},
          {"claims", o.claims},
          {"witness", o.witness},
          {"details", o.details},
          {"parts", std::move(parts)}};
}

namespace {

// Doubles as their bit patterns: exact for every value, NaN and ±∞ included.
json Bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
double FromBits(const json& j) {
  const std::uint64_t u = j.get<std::uint64_t>();
  double x = 0.0;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
json BoxBits(const Box& box) {
  json out = json::array();
  for (const Interval& side : box) out.push_back({Bits(side.lower()), Bits(side.upper())});
  return out;
}
Box BoxFromBits(const json& j) {
  Box box;
  for (const auto& side : j) box.emplace_back(FromBits(side.at(0)), FromBits(side.at(1)));
  return box;
}
json ResultTransfer(const BnbResult& r) {
  json leaves = json::array();
  for (const Leaf& l : r.leaves) {
    leaves.push_back({BoxBits(l.box), std::string(1, static_cast<char>(l.kind)), Bits(l.slack), l.depth});
  }
  json witness = nullptr;
  if (r.witness) {
    json point = json::array();
    for (double x : r.witness->point) point.push_back(Bits(x));
    witness = {{"point", point}, {"float_slack", Bits(r.witness->float_slack)}, {"reason", r.witness->reason}};
  }
  return {{"verdict", VerdictName(r.verdict)}, {"domain", BoxBits(r.domain)}, {"tree", r.tree},
          {"leaves", leaves}, {"witness", witness}, {"proved", r.proved}, {"tangent", r.tangent},
          {"refuted", r.refuted}, {"undecided", r.undecided}, {"undecided_volume", Bits(r.undecided_volume)},
          {"blocking", r.blocking}, {"blocking_box", BoxBits(r.blocking_box)}, {"max_depth", r.max_depth},
          {"evaluations", r.evaluations}, {"parallel_levels", r.parallel_levels}, {"seconds", Bits(r.seconds)},
          {"margin", Bits(r.margin)}, {"budget_exhausted", r.budget_exhausted}};
}

BnbResult ResultFromTransfer(const json& j) {
  BnbResult r;
  r.verdict = ParseVerdict(j.at("verdict").get<std::string>());
  r.domain = BoxFromBits(j.at("domain"));
  r.tree = j.at("tree").get<std::string>();
  for (const auto& l : j.at("leaves")) {
    const std::string kind = l.at(1).get<std::string>();
    if (kind.size() != 1 || std::string("THFU").find(kind[0]) == std::string::npos) {
      throw std::invalid_argument("unknown leaf kind " + l.at(1).dump());
    }
    r.leaves.push_back({BoxFromBits(l.at(0)), static_cast<LeafKind>(kind[0]), FromBits(l.at(2)), l.at(3).get<int>()});
  }
  if (!j.at("witness").is_null()) {
    Witness w;
    for (const auto& x : j.at("witness").at("point")) w.point.push_back(FromBits(x));
    w.float_slack = FromBits(j.at("witness").at("float_slack"));
    w.reason = j.at("witness").at("reason").get<std::string>();
    r.witness = std::move(w);
  }
  r.proved = j.at("proved").get<long>();
  r.tangent = j.at("tangent").get<long>();
  r.refuted = j.at("refuted").get<long>();
  r.undecided = j.at("undecided").get<long>();
  r.undecided_volume = FromBits(j.at("undecided_volume"));
  r.blocking = j.at("blocking").get<std::string>();
  r.blocking_box = BoxFromBits(j.at("blocking_box"));
  r.max_depth = j.at("max_depth").get<int>();
  r.evaluations = j.at("evaluations").get<long>();
  r.parallel_levels = j.at("parallel_levels").get<int>();
  r.seconds = FromBits(j.at("seconds"));
  r.margin = FromBits(j.at("margin"));
  r.budget_exhausted = j.at("budget_exhausted").get<bool>();
  return r;
}

}  // namespace

json TransferJson(const Obligation& o) {
  json parts = json::array();
  for (const auto& p : o.parts) parts.push_back({{"name", p.name}, {"result", ResultTransfer(p.result)}});
  // inputs, claims, witness and details hold numbers: the dump of a transfer uses
  // nlohmann's shortest round-trip form, so they come back bit for bit.
  return {{"id", o.id}, {"recipe", o.recipe}, {"statement", o.statement}, {"spec_section", o.spec_section},
          {"method", o.method}, {"arithmetic", o.arithmetic}, {"hypothesis", o.hypothesis},
          {"hypotheses", HypothesesJson(o.hypotheses)}, {"verdict", VerdictName(o.verdict)},
          {"margin", Bits(o.margin)}, {"margin_unit", o.margin_unit}, {"seconds", Bits(o.seconds)},
          {"inputs", o.inputs}, {"claims", o.claims}, {"witness", o.witness}, {"details", o.details},
          {"parts", parts}};
}

Obligation ObligationFromTransfer(const json& j) {
  Obligation o;
  o.id = j.at("id").get<std::string>();
  o.recipe = j.at("recipe").get<std::string>();
  o.statement = j.at("statement").get<std::string>();
  o.spec_section = j.at("spec_section").get<std::string>();
  o.method = j.at("method").get<std::string>();
  o.arithmetic = j.at("arithmetic").get<std::string>();
  o.hypothesis = j.at("hypothesis").get<std::string>();
  o.hypotheses = HypothesesFrom(j.at("hypotheses"));
  o.verdict = ParseVerdict(j.at("verdict").get<std::string>());
  o.margin = FromBits(j.at("margin"));
  o.margin_unit = j.at("margin_unit").get<std::string>();
  o.seconds = FromBits(j.at("seconds"));
  o.inputs = j.at("inputs");
  o.claims = j.at("claims");
  o.witness = j.at("witness");
  o.details = j.at("details");
  for (const auto& p : j.at("parts")) o.parts.push_back({p.at("name").get<std::string>(), ResultFromTransfer(p.at("result"))});
  return o;
}

}  // namespace verification
}  // namespace auvform

#include "verification/obligation.hpp"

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
    case HypothesisStatus::kAssumed: return "ASSUMED";
  }
  return "ASSUMED";
}

HypothesisStatus ParseHypothesisStatus(const std::string& text) {
  if (text == "PROVED") return HypothesisStatus::kProved;
  if (text == "REFUTED") return HypothesisStatus::kRefuted;
  if (text == "ASSUMED") return HypothesisStatus::kAssumed;
  throw std::invalid_argument("unknown hypothesis status '" + text + "'");
}

Verdict VerdictGiven(Verdict derived, const std::vector<Hypothesis>& hypotheses) {
  if (derived != Verdict::kProved) return derived;
  for (const Hypothesis& h : hypotheses) {
    if (h.status == HypothesisStatus::kRefuted) return Verdict::kInconclusive;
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

std::string HypothesisSummary(const std::vector<Hypothesis>& hypotheses) {
  std::string out;
  for (const Hypothesis& h : hypotheses) {
    out += (out.empty() ? "" : "; ") + h.name + " " + HypothesisStatusName(h.status) +
           (h.evidence.empty() ? "" : " (" + h.evidence + ")");
  }
  return out.empty() ? "none" : out;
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

}  // namespace verification
}  // namespace auvform

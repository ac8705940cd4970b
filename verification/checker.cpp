// Independent re-check of certificate.json (verification/certificate.hpp): no branch and
// bound, only the stored split trees replayed and every leaf re-evaluated with the interval
// layer, and each witness and derived number re-checked in both arithmetics (the recipes).
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "verification/certificate.hpp"
#include "verification/certificate_input.hpp"
#include "verification/hypotheses.hpp"
#include "verification/run.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

/// j[key] if j is an object holding a string there, else `fallback`: json::value() throws
/// for another type, which must not escape the checker (tests/reliability/corpus/certificate/).
std::string StringOr(const json& j, const char* key, const std::string& fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

/// Numbers that both sides compute the same way must agree (they are deterministic; the
/// tolerance only absorbs a difference in the last bit, never a tampered value).
bool Same(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

bool SameBox(const Box& a, const Box& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].lower() != b[i].lower() || a[i].upper() != b[i].upper()) return false;
  }
  return true;
}

/// Re-evaluates the leaves of one stored part; appends problems prefixed with `where`.
ReplayedPart ReplayPart(const json& stored, const PartSpec& spec, const std::string& where,
                        std::vector<std::string>* problems, long* boost_leaves, long* arb_leaves) {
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
  if (stored.contains("boxes")) {
    const json& boxes = stored.at("boxes");
    if (boxes.size() != out.leaves.size()) {
      problems->push_back(where + ": " + std::to_string(boxes.size()) + " boxes listed but the split tree has " +
                          std::to_string(out.leaves.size()) + " leaves (a box was removed or added)");
      return out;
    }
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string kind = boxes[i].at("kind").get<std::string>();
      if (!SameBox(BoxFrom(boxes[i].at("box")), out.leaves[i].box) ||
          kind != std::string(1, static_cast<char>(out.leaves[i].kind))) {
        problems->push_back(where + ": box " + std::to_string(i) + " differs from leaf " + std::to_string(i) +
                            " of the split tree (edited bound or kind)");
        return out;
      }
    }
  }
  bool all = true;
  long failing = 0;  // leaves that do not re-evaluate as stored; the first kLeafProblemsListed listed
  auto fail = [&](const std::string& line) {
    if (++failing <= kLeafProblemsListed) problems->push_back(line);
    all = false;
  };
  for (std::size_t i = 0; i < out.leaves.size(); ++i) {
    Leaf& leaf = out.leaves[i];
    BoxVerdict v;
    if (leaf.kind != LeafKind::kUndecided) {
      const LeafCheck check = CheckLeaf(spec.predicate, leaf);
      ++*boost_leaves;
      v = check.boost;
      const std::string head = where + ": leaf " + std::to_string(i) + " (" +
                               std::string(1, static_cast<char>(leaf.kind)) + ")";
      if (!check.boost_ok) {
        fail(head + " does not re-evaluate as claimed" + (v.blocking.empty() ? "" : ": " + v.blocking));
      } else if (!check.has_arb) {
        fail(head + ": the predicate has no Arb evaluation");
      } else {
        ++*arb_leaves;
        if (!check.arb_ok) {
          fail(head + " holds in Boost.Interval but not in Arb" +
               (check.arb.blocking.empty() ? "" : ": " + check.arb.blocking));
        }
      }
    }
    leaf.slack = v.slack;
    all = all && (leaf.kind == LeafKind::kProved || leaf.kind == LeafKind::kTangent);
  }
  if (failing > kLeafProblemsListed) {
    problems->push_back(where + ": " + std::to_string(failing - kLeafProblemsListed) + " more leaves (of " +
                        std::to_string(failing) + " failing) do not re-evaluate as stored; the first " +
                        std::to_string(kLeafProblemsListed) + " are listed");
  }
  out.proved = all;
  out.margin = MinSlack(out.leaves);
  if (!Same(NumberFrom(stored.at("margin")), out.margin)) {
    problems->push_back(where + ": stored margin differs from the re-evaluated one");
  }
  if (ParseVerdict(stored.at("verdict").get<std::string>()) != (all ? Verdict::kProved : Verdict::kInconclusive) &&
      all) {
    problems->push_back(where + ": stored part verdict differs from its leaves");
  }
  return out;
}

/// The hypotheses the obligation must list, re-derived from its inputs and the obligations
/// before it; a mismatch or an unusable entry is a problem.
std::vector<Hypothesis> CheckHypotheses(const json& ob, const EarlierObligations& earlier,
                                        std::vector<std::string>* problems, CheckReport* report) {
  std::vector<Hypothesis> want;
  try {
    want = DeriveHypotheses(ob.at("recipe").get<std::string>(), ob.at("id").get<std::string>(),
                            ob.at("inputs"), ob.at("claims"), earlier);
  } catch (const std::exception& e) {
    problems->push_back(std::string("hypotheses cannot be re-derived: ") + e.what());
    return want;
  }
  if (!ob.contains("hypotheses")) {
    problems->push_back("no hypotheses list");
  } else if (ob.at("hypotheses") != HypothesesJson(want)) {
    problems->push_back("hypotheses differ from their re-derivation (" + HypothesisSummary(want) + ")");
  } else if (!want.empty() && StringOr(ob, "hypothesis", "") != HypothesisSummary(want)) {
    problems->push_back("the hypothesis text differs from its list");
  }
  long margins = 0;  // A_rho's margin, decided in Boost.Interval by DeriveHypotheses
  const std::string arb = CrossCheckHypothesesInArb(ob.at("inputs"), want, &margins);
  if (!arb.empty()) problems->push_back(arb);
  report->boost_derived += margins;
  report->arb_derived += margins;
  return want;
}

/// The first key (or "" when equal) where two JSON objects differ.
std::string FirstDifference(const json& stored, const json& expected) {
  if (!stored.is_object() || !expected.is_object()) return stored == expected ? "" : "(whole value)";
  for (const auto& item : expected.items()) {
    if (!stored.contains(item.key())) return item.key() + " (missing)";
    if (stored.at(item.key()) != item.value()) return item.key();
  }
  for (const auto& item : stored.items()) {
    if (!expected.contains(item.key())) return item.key() + " (not an input of this obligation)";
  }
  return "";
}

/// The inputs derived from the scenario that rest on rounding (d̄_F of each group, O7's d̄
/// and O4's disturbance_part_bound) against their Arb enclosures: an upper bound below
/// Arb's upper end is not vouched for.
void CheckDerivedInputsInArb(const VerificationInputs& scenario, CheckReport* report) {
  for (const VehicleGroup& g : scenario.groups) {
    ++report->boost_derived;
    ++report->arb_derived;
    if (!(g.f_dist_bound >= g.f_dist_bound_arb)) {
      report->problems.push_back("scenario: the disturbance bound d_F " + NumberJson(g.f_dist_bound).dump() +
                                 (g.tag.empty() ? "" : " of group " + g.tag) +
                                 " is below Arb's upper end " + NumberJson(g.f_dist_bound_arb).dump());
    }
  }
}

/// Binding to the scenario: the obligation set, their descriptions and the summary.
void CheckAgainstScenario(const json& certificate, const VerificationInputs& scenario,
                          const EarlierObligations& earlier, CheckReport* report) {
  std::set<std::string> skipped;
  if (certificate.contains("groups_not_evaluated") && certificate.at("groups_not_evaluated").is_array()) {
    for (const json& g : certificate.at("groups_not_evaluated")) {
      if (g.is_string()) skipped.insert(g.get<std::string>());
    }
  }
  auto verdict_of = [&](const std::string& id) {
    const auto it = earlier.find(id);
    return it == earlier.end() ? Verdict::kInconclusive : it->second.verdict;
  };
  CheckDerivedInputsInArb(scenario, report);
  const std::vector<Obligation> expected = DescribeAllObligations(scenario, verdict_of, skipped);
  const json& stored = certificate.at("obligations");
  const std::size_t n = std::max(expected.size(), stored.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= stored.size()) {
      report->problems.push_back("scenario: obligation '" + expected[i].id + "' that verify produces for "
                                 "this scenario is missing (the certificate ends after " +
                                 std::to_string(stored.size()) + " obligations, verify gives " +
                                 std::to_string(expected.size()) + ")");
      return;
    }
    const std::string id = StringOr(stored[i], "id", "?");
    if (i >= expected.size()) {
      report->problems.push_back("scenario: obligation '" + id + "' is not one verify produces for this "
                                 "scenario (extra, duplicated or spliced in)");
      return;
    }
    const Obligation& want = expected[i];
    if (id != want.id) {
      bool later = false;
      for (std::size_t j = i + 1; j < stored.size(); ++j) later = later || StringOr(stored[j], "id", "") == want.id;
      report->problems.push_back(
          "scenario: obligation " + std::to_string(i + 1) + " is '" + id + "' where verify produces '" + want.id +
          "'" + (later ? " (out of order, or an obligation before it was duplicated or spliced in)"
                       : " ('" + want.id + "' is missing: removed, or another scenario's obligation in its place)"));
      return;
    }
    const std::pair<const char*, std::string> texts[] = {
        {"recipe", want.recipe}, {"statement", want.statement}, {"spec_section", want.spec_section},
        {"method", want.method}, {"arithmetic", want.arithmetic}, {"margin_unit", want.margin_unit}};
    std::string field;
    for (const auto& [key, value] : texts) {
      if (field.empty() && StringOr(stored[i], key, "\x01") != value) field = key;
    }
    // O4's hypothesis text is its re-derived list (CheckHypotheses); the others' is fixed.
    if (field.empty() && want.recipe != recipe::kO4UltimateBound &&
        StringOr(stored[i], "hypothesis", "\x01") != want.hypothesis) {
      field = "hypothesis";
    }
    if (!field.empty()) {
      report->problems.push_back(id + ": its " + field + " is not the one verify gives it for this scenario");
      continue;
    }
    const std::string key = FirstDifference(stored[i].value("inputs", json()), want.inputs);
    if (!key.empty()) {
      report->problems.push_back(id + ": input '" + key + "' differs from the scenario's (stored " +
                                 stored[i].value("inputs", json()).value(key, json()).dump() + ", scenario " +
                                 want.inputs.value(key, json()).dump() + ")");
    }
  }
  json counts = {{"PROVED", 0}, {"REFUTED", 0}, {"INCONCLUSIVE", 0}};
  for (const json& o : stored) {
    const std::string v = StringOr(o, "verdict", "?");
    counts[v] = counts.value(v, 0) + 1;
  }
  if (!certificate.contains("summary") || certificate.at("summary") != counts) {
    report->problems.push_back("summary: " + certificate.value("summary", json()).dump() +
                               " does not count the obligations' verdicts " + counts.dump());
  }
}

void CheckObligation(const json& ob, EarlierObligations* earlier, CheckReport* report) {
  const std::string id = ob.at("id").get<std::string>();
  std::vector<std::string> problems;
  const Recipe* recipe = FindRecipe(ob.at("recipe").get<std::string>());
  if (recipe == nullptr) {
    report->problems.push_back(id + ": unknown recipe '" + ob.at("recipe").get<std::string>() + "'");
    return;
  }
  std::vector<PartSpec> specs;
  try {
    specs = recipe->parts(ob.at("inputs"), ob.at("claims"));
  } catch (const std::exception& e) {
    report->problems.push_back(id + ": inputs or claims unusable: " + e.what());
    return;
  }
  const json& parts = ob.at("parts");
  std::vector<ReplayedPart> replayed;
  if (parts.size() != specs.size()) {
    problems.push_back("has " + std::to_string(parts.size()) + " parts, its recipe defines " +
                       std::to_string(specs.size()));
  } else {
    long boxes = 0;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (parts[i].at("name") != specs[i].name) problems.push_back("part " + std::to_string(i) + " misnamed");
      replayed.push_back(ReplayPart(parts[i], specs[i], "part '" + specs[i].name + "'", &problems,
                                    &report->boost_leaves, &report->arb_leaves));
      boxes += static_cast<long>(replayed.back().leaves.size());
    }
    if (ob.at("counts").at("boxes").get<long>() != boxes) problems.push_back("box count differs from the trees");
  }
  const Verdict stored = ParseVerdict(ob.at("verdict").get<std::string>());
  if (problems.empty()) {
    Expectation e = recipe->expect(ob, specs, replayed);
    problems.insert(problems.end(), e.problems.begin(), e.problems.end());
    report->boost_witnesses += e.boost.witnesses;
    report->arb_witnesses += e.arb.witnesses;
    report->boost_derived += e.boost.derived;
    report->arb_derived += e.arb.derived;
    // A PROVED derivation whose hypothesis is REFUTED may not say PROVED.
    const std::vector<Hypothesis> hypotheses = CheckHypotheses(ob, *earlier, &problems, report);
    e.verdict = VerdictGiven(e.verdict, hypotheses);
    if (!ob.contains("verdict_text") || ob.at("verdict_text") != VerdictText(stored, hypotheses)) {
      problems.push_back("verdict_text differs from \"" + VerdictText(stored, hypotheses) + "\"");
    }
    if (stored != e.verdict) {
      problems.push_back(std::string("verdict ") + VerdictName(stored) + " but the re-check gives " +
                         VerdictName(e.verdict));
    }
    if (!Same(NumberFrom(ob.at("margin")), e.margin)) {
      problems.push_back("margin " + ob.at("margin").dump() + " but the re-check gives " + NumberJson(e.margin).dump());
    }
  }
  (*earlier)[id] = {stored, ob.at("inputs"), ob.at("claims"), NumberFrom(ob.at("margin"))};
  for (const auto& p : problems) report->problems.push_back(id + ": " + p);
  if (problems.empty()) report->accepted.push_back(id);
}

}  // namespace

CheckReport CheckCertificate(const json& certificate, const VerificationInputs* scenario) {
  CheckReport report;
  if (StringOr(certificate, "format", "") != "auvform-certificate" ||
      !certificate.contains("obligations") || !certificate.at("obligations").is_array()) {
    report.malformed = true;
    report.problems.push_back("not an auvform certificate (format / obligations missing)");
    return report;
  }
  std::optional<std::string> strict = TooDeepCertificate(certificate);
  if (!strict) strict = UnknownCertificateKey(certificate);
  if (strict) {
    report.malformed = true;
    report.problems.push_back(*strict);
    return report;
  }
  EarlierObligations earlier;
  for (const json& ob : certificate.at("obligations")) {
    try {
      CheckObligation(ob, &earlier, &report);
    } catch (const std::exception& e) {
      report.malformed = true;
      report.problems.push_back(StringOr(ob, "id", "?") + ": malformed entry: " + e.what());
    }
  }
  if (certificate.at("obligations").empty()) report.problems.push_back("no obligations");
  if (scenario != nullptr && !report.malformed) {
    try {
      CheckAgainstScenario(certificate, *scenario, earlier, &report);
    } catch (const std::exception& e) {
      report.problems.push_back(std::string("scenario: the obligations cannot be re-derived: ") + e.what());
    }
  }
  if (!report.malformed) CheckPartialClaims(certificate, scenario, &report);
  return report;
}

}  // namespace verification
}  // namespace auvform

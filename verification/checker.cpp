// Independent re-check of certificate.json (verification/certificate.hpp): no branch and
// bound, only the stored split trees replayed and every leaf re-evaluated with the interval
// layer, and each witness and derived number re-checked in both arithmetics (the recipes).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <set>
#include <stdexcept>
#include <thread>

#include "verification/certificate.hpp"
#include "verification/certificate_input.hpp"
#include "verification/checker_fields.hpp"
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
/// and O4's disturbance_part_bound; V_e(0), O4's v_e0_upper) against their Arb enclosures: an upper bound below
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
    ++report->boost_derived;  // O4's v_e0_upper: the upper end of V_e(0) over the group
    ++report->arb_derived;
    if (!(g.v_e0_max >= g.v_e0_max_arb)) {
      report->problems.push_back("scenario: O4's v_e0_upper " + NumberJson(g.v_e0_max).dump() +
                                 (g.tag.empty() ? "" : " of group " + g.tag) +
                                 " (V_e(0) in Boost.Interval) is below Arb's upper end " +
                                 NumberJson(g.v_e0_max_arb).dump());
    }
  }
}

/// One stored obligation against verify's description of it for the scenario: its texts,
/// its inputs and the details the scenario alone decides.
void CompareWithDescription(const json& stored, const Obligation& want, const std::string& id, CheckReport* report) {
  const std::pair<const char*, std::string> texts[] = {
      {"recipe", want.recipe}, {"statement", want.statement}, {"spec_section", want.spec_section},
      {"method", want.method}, {"arithmetic", want.arithmetic}, {"margin_unit", want.margin_unit}};
  std::string field;
  for (const auto& [key, value] : texts) {
    if (field.empty() && StringOr(stored, key, "\x01") != value) field = key;
  }
  // O4's hypothesis text is its re-derived list (CheckHypotheses); the others' is fixed.
  if (field.empty() && want.recipe != recipe::kO4UltimateBound &&
      StringOr(stored, "hypothesis", "\x01") != want.hypothesis) {
    field = "hypothesis";
  }
  if (!field.empty()) {
    report->problems.push_back(id + ": its " + field + " is not the one verify gives it for this scenario");
    return;
  }
  const std::string key = FirstDifference(stored.value("inputs", json()), want.inputs);
  if (!key.empty()) {
    report->problems.push_back(id + ": input '" + key + "' differs from the scenario's (stored " +
                               stored.value("inputs", json()).value(key, json()).dump() + ", scenario " +
                               want.inputs.value(key, json()).dump() + ")");
  }
  for (const auto& item : want.details.items()) {  // the details the scenario alone decides
    const json have = stored.value("details", json::object()).value(item.key(), json());
    if (have != item.value()) {
      report->problems.push_back(id + ": details." + item.key() + " is " + have.dump() +
                                 ", not the one verify gives it for this scenario " + item.value().dump());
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
  // The stored claims of an earlier obligation (O8's box, checked as a proof by its recipe).
  auto claims_of = [&](const std::string& id) {
    const auto it = earlier.find(id);
    return it == earlier.end() ? json() : it->second.claims;
  };
  CheckDerivedInputsInArb(scenario, report);
  const std::vector<Obligation> expected = DescribeAllObligations(scenario, verdict_of, skipped, claims_of);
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
    CompareWithDescription(stored[i], want, id, report);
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

/// The parts of an obligation replayed against its recipe's specs, with each part's
/// verdict, the obligation's box count and depth, and verify's rule for listing the boxes.
std::vector<ReplayedPart> ReplayParts(const json& ob, const std::vector<PartSpec>& specs,
                                      std::vector<std::string>* problems, CheckReport* report) {
  std::vector<ReplayedPart> replayed;
  const json& parts = ob.at("parts");
  if (parts.size() != specs.size()) {
    problems->push_back("has " + std::to_string(parts.size()) + " parts, its recipe defines " +
                        std::to_string(specs.size()));
    return replayed;
  }
  const std::string witness_part = StringOr(ob.at("witness"), "part", "");
  long boxes = 0;
  int depth = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string where = "part '" + specs[i].name + "'";
    if (parts[i].at("name") != specs[i].name) problems->push_back("part " + std::to_string(i) + " misnamed");
    LeafTally tally;
    replayed.push_back(ReplayPart(parts[i], specs[i], where, problems, &tally));
    report->boost_leaves += tally.boost;
    report->arb_leaves += tally.arb;
    report->undecided_leaves += tally.undecided;
    CheckPartVerdict(parts[i], specs[i], replayed.back(), witness_part == specs[i].name, where, problems);
    boxes += static_cast<long>(replayed.back().leaves.size());
    for (const Leaf& l : replayed.back().leaves) depth = std::max(depth, l.depth);
  }
  if (ob.at("counts").at("boxes").get<long>() != boxes) problems->push_back("box count differs from the trees");
  if (ob.at("counts").value("depth", json()) != depth) {
    problems->push_back("counts.depth is " + ob.at("counts").value("depth", json()).dump() +
                        " but the trees give " + std::to_string(depth));
  }
  const bool listed = boxes <= kExplicitBoxLimit;  // verify's rule (ToJson)
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool has = parts[i].contains("boxes");
    const bool omitted = parts[i].value("boxes_omitted", json()) == kBoxesOmittedText;
    if (has != listed || omitted == listed || (has && parts[i].contains("boxes_omitted"))) {
      problems->push_back("part '" + specs[i].name + "': verify " +
                          (listed ? "lists the boxes of an obligation of " : "omits the boxes of one of ") +
                          std::to_string(boxes) + " boxes (limit " + std::to_string(kExplicitBoxLimit) +
                          (listed ? "), without boxes_omitted" : ") with boxes_omitted \"" +
                                                                     std::string(kBoxesOmittedText) + "\""));
    }
  }
  return replayed;
}

/// The stored claims, details and witness against the values the recipe re-derives;
/// `derived` is the recipe's verdict before the hypotheses (a downgrade adds its note).
void CheckDerivedFields(const json& ob, const Expectation& e, Verdict derived, Verdict given,
                        const std::vector<Hypothesis>& hypotheses, std::vector<std::string>* problems,
                        CheckReport* report) {
  const std::string recipe = ob.at("recipe").get<std::string>();
  auto compare = [&](const char* key, const json& want, const std::vector<std::string>& skip) {
    if (auto d = FirstJsonDifference(ob.at(key), want, key, skip)) problems->push_back(DifferenceLine(*d));
  };
  if (e.claims.is_null()) {
    report->not_vouched.insert(recipe + ": claims (not re-derived)");
  } else {
    compare("claims", e.claims, {});
  }
  if (e.details.is_null()) {
    report->not_vouched.insert(recipe + ": details (not re-derived)");
  } else {
    json details = e.details;
    if (given != derived) details["downgraded"] = DowngradeNote(derived, hypotheses);
    for (const std::string& key : e.unvouched_details) {
      if (!ob.at("details").contains(key)) problems->push_back("details." + key + " is missing");
      report->not_vouched.insert(recipe + ": details." + key + " (a record of verify's search)");
    }
    compare("details", details, e.unvouched_details);
  }
  // A stored witness the recipe did not confirm is reported by the recipe, with the reason.
  if (e.witness_derived || e.problems.empty()) compare("witness", e.witness_derived ? e.witness : json(), {});
}

/// The part of an obligation's re-check that needs no earlier obligation (its split trees
/// replayed, its recipe's verdict, margin and fields): independent of the other obligations,
/// so CheckCertificate runs it for several at once, then finishes each in order.
struct ReplayedObligation {
  std::string refusal;      ///< a problem that ends its re-check (unknown recipe, unusable inputs)
  std::string error;        ///< an exception's message: the entry is malformed
  bool threw{false};
  std::exception_ptr other;  ///< anything else thrown, rethrown on the calling thread
  std::vector<std::string> problems;
  CheckReport tally;        ///< its leaf, witness and derived counts
  Verdict stored{Verdict::kInconclusive};
  std::optional<Expectation> expectation;  ///< the recipe's, when its trees replayed cleanly
};

ReplayedObligation ReplayObligation(const json& ob) {
  ReplayedObligation r;
  try {
    const std::string id = ob.at("id").get<std::string>();
    const Recipe* recipe = FindRecipe(ob.at("recipe").get<std::string>());
    if (recipe == nullptr) {
      r.refusal = id + ": unknown recipe '" + ob.at("recipe").get<std::string>() + "'";
      return r;
    }
    std::vector<PartSpec> specs;
    try {
      specs = recipe->parts(ob.at("inputs"), ob.at("claims"));
    } catch (const std::exception& e) {
      r.refusal = id + ": inputs or claims unusable: " + e.what();
      return r;
    }
    const std::vector<ReplayedPart> replayed = ReplayParts(ob, specs, &r.problems, &r.tally);
    r.stored = ParseVerdict(ob.at("verdict").get<std::string>());
    if (r.problems.empty()) {
      r.expectation = recipe->expect(ob, specs, replayed);
      const Expectation& e = *r.expectation;
      r.problems.insert(r.problems.end(), e.problems.begin(), e.problems.end());
      r.tally.boost_witnesses += e.boost.witnesses;
      r.tally.arb_witnesses += e.arb.witnesses;
      r.tally.boost_derived += e.boost.derived;
      r.tally.arb_derived += e.arb.derived;
    }
  } catch (const std::exception& e) {
    r.threw = true;
    r.error = e.what();
  } catch (...) {
    r.other = std::current_exception();
  }
  return r;
}

/// The rest, in certificate order: the hypotheses (from the obligations before it), the
/// verdict, margin and fields against the stored ones. Throws for a malformed entry.
void FinishObligation(const json& ob, ReplayedObligation& r, EarlierObligations* earlier, CheckReport* report) {
  report->boost_leaves += r.tally.boost_leaves;
  report->arb_leaves += r.tally.arb_leaves;
  report->undecided_leaves += r.tally.undecided_leaves;
  report->boost_witnesses += r.tally.boost_witnesses;
  report->arb_witnesses += r.tally.arb_witnesses;
  report->boost_derived += r.tally.boost_derived;
  report->arb_derived += r.tally.arb_derived;
  if (r.other) std::rethrow_exception(r.other);
  if (r.threw) throw std::runtime_error(r.error);
  if (!r.refusal.empty()) {
    report->problems.push_back(r.refusal);
    return;
  }
  const std::string id = ob.at("id").get<std::string>();
  std::vector<std::string>& problems = r.problems;
  const Verdict stored = r.stored;
  if (r.expectation) {
    Expectation& e = *r.expectation;
    // A PROVED derivation whose hypothesis is REFUTED may not say PROVED.
    const std::vector<Hypothesis> hypotheses = CheckHypotheses(ob, *earlier, &problems, report);
    const Verdict derived = e.verdict;
    e.verdict = VerdictGiven(e.verdict, hypotheses);
    if (!ob.contains("verdict_text") || ob.at("verdict_text") != VerdictText(stored, hypotheses)) {
      problems.push_back("verdict_text differs from \"" + VerdictText(stored, hypotheses) + "\"");
    }
    if (stored != e.verdict) {
      problems.push_back(std::string("verdict ") + VerdictName(stored) + " but the re-check gives " +
                         VerdictName(e.verdict));
    }
    if (!SameNumber(NumberFrom(ob.at("margin")), e.margin)) {
      problems.push_back("margin " + ob.at("margin").dump() + " but the re-check gives " + NumberJson(e.margin).dump());
    }
    CheckDerivedFields(ob, e, derived, e.verdict, hypotheses, &problems, report);
  }
  (*earlier)[id] = {stored, ob.at("inputs"), ob.at("claims"), NumberFrom(ob.at("margin"))};
  for (const auto& p : problems) report->problems.push_back(id + ": " + p);
  if (problems.empty()) report->accepted.push_back(id);
}

/// ReplayObligation of every obligation, on up to `threads` threads (each result in its slot,
/// so the order and the results are the serial ones).
std::vector<ReplayedObligation> ReplayAll(const json& obligations, int threads) {
  std::vector<ReplayedObligation> out(obligations.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < out.size(); i = next++) out[i] = ReplayObligation(obligations[i]);
  };
  const std::size_t helpers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), out.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < helpers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return out;
}

/// The top-level fields every certificate of this build holds as they are
/// (CertificateConstants); the timings and provenance are listed as not vouched for.
void CheckConstants(const json& certificate, CheckReport* report) {
  const json constants = CertificateConstants();
  for (const auto& item : constants.items()) {
    if (auto d = FirstJsonDifference(certificate.value(item.key(), json()), item.value(), item.key())) {
      report->problems.push_back("top level: " + DifferenceLine(*d));
    }
  }
  report->not_vouched.insert("timings: total_seconds and every obligation's and part's seconds");
  report->not_vouched.insert("provenance: auvform_version, created and libraries (which build wrote the file)");
  report->not_vouched.insert("search choices: each split tree, O3's certified_sup and O7's levels are checked as "
                             "proofs, not as the ones verify's search picks (the checker runs no branch and bound)");
}

}  // namespace

CheckReport CheckCertificate(const json& certificate, const VerificationInputs* scenario, int threads) {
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
  CheckConstants(certificate, &report);
  EarlierObligations earlier;
  const json& obligations = certificate.at("obligations");
  std::vector<ReplayedObligation> replayed = ReplayAll(obligations, threads);
  for (std::size_t i = 0; i < obligations.size(); ++i) {
    const json& ob = obligations[i];
    try {
      FinishObligation(ob, replayed[i], &earlier, &report);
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

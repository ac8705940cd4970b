// The JSON form of the typed campaign results (campaign/campaign_results.hpp): the one
// place that names the keys of samples.jsonl, manifest.json and campaign.json.
#include "campaign/campaign_results.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/json_fields.hpp"
#include "lyapunov/assumptions.hpp"

namespace auvform {
namespace campaign {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kNullReadsAs = std::numeric_limits<double>::quiet_NaN();

/// null for NaN (JSON has no NaN), the number otherwise.
json NumberOrNullJson(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

/// A JSON element that is a number or null (NaN); `what` names it in the error.
double ElementNumber(const json& j, const JsonFields& parent, const std::string& what) {
  if (j.is_null()) return kNullReadsAs;
  if (!j.is_number()) parent.Fail(what, "a number or null", j);
  return j.get<double>();
}

/// Equal, or both NaN (a JSON null reads back as NaN).
bool SameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

const char* SourcePrefix(CheckSource s) {
  switch (s) {
    case CheckSource::kLyapunov: return "lyapunov";
    case CheckSource::kVerify: return "verify";
    case CheckSource::kAdversary: return "adversary";
  }
  return "?";
}

Verdict VerdictFrom(const json& j, const JsonFields& parent, const std::string& what) {
  if (j.is_string()) {
    try {
      return ParseVerdict(j.get<std::string>());
    } catch (const std::invalid_argument&) {
    }
  }
  parent.Fail(what, "a verdict (PROVED, REFUTED, INCONCLUSIVE, NOT REFUTED)", j);
}

CheckId CheckIdFrom(const std::string& key, const JsonFields& parent, const std::string& what) {
  try {
    return CheckId::Parse(key);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(parent.doc() + ": \"" + parent.Name(what) + "\": " + e.what());
  }
}

Analysis AnalysisFrom(const json& j, const JsonFields& parent, const std::string& what) {
  for (Analysis a : {Analysis::kSimulate, Analysis::kLyapunov, Analysis::kVerify, Analysis::kAdversary}) {
    if (j.is_string() && j.get<std::string>() == AnalysisName(a)) return a;
  }
  parent.Fail(what, "an analysis (simulate, lyapunov, verify, adversary)", j);
}

ordered_json SummaryJson(const ValueSummary& s) {
  ordered_json j = {{"unit", s.unit}, {"count", s.count}};
  if (s.count == 0) return j;
  j["min"] = s.min;
  j["median"] = s.median;
  j["p95"] = s.p95;
  j["max"] = s.max;
  j["mean"] = s.mean;
  j["histogram"] = {{"lo", s.histogram.lo}, {"bin_width", s.histogram.bin_width}, {"counts", s.histogram.counts}};
  return j;
}

ValueSummary SummaryFrom(const JsonFields& parent, const char* key) {
  const JsonFields f = parent.Object(key);
  ValueSummary s;
  s.unit = f.Get<std::string>("unit");
  s.count = f.Get<std::size_t>("count");
  if (s.count == 0) return s;
  s.min = f.NumberOrNull("min", kNullReadsAs);
  s.median = f.NumberOrNull("median", kNullReadsAs);
  s.p95 = f.NumberOrNull("p95", kNullReadsAs);
  s.max = f.NumberOrNull("max", kNullReadsAs);
  s.mean = f.NumberOrNull("mean", kNullReadsAs);
  const JsonFields h = f.Object("histogram");
  s.histogram.lo = h.Get<double>("lo");
  s.histogram.bin_width = h.Get<double>("bin_width");
  const json& counts = h.Array("counts");
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (!counts[i].is_number_integer()) h.Fail("counts[" + std::to_string(i) + "]", "an integer", counts[i]);
    s.histogram.counts.push_back(counts[i].get<int>());
  }
  return s;
}

/// A BudgetRefutation's keys (samples.jsonl and campaign.json's "budget_test.first").
template <class J>
J BudgetJson(const BudgetRefutation& b) {
  return {{"vehicle", b.vehicle},       {"t_s", b.t},         {"free_force_norm_N", b.free_force_norm},
          {"nn_cover_N", b.nn_cover},   {"rho_M_N", b.rho_max}, {"excess_N", b.excess}};
}

BudgetRefutation BudgetFrom(const JsonFields& f) {
  return {f.Get<std::string>("vehicle"), f.Get<double>("t_s"),     f.Get<double>("free_force_norm_N"),
          f.Get<double>("nn_cover_N"),   f.Get<double>("rho_M_N"), f.Get<double>("excess_N")};
}

}  // namespace

bool BudgetRefutation::operator==(const BudgetRefutation& o) const {
  return vehicle == o.vehicle && SameNumber(t, o.t) && SameNumber(free_force_norm, o.free_force_norm) &&
         SameNumber(nn_cover, o.nn_cover) && SameNumber(rho_max, o.rho_max) && SameNumber(excess, o.excess);
}

std::string BudgetRefutationSummary::Line() const {
  if (refuting == 0) {
    return "A_NN with A_rho's budget NOT REFUTED (sampled) by the runs of " + std::to_string(monitored) +
           " samples: ||F_free|| <= W_M sqrt(N_h+1) + rho_M at every output sample";
  }
  lyapunov::BudgetTest b;
  b.t = first.t;
  b.free_force_norm = first.free_force_norm;
  b.nn_cover = first.nn_cover;
  b.rho_max = first.rho_max;
  return "A_NN with A_rho's budget REFUTED by the run on " + std::to_string(refuting) + " of " +
         std::to_string(monitored) + " samples for every W with ||W||_F <= W_M (sampled): first sample " +
         std::to_string(first_k) + " " + b.Text(first.vehicle);
}

bool BudgetRefutationSummary::operator==(const BudgetRefutationSummary& o) const {
  return monitored == o.monitored && refuting == o.refuting && first_k == o.first_k && first == o.first;
}

// ---- CheckId ----

std::string CheckId::Text() const { return std::string(SourcePrefix(source)) + "." + name; }

CheckId CheckId::Parse(const std::string& text) {
  const auto dot = text.find('.');
  if (dot != std::string::npos && dot + 1 < text.size()) {
    const std::string prefix = text.substr(0, dot);
    for (CheckSource s : {CheckSource::kLyapunov, CheckSource::kVerify, CheckSource::kAdversary}) {
      if (prefix == SourcePrefix(s)) return {s, text.substr(dot + 1)};
    }
  }
  throw std::invalid_argument("not a verdict id '" + text + "' (expected lyapunov.NAME, verify.ID or adversary.NAME)");
}

// ---- SampleResult (a line of samples.jsonl) ----

json SampleResult::ToJson() const {
  json v = json::array();
  for (double x : values) v.push_back(NumberOrNullJson(x));
  json vj = json::object();
  for (const auto& [id, verdict] : verdicts) vj[id.Text()] = VerdictName(verdict);
  json j = {{"k", k},
          {"ok", ok},
          {"error", ok ? json(nullptr) : json(error)},
          {"values", v},
          {"late_error_m", NumberOrNullJson(late_error)},
          {"peak_tau", {NumberOrNullJson(peak_tau[0]), NumberOrNullJson(peak_tau[1]), NumberOrNullJson(peak_tau[2])}},
          {"saturated_time_s", NumberOrNullJson(saturated_time)},
          {"verdicts", vj},
          {"J_star_m2", NumberOrNullJson(j_star)},
          {"adversary_ipopt_status", adversary_status ? json(optim::StatusName(*adversary_status)) : json(nullptr)},
          {"seconds", seconds}};
  // Only on a refuting sample: the lines of earlier builds read back and write out unchanged.
  if (budget_refutation) j["budget_refutation"] = BudgetJson<json>(*budget_refutation);
  if (!reasons.empty()) {  // only with an INCONCLUSIVE verdict, for the same reason
    json rj = json::object();
    for (const auto& [id, reason] : reasons) rj[id.Text()] = reason;
    j["reasons"] = rj;
  }
  return j;
}

SampleResult SampleResult::FromJson(const json& j) {
  const JsonFields f(j, "sample");
  SampleResult r;
  r.k = f.Get<int>("k");
  r.ok = f.Get<bool>("ok");
  if (!r.ok) r.error = f.Get<std::string>("error");
  const json& values = f.Array("values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    r.values.push_back(ElementNumber(values[i], f, "values[" + std::to_string(i) + "]"));
  }
  r.late_error = f.NumberOrNull("late_error_m", kNullReadsAs);
  const json& tau = f.Array("peak_tau");
  if (tau.size() != 3) f.Fail("peak_tau", "an array of 3", tau);
  for (std::size_t c = 0; c < 3; ++c) r.peak_tau[c] = ElementNumber(tau[c], f, "peak_tau[" + std::to_string(c) + "]");
  r.saturated_time = f.NumberOrNull("saturated_time_s", kNullReadsAs);
  const JsonFields verdicts = f.Object("verdicts");
  for (const auto& [key, verdict] : f.At("verdicts").items()) {
    r.verdicts[CheckIdFrom(key, verdicts, key)] = VerdictFrom(verdict, verdicts, key);
  }
  r.j_star = f.NumberOrNull("J_star_m2", kNullReadsAs);
  // Absent in logs of earlier versions; null when the adversary did not run.
  if (f.Has("adversary_ipopt_status") && !f.At("adversary_ipopt_status").is_null()) {
    r.adversary_status = optim::StatusFromName(f.Get<std::string>("adversary_ipopt_status"));
    if (!r.adversary_status) f.Fail("adversary_ipopt_status", "an Ipopt status name", f.At("adversary_ipopt_status"));
  }
  r.seconds = f.Get<double>("seconds");
  if (f.Has("budget_refutation")) r.budget_refutation = BudgetFrom(f.Object("budget_refutation"));
  if (f.Has("reasons")) {
    const JsonFields reasons = f.Object("reasons");
    for (const auto& [key, reason] : f.At("reasons").items()) {
      r.reasons[CheckIdFrom(key, reasons, key)] = reasons.Get<std::string>(key.c_str());
    }
  }
  return r;
}

bool SampleResult::operator==(const SampleResult& o) const {
  if (values.size() != o.values.size()) return false;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!SameNumber(values[i], o.values[i])) return false;
  }
  for (int c = 0; c < 3; ++c) {
    if (!SameNumber(peak_tau[c], o.peak_tau[c])) return false;
  }
  return k == o.k && ok == o.ok && error == o.error && SameNumber(late_error, o.late_error) &&
         SameNumber(saturated_time, o.saturated_time) && verdicts == o.verdicts && SameNumber(j_star, o.j_star) &&
         adversary_status == o.adversary_status && budget_refutation == o.budget_refutation &&
         reasons == o.reasons && SameNumber(seconds, o.seconds);
}

// ---- CampaignManifest ----

ordered_json CampaignManifest::ToJson() const {
  return {{"campaign", campaign},
          {"campaign_file", campaign_file},
          {"campaign_sha256", campaign_sha256},
          {"scenario", scenario},
          {"scenario_sha256", scenario_sha256},
          {"samples", samples},
          {"seed", seed},
          {"shard", shard}};
}

CampaignManifest CampaignManifest::FromJson(const json& j, const std::string& doc) {
  const JsonFields f(j, doc);
  CampaignManifest m;
  m.campaign = f.Get<std::string>("campaign");
  m.campaign_file = f.Get<std::string>("campaign_file");
  m.campaign_sha256 = f.Get<std::string>("campaign_sha256");
  m.scenario = f.Get<std::string>("scenario");
  m.scenario_sha256 = f.Get<std::string>("scenario_sha256");
  m.samples = f.Get<int>("samples");
  m.seed = f.Get<std::uint64_t>("seed");
  m.shard = f.Get<std::string>("shard");
  return m;
}

bool CampaignManifest::operator==(const CampaignManifest& o) const {
  return campaign == o.campaign && campaign_file == o.campaign_file && campaign_sha256 == o.campaign_sha256 &&
         scenario == o.scenario && scenario_sha256 == o.scenario_sha256 && samples == o.samples && seed == o.seed &&
         shard == o.shard;
}

// ---- the parts of campaign.json ----

bool Histogram::operator==(const Histogram& o) const {
  return SameNumber(lo, o.lo) && SameNumber(bin_width, o.bin_width) && counts == o.counts;
}

bool ValueSummary::operator==(const ValueSummary& o) const {
  if (unit != o.unit || count != o.count) return false;
  return count == 0 || (SameNumber(min, o.min) && SameNumber(median, o.median) && SameNumber(p95, o.p95) && SameNumber(max, o.max) &&
                        SameNumber(mean, o.mean) && histogram == o.histogram);
}

bool VaryEntry::operator==(const VaryEntry& o) const {
  return field == o.field && distribution == o.distribution && unit == o.unit && shared == o.shared &&
         vehicles == o.vehicles;
}

bool SampleCounts::operator==(const SampleCounts& o) const {
  return samples == o.samples && ok == o.ok && failed == o.failed;
}

bool AdversarySearchSummary::operator==(const AdversarySearchSummary& o) const {
  return iterations_per_sample == o.iterations_per_sample && SameNumber(wall_time_cap_s, o.wall_time_cap_s) &&
         stopped_by_wall_time_cap == o.stopped_by_wall_time_cap;
}

bool TorqueLimits::operator==(const TorqueLimits& o) const {
  return SameNumber(tau_u, o.tau_u) && SameNumber(tau_q, o.tau_q) && SameNumber(tau_r, o.tau_r);
}

bool WorstSample::operator==(const WorstSample& o) const {
  return k == o.k && SameNumber(late_error_m, o.late_error_m) && rerun == o.rerun;
}

bool FailedSample::operator==(const FailedSample& o) const {
  return k == o.k && error == o.error && rerun == o.rerun;
}

ordered_json CampaignTiming::ToJson() const {
  return {{"wall_seconds", wall_seconds},
          {"ranks", ranks},
          {"samples_per_second", samples_per_second},
          {"note", "the only part that depends on the process layout and the machine"}};
}

CampaignTiming CampaignTiming::FromJson(const json& j, const std::string& doc) {
  const JsonFields f = JsonFields(j, doc).Object("timing");
  CampaignTiming t;
  t.wall_seconds = f.Get<double>("wall_seconds");
  t.ranks = f.Get<int>("ranks");
  t.samples_per_second = f.Get<double>("samples_per_second");
  return t;
}

bool CampaignTiming::operator==(const CampaignTiming& o) const {
  return SameNumber(wall_seconds, o.wall_seconds) && ranks == o.ranks && SameNumber(samples_per_second, o.samples_per_second);
}

// ---- CampaignSummary (campaign.json) ----

ordered_json CampaignSummary::ToJson() const {
  ordered_json j = manifest.ToJson();
  ordered_json a = ordered_json::array();
  for (Analysis x : analyses) a.push_back(AnalysisName(x));
  j["analyses"] = a;
  ordered_json vj = ordered_json::array();
  for (const auto& v : vary) {
    vj.push_back({{"field", v.field}, {"distribution", v.distribution}, {"unit", v.unit}, {"shared", v.shared},
                  {"vehicles", v.vehicles}});
  }
  j["vary"] = vj;
  j["partial"] = partial;
  j["counts"] = {{"samples", counts.samples}, {"ok", counts.ok}, {"failed", counts.failed}};
  j["late_error"] = SummaryJson(late_error);
  j["peak_tau_u"] = SummaryJson(peak_tau_u);
  j["peak_tau_q"] = SummaryJson(peak_tau_q);
  j["peak_tau_r"] = SummaryJson(peak_tau_r);
  j["saturated_time"] = SummaryJson(saturated_time);
  if (j_star) j["J_star"] = SummaryJson(*j_star);
  if (adversary_search) {
    j["adversary_search"] = {{"iterations_per_sample", adversary_search->iterations_per_sample},
                             {"wall_time_cap_s", adversary_search->wall_time_cap_s},
                             {"stopped_by_wall_time_cap", adversary_search->stopped_by_wall_time_cap},
                             {"note", "a J* stopped by the cap depends on the machine's load; the others do not"}};
  }
  if (torque_limits) {
    j["torque_limits"] = {{"tau_u", torque_limits->tau_u}, {"tau_q", torque_limits->tau_q},
                          {"tau_r", torque_limits->tau_r}, {"unit", "N, N*m, N*m"}};
  }
  if (budget_test) {
    j["budget_test"] = {{"monitored_samples", budget_test->monitored},
                        {"refuting_samples", budget_test->refuting},
                        {"first_k", budget_test->first_k < 0 ? ordered_json(nullptr) : ordered_json(budget_test->first_k)},
                        {"first", budget_test->first_k < 0 ? ordered_json(nullptr) : BudgetJson<ordered_json>(budget_test->first)},
                        {"line", budget_test->Line()},
                        {"definition", "a sample of a run with ||F_free||_2 > W_M sqrt(N_h+1) + rho_M refutes A_NN "
                                       "with A_rho's budget for every W with ||W||_F <= W_M (rho_M - d_F <= rho_M)"}};
  }
  ordered_json counts_json = ordered_json::object();
  for (const auto& [id, per] : verdict_counts) {
    std::map<std::string, int> by_name;  // the verdicts in the order of their names
    for (const auto& [verdict, n] : per) by_name[VerdictName(verdict)] = n;
    counts_json[id.Text()] = by_name;
  }
  j["verdict_counts"] = counts_json;
  if (!inconclusive_reasons.empty()) {  // absent in campaign.json of earlier builds, which read back unchanged
    ordered_json reasons_json = ordered_json::object();
    for (const auto& [id, why] : inconclusive_reasons) reasons_json[id.Text()] = {{"k", why.k}, {"reason", why.reason}};
    j["inconclusive_reasons"] = reasons_json;
  }
  ordered_json worst = ordered_json::array();
  for (const auto& w : worst_late_error) {
    worst.push_back({{"k", w.k}, {"late_error_m", w.late_error_m}, {"rerun", w.rerun}});
  }
  j["worst_late_error"] = worst;
  ordered_json failed = ordered_json::array();
  for (const auto& x : failures) failed.push_back({{"k", x.k}, {"error", x.error}, {"rerun", x.rerun}});
  j["failures"] = failed;
  j["timing"] = timing.ToJson();
  return j;
}

CampaignSummary CampaignSummary::FromJson(const json& j) {
  const std::string doc = "campaign.json";
  const JsonFields f(j, doc);
  CampaignSummary s;
  s.manifest = CampaignManifest::FromJson(j, doc);
  const json& analyses = f.Array("analyses");
  for (std::size_t i = 0; i < analyses.size(); ++i) {
    s.analyses.push_back(AnalysisFrom(analyses[i], f, "analyses[" + std::to_string(i) + "]"));
  }
  for (std::size_t i = 0; i < f.Array("vary").size(); ++i) {
    const JsonFields v = f.Element("vary", i);
    s.vary.push_back({v.Get<std::string>("field"), v.Get<std::string>("distribution"), v.Get<std::string>("unit"),
                      v.Get<bool>("shared"), v.Get<std::size_t>("vehicles")});
  }
  s.partial = f.Get<bool>("partial");
  const JsonFields counts = f.Object("counts");
  s.counts = {counts.Get<std::size_t>("samples"), counts.Get<int>("ok"), counts.Get<int>("failed")};
  s.late_error = SummaryFrom(f, "late_error");
  s.peak_tau_u = SummaryFrom(f, "peak_tau_u");
  s.peak_tau_q = SummaryFrom(f, "peak_tau_q");
  s.peak_tau_r = SummaryFrom(f, "peak_tau_r");
  s.saturated_time = SummaryFrom(f, "saturated_time");
  if (f.Has("J_star")) s.j_star = SummaryFrom(f, "J_star");
  if (f.Has("adversary_search")) {
    const JsonFields a = f.Object("adversary_search");
    s.adversary_search = AdversarySearchSummary{a.Get<int>("iterations_per_sample"), a.Get<double>("wall_time_cap_s"),
                                                a.Get<int>("stopped_by_wall_time_cap")};
  }
  if (f.Has("torque_limits")) {
    const JsonFields t = f.Object("torque_limits");
    s.torque_limits = TorqueLimits{t.NumberOrNull("tau_u", kNullReadsAs), t.NumberOrNull("tau_q", kNullReadsAs),
                                   t.NumberOrNull("tau_r", kNullReadsAs)};
  }
  if (f.Has("budget_test")) {
    const JsonFields b = f.Object("budget_test");
    BudgetRefutationSummary t;
    t.monitored = b.Get<int>("monitored_samples");
    t.refuting = b.Get<int>("refuting_samples");
    if (!b.At("first_k").is_null()) {
      t.first_k = b.Get<int>("first_k");
      t.first = BudgetFrom(b.Object("first"));
    }
    s.budget_test = t;
  }
  const JsonFields vc = f.Object("verdict_counts");
  for (const auto& [key, per] : f.At("verdict_counts").items()) {
    const CheckId id = CheckIdFrom(key, vc, key);
    const JsonFields p = vc.Object(key.c_str());
    auto& out = s.verdict_counts[id];
    for (const auto& [verdict, n] : per.items()) {
      const Verdict v = VerdictFrom(json(verdict), p, verdict);
      out[v] = p.Get<int>(verdict.c_str());
    }
  }
  if (f.Has("inconclusive_reasons")) {  // absent in campaign.json of earlier versions
    const JsonFields ir = f.Object("inconclusive_reasons");
    for (const auto& [key, why] : f.At("inconclusive_reasons").items()) {
      const JsonFields w = ir.Object(key.c_str());
      s.inconclusive_reasons[CheckIdFrom(key, ir, key)] = {w.Get<int>("k"), w.Get<std::string>("reason")};
    }
  }
  for (std::size_t i = 0; i < f.Array("worst_late_error").size(); ++i) {
    const JsonFields w = f.Element("worst_late_error", i);
    s.worst_late_error.push_back({w.Get<int>("k"), w.NumberOrNull("late_error_m", kNullReadsAs), w.Get<std::string>("rerun")});
  }
  for (std::size_t i = 0; i < f.Array("failures").size(); ++i) {
    const JsonFields x = f.Element("failures", i);
    s.failures.push_back({x.Get<int>("k"), x.Get<std::string>("error"), x.Get<std::string>("rerun")});
  }
  s.timing = CampaignTiming::FromJson(j, doc);
  return s;
}

bool CampaignSummary::operator==(const CampaignSummary& o) const {
  return manifest == o.manifest && analyses == o.analyses && vary == o.vary && partial == o.partial &&
         counts == o.counts && late_error == o.late_error && peak_tau_u == o.peak_tau_u &&
         peak_tau_q == o.peak_tau_q && peak_tau_r == o.peak_tau_r && saturated_time == o.saturated_time &&
         j_star == o.j_star && adversary_search == o.adversary_search && torque_limits == o.torque_limits &&
         budget_test == o.budget_test &&
         verdict_counts == o.verdict_counts && inconclusive_reasons == o.inconclusive_reasons &&
         worst_late_error == o.worst_late_error && failures == o.failures &&
         timing == o.timing;
}

}  // namespace campaign
}  // namespace auvform

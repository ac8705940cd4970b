#include "verification/certificate.hpp"

#include <Eigen/Core>
#include <boost/version.hpp>

#include <cfenv>
#include <ctime>

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

const char* RoundingModeName() {
  switch (std::fegetround()) {
    case FE_TONEAREST: return "to nearest";
    case FE_UPWARD: return "upward";
    case FE_DOWNWARD: return "downward";
    case FE_TOWARDZERO: return "toward zero";
  }
  return "unknown";
}

json Summary(const std::vector<Obligation>& obligations) {
  json counts = {{"PROVED", 0}, {"REFUTED", 0}, {"INCONCLUSIVE", 0}};
  for (const auto& o : obligations) counts[VerdictName(o.verdict)] = counts[VerdictName(o.verdict)].get<int>() + 1;
  return counts;
}

}  // namespace

std::string UtcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

json CertificateConstants() {
  return {
      {"format_version", 1},
      {"note", "docs/theory.md §§2-8 are a reconstruction of Shojaei (2016); O7 certifies a simplified loop"},
      {"arithmetic",
       {{"rounding_mode_outside_interval_ops", RoundingModeName()},
        {"interval_policy", "boost::numeric::interval<double> default policy "
                            "(save_state<rounded_arith_opp<double>>), compiled with -frounding-math"},
        {"transcendental_widening_ulps", kTranscUlps},
        {"transcendental_method", "libm in round-to-nearest, each endpoint widened outward by "
                                  "nextafter (glibc documents <= 2 ulp); sin/cos period-aware"},
        {"decimal_inputs", "gains and constants enclose both the decimal text and its double"}}}};
}

json MakeCertificate(const VerifyResult& result, const CertificateMeta& meta, long explicit_box_limit) {
  json obligations = json::array();
  for (const auto& o : result.obligations) obligations.push_back(ToJson(o, explicit_box_limit));
  json cert = {
      {"format", "auvform-certificate"},
      {"auvform_version", meta.auvform_version},
      {"created", meta.created},
      {"scenario", meta.scenario_text.empty()
                       ? json{{"name", meta.scenario_name}, {"sha256", meta.scenario_hash}}
                       : json{{"name", meta.scenario_name}, {"sha256", meta.scenario_hash},
                              {"text", meta.scenario_text}}},
      {"libraries",
       {{"boost", BOOST_LIB_VERSION},
        {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                      std::to_string(EIGEN_MINOR_VERSION)},
        {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
        {"compiler", std::string("g++ ") + __VERSION__}}},
      {"total_seconds", result.seconds},
      {"summary", Summary(result.obligations)},
      {"partial", result.interrupted},
      {"interrupted", result.interrupted},
      {"obligations", obligations}};
  cert.update(CertificateConstants());
  if (!result.groups_not_evaluated.empty()) {
    cert["groups_not_evaluated"] = result.groups_not_evaluated;
    cert["groups_not_evaluated_reason"] = kGroupsNotEvaluatedReason;
  }
  return cert;
}

}  // namespace verification
}  // namespace auvform

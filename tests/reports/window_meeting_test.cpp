// The meeting of O4's e_bound_window and the adversary's worst case in its window
// (docs/theory.md §5.8, reports/report_bounds.cpp): below a certified bound it is consistent;
// above a bound whose O4 is not PROVED it contradicts a hypothesis; above a certified bound it
// is a bug of the tool, which the report marks in red. A planted bound of half the found
// error is caught. Synthetic certificates of one O4 obligation.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "reports/html_page.hpp"
#include "reports/report_facts.hpp"
#include "verification/certificate.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform::report {
namespace window_meeting_test_file {

using Catch::Matchers::Contains;

/// A certificate of one O4 obligation with the given verdict and, when `bound` > 0,
/// e_bound_window = [bound, bound] [m].
nlohmann::json Certificate(Verdict verdict, double bound) {
  verification::Obligation o4;
  o4.id = o4.recipe = verification::recipe::kO4UltimateBound;
  o4.verdict = verdict;
  verification::O4Claims c;
  c.level_certified = bound > 0.0;
  if (bound > 0.0) c.e_bound_window = verification::IntervalClaim{bound, bound};
  o4.claims = c.ToJson();
  o4.details = verification::O4Details{}.ToJson();
  verification::VerifyResult vr;
  vr.obligations = {o4};
  return verification::MakeCertificate(vr, {"synthetic", "0", "test", "2026-01-01T00:00:00Z", ""});
}

std::vector<verification::StoredObligation> O4s(Verdict verdict, double bound) {
  ReportData d;
  d.certificate = Certificate(verdict, bound);
  return CertificateObligations(d, verification::recipe::kO4UltimateBound);
}

/// Report data with that certificate and an adversary whose worst case reaches `found` [m]
/// in its window [74, 80] s.
ReportData Data(Verdict verdict, double bound, double found) {
  ReportData d;
  d.options = MakeReportOptions("", "out/report", true);
  d.monitor = lyapunov::MonitorResult{};
  d.certificate = Certificate(verdict, bound);
  d.adversary = AdversarySection{};
  d.adversary->window_start = 74.0;
  d.adversary->horizon = 80.0;
  d.adversary->worst_window_max_error = found;
  return d;
}

}  // namespace window_meeting_test_file

using namespace window_meeting_test_file;

TEST_CASE("a worst case below a certified window bound is consistent, above a conditional one contradicts it",
          "[report][bounds]") {
  const WindowMeeting ok = MeetWindowBound(O4s(Verdict::kProved, 0.5), 0.3);
  CHECK(ok.kind == MeetingKind::kCertified);
  CHECK(ok.bound == 0.5);
  CHECK_THAT(ok.text, Contains("certified: every O4 PROVED"));
  const WindowMeeting conditional = MeetWindowBound(O4s(Verdict::kInconclusive, 0.5), 0.3);
  CHECK(conditional.kind == MeetingKind::kConditional);
  CHECK_THAT(conditional.text, Contains("not certified: O4.ultimate_bound is INCONCLUSIVE"));
  const WindowMeeting contradicted = MeetWindowBound(O4s(Verdict::kInconclusive, 0.1), 0.3);
  CHECK(contradicted.kind == MeetingKind::kContradicted);
  const WindowMeeting none = MeetWindowBound(O4s(Verdict::kInconclusive, 0.0), 0.3);
  CHECK(none.kind == MeetingKind::kNoBound);
  CHECK_THAT(none.text, Contains("no certified level"));
}

TEST_CASE("a planted certified bound below the worst case found is caught as a bug and shown in red",
          "[report][bounds]") {
  const double found = 0.3;
  const ReportData d = Data(Verdict::kProved, 0.5 * found, found);
  ReportContent content;
  content.tightness = {CollectWindowTightness(d)};
  const TightnessRow& row = content.tightness.front();
  CHECK(row.bug);
  CHECK(row.ratio == Approx(2.0));
  CHECK_THAT(row.quantity, Contains("BUG"));
  CHECK_THAT(row.found, Contains("0.3 m in [74, 80] s"));
  CHECK_THAT(HtmlTightnessSection(content), Contains("<span class=\"badge v-refuted\">BUG</span>"));
  // The same found error under the true bound, and under a bound whose O4 is not PROVED.
  const ReportData fine = Data(Verdict::kProved, 2.0 * found, found);
  const TightnessRow ok = CollectWindowTightness(fine);
  CHECK_FALSE(ok.bug);
  CHECK(ok.ratio == Approx(0.5));
  CHECK_THAT(ok.found, Contains("bound / found = 2"));
  const TightnessRow conditional = CollectWindowTightness(Data(Verdict::kInconclusive, 0.5 * found, found));
  CHECK_FALSE(conditional.bug);
  CHECK_THAT(conditional.found, Contains("a hypothesis of O4 fails on this run"));
}

}  // namespace auvform::report

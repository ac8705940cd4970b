// Text helpers of the report (reports/report_text.hpp).
#include "tests/common/rc_support.hpp"

#include "report_test_support.hpp"
#include "reports/html_page.hpp"
#include "reports/report_text.hpp"

namespace auvform::report {
namespace text_test_file {

TEST_CASE("numbers, durations and HTML escapes") {
  CHECK(Num(304.526) == "304.5");
  CHECK(Num(std::nan("")) == "n/a");
  CHECK(Num(-1.0 / 0.0) == "−∞");
  CHECK(Duration(0.5) == "0.50 s");
  CHECK(Duration(75.0) == "75.0 s");
  CHECK(Duration(185.0) == "3 min 05 s");
  CHECK(HtmlEscape("<a href=\"x\">'&'</a>") == "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
}

TEST_CASE("the search's key figure says whether Ipopt converged, from adversary.json's starts") {
  nlohmann::json a = {{"ipopt_options", {{"tol", 1e-7}}},
                      {"ipopt_starts",
                       {{{"success", false}, {"status", "Maximum_Iterations_Exceeded"}, {"final_dual_infeasibility", 0.022}},
                        {{"success", false}, {"status", "Maximum_Iterations_Exceeded"}, {"final_dual_infeasibility", 0.012}}}}};
  CHECK(IpoptConvergenceText(a) ==
        "not converged in 2 of 2 starts (Maximum_Iterations_Exceeded; smallest final dual infeasibility 0.012, "
        "tol 1e-07): J* is the best point found, a lower bound on the worst case");
  a["ipopt_starts"][0] = {{"success", true}, {"status", "Solve_Succeeded"}, {"final_dual_infeasibility", 3e-10}};
  CHECK(IpoptConvergenceText(a).rfind("not converged in 1 of 2 starts (Maximum_Iterations_Exceeded; smallest "
                                      "final dual infeasibility 0.012, tol 1e-07)", 0) == 0);  // not the converged 3e-10
  a["ipopt_starts"][1] = a["ipopt_starts"][0];
  CHECK(IpoptConvergenceText(a) == "converged in all 2 starts (tol 1e-07)");
  a["ipopt_starts"].erase(1);
  CHECK(IpoptConvergenceText(a) == "converged in its only start (tol 1e-07)");
  // A start without a dual infeasibility (interrupted before its first iteration).
  a["ipopt_starts"] = {{{"success", false}, {"status", "Wall_Time_Exceeded"}, {"final_dual_infeasibility", nullptr}}};
  CHECK(IpoptConvergenceText(a).find("smallest final dual infeasibility -, tol 1e-07") != std::string::npos);
  CHECK(IpoptConvergenceText({{"ipopt_starts", nlohmann::json::array()}}) == "Ipopt did not run");
}

TEST_CASE("a shell word reads back as the same text in sh") {
  ::auvform::test::FixedProp("echo WORD prints the text", [] {
    const std::string s = *rc::gen::container<std::string>(rc::gen::elementOf(std::string("ab/._- '\"$`\\;&|*?")));
    RC_PRE(!s.empty());
    const auto r = report_test::RunShell("printf '%s' " + ShellWord(s));
    RC_ASSERT(r.out == s);
  });
}

}  // namespace text_test_file
}  // namespace auvform::report

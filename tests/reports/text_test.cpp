// Text helpers of the report (reports/report_text.hpp).
#include "tests/common/rc_support.hpp"

#include "report_test_support.hpp"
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

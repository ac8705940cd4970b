// gnuplot as a subprocess and the figure writer (reports/gnuplot.hpp, reports/figure.hpp).
#include <stdlib.h>

#include "tests/common/rc_support.hpp"

#include "report_test_support.hpp"
#include "reports/figure.hpp"
#include "reports/gnuplot.hpp"

namespace auvform::report {
namespace gnuplot_test_file {

using report_test::ReadText;
using report_test::TempDir;
using report_test::WriteText;

/// Sets an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

TEST_CASE("gnuplot's version is read from the program") {
  const std::string v = GnuplotVersion();
  CHECK(v.rfind("gnuplot ", 0) == 0);
}

TEST_CASE("a missing gnuplot is a clear error naming the Debian package") {
  const ScopedEnv env("AUVFORM_GNUPLOT", "/nonexistent/bin/gnuplot");
  try {
    GnuplotVersion();
    FAIL("no error for a missing gnuplot");
  } catch (const GnuplotError& e) {
    const std::string what = e.what();
    CHECK(what.find("/nonexistent/bin/gnuplot") != std::string::npos);
    CHECK(what.find("gnuplot-nox") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("a failing script is an error carrying gnuplot's message") {
  TempDir dir;
  WriteText(dir / "bad.gp", "set terminal svg\nset output 'bad.svg'\nplot sin(x) with nonsense\n");
  try {
    RunGnuplot(dir.path(), "bad.gp");
    FAIL("no error for a bad script");
  } catch (const GnuplotError& e) {
    const std::string what = e.what();
    CHECK(what.find("bad.gp") != std::string::npos);
    CHECK(what.find("exit status") != std::string::npos);
  }
}

TEST_CASE("a gnuplot warning (e.g. an empty data file) is an error, not a silent blank figure") {
  TempDir dir;
  WriteText(dir / "empty.dat", "# nothing\n");
  WriteText(dir / "warn.gp", "set terminal svg\nset output 'warn.svg'\nplot 'empty.dat' using 1:2 with lines\n");
  CHECK_THROWS_AS(RunGnuplot(dir.path(), "warn.gp"), GnuplotError);
}

TEST_CASE("RenderFigure writes the data, the script and an SVG titled like the figure") {
  TempDir dir;
  Figure f;
  f.id = "demo";
  f.title = "Demo: τ_{c,u} of leader\\_1";
  f.axis_labels = {"t [s]", "τ_u [N]"};
  f.data_files.push_back({"demo.dat", DataWriter("t[s] tau[N]").Row({0, 1}).Row({1, 2}).Row({2, 0.5}).text()});
  f.script = "set title " + Enh(f.title) + "\nset xlabel 't [s]'\nset ylabel 'τ_u [N]'\n"
             "plot 'demo.dat' using 1:2 with lines title 'demo'\n";
  RenderFigure(f, dir.path());
  const std::string svg = ReadText(dir / "demo.svg");
  CHECK(svg.find("<title>Demo: τc,u of leader_1</title>") != std::string::npos);
  CHECK(svg.find("<title>Gnuplot</title>") == std::string::npos);
  CHECK(ReadText(dir / "demo.gp").find("set output 'demo.svg'") != std::string::npos);
  const auto texts = report_test::SvgTexts(svg);
  CHECK(std::find(texts.begin(), texts.end(), "t [s]") != texts.end());
  CHECK(std::find(texts.begin(), texts.end(), "τu [N]") != texts.end());
  const auto manifest = FigureManifestEntry(f);
  CHECK(manifest.at("title") == "Demo: τc,u of leader_1");
  CHECK(manifest.at("axes").at(1) == "τu [N]");
}

TEST_CASE("DataWriter writes round-trip numbers, NaN for non-finite values, and blocks") {
  DataWriter w("x y");
  w.Row({0.1, -2.5e-300}).Break().Row({std::nan(""), 1.0 / 3.0}).Block();
  CHECK(w.text() == "# x y\n0.1 -2.5e-300\n\nNaN 0.3333333333333333\n\n\n");
}

TEST_CASE("plain text survives EnhancedLiteral: the drawn text is what was escaped") {
  ::auvform::test::FixedProp("PlainText(EnhancedLiteral(s)) == s, and no quote escapes the literal", [] {
    const std::string s = *rc::gen::container<std::string>(rc::gen::elementOf(
        std::string("abc_^{}@&~\\' x1[]")));
    const std::string lit = EnhancedLiteral(s);
    std::string unquoted;
    for (std::size_t i = 0; i < lit.size(); ++i) {
      if (lit[i] == '\'') {
        RC_ASSERT(i + 1 < lit.size());
        RC_ASSERT(lit[i + 1] == '\'');
        ++i;
      }
      unquoted += lit[i];
    }
    RC_ASSERT(PlainText(unquoted) == s);
  });
}

TEST_CASE("QuotedLines joins enhanced lines with a newline escape and escapes quotes") {
  CHECK(QuotedLines({"a_1", "say \"x\""}) == "\"a_1\\nsay \\\"x\\\"\"");
  CHECK(Enh("it's τ_{c}") == "'it''s τ_{c}'");
}

}  // namespace gnuplot_test_file
}  // namespace auvform::report

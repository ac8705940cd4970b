// The report in a real browser (fixture report_quick): headless Chromium (Debian package
// chromium, installed by scripts/test when missing) loads index.html, every figure must load
// and the page must log no error; the screenshot is kept as a test artefact. The same check
// must fail on a copy with a broken figure reference, a malformed SVG or a script error.
#include <regex>

#include "report_test_support.hpp"

namespace auvform::report_test {
namespace report_browser_test_file {

const std::string kDir = QuickReport();

void RequireChromium() {
  const CommandResult r = RunShell("command -v ${AUVFORM_CHROMIUM:-chromium}");
  INFO("headless Chromium is missing: install the Debian package chromium (scripts/test does)");
  REQUIRE(r.exit_code == 0);
}

/// A copy of the report's page and figures, to break on purpose.
void CopyReport(const TempDir& dir) {
  fs::copy_file(kDir + "/index.html", dir / "index.html");
  fs::copy(kDir + "/figures", dir / "figures", fs::copy_options::recursive);
}

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST_CASE("index.html renders in headless Chromium with every figure loaded and no error") {
  RequireChromium();
  fs::create_directories(ArtifactDir());
  const std::string shot = ArtifactDir() + "/report.png";
  fs::remove(shot);
  const PageLoad page = LoadPage(kDir + "/index.html", shot);
  INFO(page.log.substr(0, 4000));
  REQUIRE(page.ran);
  CHECK(page.load_check_done);
  const std::string html = ReadText(kDir + "/index.html");
  CHECK(page.images == static_cast<int>(Count(html, "<img ")));
  CHECK(page.images >= 10);
  CHECK(page.broken_images.empty());
  CHECK(page.page_errors.empty());
  CHECK(page.console.empty());
  CHECK(page.height > 2000);
  REQUIRE(fs::exists(shot));  // kept in build/test-artifacts/ for people to look at
  const std::string png = ReadText(shot);
  CHECK(png.substr(1, 3) == "PNG");
  CHECK(png.size() > 100000);
}

TEST_CASE("the browser check fails when a figure reference is broken") {
  RequireChromium();
  TempDir copy;
  CopyReport(copy);
  const std::string html = ReadText(copy / "index.html");
  const std::string broken = std::regex_replace(html, std::regex("src=\"figures/ablation.svg\""),
                                                "src=\"figures/ablation-missing.svg\"");
  REQUIRE(broken != html);
  WriteText(copy / "index.html", broken);
  const PageLoad page = LoadPage(copy / "index.html", "");
  REQUIRE(page.ran);
  CHECK(page.broken_images == "figures/ablation-missing.svg");
  CHECK(page.page_errors.find("ablation-missing.svg") != std::string::npos);
}

TEST_CASE("the browser check fails when an SVG is malformed") {
  RequireChromium();
  TempDir copy;
  CopyReport(copy);
  const std::string svg = ReadText(copy / "figures/formation_error.svg");
  WriteText(copy / "figures/formation_error.svg", svg.substr(0, svg.size() / 2));  // truncated
  const PageLoad page = LoadPage(copy / "index.html", "");
  REQUIRE(page.ran);
  CHECK(page.broken_images == "figures/formation_error.svg");
}

TEST_CASE("the browser check fails when the page logs a script error") {
  RequireChromium();
  TempDir copy;
  CopyReport(copy);
  std::string html = ReadText(copy / "index.html");
  html.insert(html.find("</body>"), "<script>console.error('planted'); notAFunction();</script>\n");
  WriteText(copy / "index.html", html);
  const PageLoad page = LoadPage(copy / "index.html", "");
  REQUIRE(page.ran);
  CHECK(page.broken_images.empty());
  CHECK(page.page_errors.find("console.error: planted") != std::string::npos);
  CHECK(page.page_errors.find("notAFunction") != std::string::npos);
  CHECK_FALSE(page.console.empty());
}

}  // namespace report_browser_test_file
}  // namespace auvform::report_test

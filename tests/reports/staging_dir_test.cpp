// The staged write of the report folder (reports/staging_dir.hpp): nothing half-written,
// a previous report replaced as a whole, clear errors.
#include "report_test_support.hpp"
#include "reports/staging_dir.hpp"

namespace auvform::report {
namespace staging_dir_test_file {

using report_test::ReadText;
using report_test::TempDir;
using report_test::WriteText;
namespace fs = std::filesystem;

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_CASE("a staged report appears only on Commit, under its final name") {
  TempDir root;
  const std::string dest = root / "report";
  {
    StagingDirectory staging(dest);
    CHECK(fs::path(staging.path()).parent_path() == fs::path(root.path()));
    CHECK(fs::path(staging.path()).filename().string().rfind(".report.tmp-", 0) == 0);
    WriteText(staging.path() + "/index.html", "new");
    CHECK_FALSE(fs::exists(dest));
    staging.Commit();
  }
  CHECK(ReadText(dest + "/index.html") == "new");
  CHECK(Entries(root.path()) == std::vector<std::string>{"report"});
}

TEST_CASE("an abandoned staging folder leaves nothing behind") {
  TempDir root;
  {
    StagingDirectory staging(root / "report");
    WriteText(staging.path() + "/half.html", "half");
    staging.MakeSubdirectory("figures/deep");
  }
  CHECK(Entries(root.path()).empty());
}

TEST_CASE("Commit replaces a previous report as a whole") {
  TempDir root;
  const std::string dest = root / "report";
  fs::create_directories(dest + "/figures");
  WriteText(dest + "/index.html", "old");
  WriteText(dest + "/figures/stale.svg", "stale");
  StagingDirectory staging(dest + "/");  // a trailing slash names the same folder
  WriteText(staging.path() + "/index.html", "new");
  staging.Commit();
  CHECK(ReadText(dest + "/index.html") == "new");
  CHECK_FALSE(fs::exists(dest + "/figures/stale.svg"));
  CHECK(Entries(root.path()) == std::vector<std::string>{"report"});
}

TEST_CASE("a previous report survives a failed run untouched") {
  TempDir root;
  const std::string dest = root / "report";
  fs::create_directories(dest);
  WriteText(dest + "/index.html", "old");
  { StagingDirectory staging(dest); WriteText(staging.path() + "/index.html", "new"); }  // no Commit
  CHECK(ReadText(dest + "/index.html") == "old");
  CHECK(Entries(root.path()) == std::vector<std::string>{"report"});
}

TEST_CASE("an unwritable destination is a one-line error naming the path") {
  TempDir root;
  WriteText(root / "file", "x");
  SECTION("the destination is a file") {
    try {
      StagingDirectory staging(root / "file");
      FAIL("no error");
    } catch (const ReportWriteError& e) {
      CHECK(std::string(e.what()).find(root / "file") != std::string::npos);
      CHECK(std::string(e.what()).find("not a directory") != std::string::npos);
    }
  }
  SECTION("a parent is a file") {
    try {
      StagingDirectory staging(root / "file/report");
      FAIL("no error");
    } catch (const ReportWriteError& e) {
      CHECK(std::string(e.what()).find(root / "file") != std::string::npos);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
  SECTION("the parent is read-only") {
    fs::create_directories(root / "ro");
    fs::permissions(root / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const report_test::WithoutFileOverride as_plain_owner;  // root too is refused
    try {
      StagingDirectory staging(root / "ro/report");
      FAIL("no error");
    } catch (const ReportWriteError& e) {
      CHECK(std::string(e.what()).find(root / "ro") != std::string::npos);
      CHECK(std::string(e.what()).find("Permission denied") != std::string::npos);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
    CHECK(Entries(root / "ro").empty());
  }
  CHECK(fs::is_regular_file(root / "file"));
}

}  // namespace staging_dir_test_file
}  // namespace auvform::report

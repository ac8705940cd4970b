// WriteFileAtomic / EnsureWritableDirectory (common/atomic_file.hpp).
#include "common/atomic_file.hpp"

#include "tests/common/cli_support.hpp"

namespace auvform {
namespace atomic_file_test_file {

TEST_CASE("atomic writes replace the file and leave no temporary", "[atomic_file]") {
  test::TempDir dir;
  WriteFileAtomic(dir / "a.txt", "first");
  WriteFileAtomic(dir / "a.txt", std::string(100000, 'x'));
  CHECK(test::ReadText(dir / "a.txt") == std::string(100000, 'x'));
  CHECK(test::ListDir(dir.path()) == std::vector<std::string>{"a.txt"});
}

TEST_CASE("failed writes throw naming the path and leave nothing", "[atomic_file]") {
  test::TempDir dir;
  try {
    WriteFileAtomic(dir / "missing/a.txt", "x");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(dir / "missing/a.txt") != std::string::npos);
  }
  CHECK(test::ListDir(dir.path()).empty());
}

TEST_CASE("output directories are created with parents or rejected clearly", "[atomic_file]") {
  test::TempDir dir;
  EnsureWritableDirectory(dir / "a/b/c");
  CHECK(std::filesystem::is_directory(dir / "a/b/c"));
  test::WriteText(dir / "file", "x");
  try {
    EnsureWritableDirectory(dir / "file/sub");
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("cannot create output directory '" + (dir / "file/sub") +
                                     "'") != std::string::npos);
  }
}

}  // namespace atomic_file_test_file
}  // namespace auvform

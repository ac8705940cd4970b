#pragma once
/// @file
/// The report is written into a temporary sibling of its destination and renamed onto it
/// when complete: a reader finds the previous report or the new one, never a
/// half-written folder, and a failure (unwritable target, full disk) leaves nothing behind.

#include <stdexcept>
#include <string>

namespace auvform {
namespace report {

/// A failure to write the report; what() is one line naming the path and the reason.
class ReportWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A temporary folder ".NAME.tmp-PID-XXXXXX" beside `destination`, removed with its
/// content unless Commit() succeeds.
class StagingDirectory {
 public:
  /// Creates the parent of `destination` if needed and the temporary folder inside it.
  /// Throws ReportWriteError if `destination` exists and is not a directory, or the
  /// parent cannot be created or written.
  explicit StagingDirectory(const std::string& destination);
  ~StagingDirectory();
  StagingDirectory(const StagingDirectory&) = delete;
  StagingDirectory& operator=(const StagingDirectory&) = delete;

  /// The temporary folder (absolute path) to write into.
  const std::string& path() const { return path_; }
  const std::string& destination() const { return destination_; }

  /// Creates path()/relative (and its parents) and returns its path.
  std::string MakeSubdirectory(const std::string& relative) const;

  /// Moves the folder onto the destination: an atomic exchange with an existing report
  /// (renameat2 RENAME_EXCHANGE, the old one is then deleted), a plain rename otherwise.
  /// Throws ReportWriteError on failure (the destination is left as it was).
  void Commit();

 private:
  std::string destination_;
  std::string path_;
  bool committed_{false};
};

}  // namespace report
}  // namespace auvform

#include "reports/staging_dir.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace auvform {
namespace report {
namespace {

namespace fs = std::filesystem;

ReportWriteError Failure(const std::string& what, const std::string& path, int err) {
  return ReportWriteError(what + " '" + path + "': " + std::strerror(err));
}

/// destination without trailing slashes, absolute (so the sibling is well defined).
fs::path Normalise(const std::string& destination) {
  if (destination.empty()) throw ReportWriteError("the report directory must not be empty");
  fs::path p = fs::absolute(fs::path(destination)).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  if (p == p.root_path()) throw ReportWriteError("cannot write a report onto '/'");
  return p;
}

void RemoveTree(const std::string& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
}

}  // namespace

StagingDirectory::StagingDirectory(const std::string& destination) {
  const fs::path dest = Normalise(destination);
  destination_ = dest.string();
  std::error_code ec;
  if (fs::exists(dest, ec) && !fs::is_directory(dest, ec)) {
    throw ReportWriteError("cannot write the report to '" + destination_ +
                           "': it exists and is not a directory");
  }
  const fs::path parent = dest.parent_path();
  fs::create_directories(parent, ec);
  if (ec) {
    throw ReportWriteError("cannot create the report's parent folder '" + parent.string() +
                           "': " + ec.message());
  }
  std::string pattern = (parent / ("." + dest.filename().string() + ".tmp-" +
                                   std::to_string(static_cast<long>(::getpid())) + "-XXXXXX"))
                            .string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw Failure("cannot write the report into", parent.string(), errno);
  }
  ::chmod(pattern.c_str(), 0755);
  path_ = pattern;
}

StagingDirectory::~StagingDirectory() {
  if (!committed_ && !path_.empty()) RemoveTree(path_);
}

std::string StagingDirectory::MakeSubdirectory(const std::string& relative) const {
  const fs::path p = fs::path(path_) / relative;
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw ReportWriteError("cannot create '" + p.string() + "': " + ec.message());
  return p.string();
}

void StagingDirectory::Commit() {
  std::error_code ec;
  const bool exists = fs::exists(destination_, ec);
  if (!exists) {
    if (std::rename(path_.c_str(), destination_.c_str()) != 0) {
      throw Failure("cannot move the finished report onto", destination_, errno);
    }
    committed_ = true;
    return;
  }
  if (!fs::is_directory(destination_, ec)) {
    throw ReportWriteError("cannot replace '" + destination_ + "': it is not a directory");
  }
  if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) == 0) {
    RemoveTree(path_);  // now holds the previous report
    committed_ = true;
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) {
    throw Failure("cannot replace the previous report at", destination_, errno);
  }
  // No atomic exchange on this file system: move the old report aside, then ours in.
  const std::string aside = path_ + ".previous";
  if (std::rename(destination_.c_str(), aside.c_str()) != 0) {
    throw Failure("cannot move the previous report aside at", destination_, errno);
  }
  if (std::rename(path_.c_str(), destination_.c_str()) != 0) {
    const int err = errno;
    std::rename(aside.c_str(), destination_.c_str());
    throw Failure("cannot move the finished report onto", destination_, err);
  }
  RemoveTree(aside);
  committed_ = true;
}

}  // namespace report
}  // namespace auvform

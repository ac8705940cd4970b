#pragma once
/// @file
/// Atomic file output: a file is written to a temporary sibling and renamed over its
/// destination, so readers see either the old file or the complete new one, never a
/// partial write. Every output file of the tool is written this way.

#include <string>

namespace auvform {

/// Writes `content` to `path` atomically: a temporary file in the same directory
/// (".<name>.tmp-<pid>-<n>"), flushed and fsync'ed, then rename(2)d onto `path`.
/// Throws std::runtime_error naming the path and the OS reason on failure; no temporary
/// file is left behind.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Creates `dir` and its parents if needed and checks that it is a writable directory.
/// Throws std::runtime_error with one line naming the path and the reason otherwise.
void EnsureWritableDirectory(const std::string& dir);

}  // namespace auvform

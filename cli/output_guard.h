#pragma once
/// @file
/// The rule every writing command follows (docs/reliability.md, "Inputs"):
/// an existing output file, or an existing non-empty output directory, is
/// never overwritten without --force. A refusal exits 73 (kExitCannotCreate)
/// before anything is written.

#include <string>

namespace ridgeline::cli {

/// "" if `path` may be written as a file, else the message to print: it
/// exists (and `force` is false), or it is a directory.
std::string ExistingFileProblem(const std::string& path, bool force);

/// "" if `path` may be used as an output directory, else the message: it
/// exists and is not a directory, or is a non-empty directory and `force`
/// is false.
std::string ExistingDirectoryProblem(const std::string& path, bool force);

/// Writes `content` to `path` atomically (campaigns/atomic_file.h) after
/// ExistingFileProblem. Returns 0, or prints "ridgeline: <problem>" and
/// returns kExitCannotCreate (refused, disk full, permission denied).
int WriteOutputFile(const std::string& path, const std::string& content, bool force);

}  // namespace ridgeline::cli

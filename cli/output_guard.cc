#include "cli/output_guard.h"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "campaigns/atomic_file.h"
#include "campaigns/directory_lock.h"
#include "cli/commands.h"

namespace ridgeline::cli {

std::string ExistingFileProblem(const std::string& path, bool force) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::is_directory(status)) return path + ": is a directory (expected a file name)";
  if (std::filesystem::exists(status) && !force) return path + ": exists (use --force to overwrite it)";
  return "";
}

std::string ExistingDirectoryProblem(const std::string& path, bool force) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) return "";
  if (!std::filesystem::is_directory(status)) return path + ": exists and is not a directory";
  if (!force && !campaigns::IsEmptyApartFromLock(path)) {
    return path + ": output directory is not empty (use --force to overwrite it)";
  }
  return "";
}

int WriteOutputFile(const std::string& path, const std::string& content, bool force) {
  const std::string problem = ExistingFileProblem(path, force);
  if (!problem.empty()) {
    std::cerr << "ridgeline: " << problem << "\n";
    return kExitCannotCreate;
  }
  try {
    campaigns::WriteFileAtomically(path, content);
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  return 0;
}

}  // namespace ridgeline::cli

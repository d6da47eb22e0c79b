#pragma once
// Helpers shared by the campaign engine tests: running the binary, temporary
// directories, comparing directory trees byte for byte.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_support/test_paths.h"

namespace ridgeline::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline CommandResult Run(const std::string& command_line) {
  CommandResult result;
  FILE* pipe = ::popen((command_line + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline CommandResult Ridgeline(const std::string& arguments) { return Run(RidgelineBinary() + " " + arguments); }

/// A fresh, empty-named path under the temporary directory, removed on destruction.
class TempPath {
 public:
  explicit TempPath(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("ridgeline_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~TempPath() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// Relative path -> content of every regular file under `root`.
inline std::map<std::string, std::string> TreeContents(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[std::filesystem::relative(entry.path(), root).string()] = ReadFile(entry.path());
  }
  return files;
}

/// "" if the trees are byte-identical, else the first difference.
inline std::string TreeDifference(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto files_a = TreeContents(a), files_b = TreeContents(b);
  for (const auto& [name, content] : files_a) {
    const auto found = files_b.find(name);
    if (found == files_b.end()) return name + " only in " + a.string();
    if (found->second != content) return name + " differs";
  }
  for (const auto& [name, content] : files_b) {
    if (!files_a.contains(name)) return name + " only in " + b.string();
  }
  if (files_a.empty()) return "no files in " + a.string();
  return "";
}

inline const std::string& SmallCampaign() {
  static const std::string path = SourcePath("tests/campaigns/data/small_campaign.json");
  return path;
}

/// Starts `ridgeline args...` as a child process with stdout and stderr to
/// /dev/null; returns its pid (the caller waits for or kills it).
inline pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t child = ::fork();
  if (child == 0) {
    if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen("/dev/null", "w", stderr) == nullptr)
      ::_exit(127);
    std::vector<char*> argv;
    const std::string binary = RidgelineBinary();
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return child;
}

}  // namespace ridgeline::test

#pragma once
/// @file
/// Minimal command-line parsing for the `ridgeline` tool.

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ridgeline::cli {

/// A usage error: the message goes to stderr with the command's usage line.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parsed arguments of one subcommand: positionals, `--name value` options
/// and `--flag` switches.
class CommandLine {
 public:
  /// Parses `arguments` (after the subcommand). `value_options` take a value,
  /// `switches` do not; anything else starting with "--" is a UsageError.
  CommandLine(const std::vector<std::string>& arguments, const std::set<std::string>& value_options,
              const std::set<std::string>& switches);

  const std::vector<std::string>& positionals() const { return positionals_; }
  bool Has(const std::string& name) const;
  std::optional<std::string> Value(const std::string& name) const;
  /// Integer value of option `name` in [low, high], or `fallback` if absent.
  /// @throws UsageError naming the option for a malformed or out-of-range value.
  long long Integer(const std::string& name, long long fallback, long long low, long long high) const;
  /// Finite number given to option `name`, or nullopt if absent.
  /// @throws UsageError naming the option for a malformed value.
  std::optional<double> Real(const std::string& name) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_;
};

}  // namespace ridgeline::cli

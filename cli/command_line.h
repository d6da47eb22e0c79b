#pragma once
/// @file
/// Command-line parsing for the `ridgeline` tool: each command declares its
/// options once (CommandSpec), which gives both the parser and its `--help`.

#include <map>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace ridgeline::cli {

/// A usage error: the message goes to stderr with the usage (exit 64).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One option of a command: `--name VALUE`, or a switch `--name` when
/// `value` is null. An option whose placeholder ends in "..." ("PATH=VALUE...")
/// may be given more than once (CommandLine::Values).
struct OptionSpec {
  const char* name;         ///< Without the leading "--".
  const char* value;        ///< Placeholder of the value ("N", "DIR"), or nullptr for a switch.
  const char* description;  ///< One line, with the unit of the value.
};

/// A command's options and what `ridgeline <name> --help` prints.
struct CommandSpec {
  const char* name;
  const char* synopsis;  ///< The arguments after "ridgeline <name> ".
  const char* summary;   ///< What the command does (may span lines).
  std::span<const OptionSpec> options;
  const char* example;  ///< A command line that works from the repository root.
};

/// `--help` or `-h` was given: ridgeline_main.cc prints `text` to stdout and
/// exits 0 (before anything is read or written).
struct HelpRequest {
  std::string text;
};

/// The help of `spec`: usage line, summary, one line per option, example.
std::string HelpText(const CommandSpec& spec);

/// Parsed arguments of one command: positionals, `--name value` or
/// `--name=value` options and `--flag` switches.
class CommandLine {
 public:
  /// Parses `arguments` (after the command name) against `spec`.
  /// @throws HelpRequest for `--help` / `-h`.
  /// @throws UsageError for an unknown option, a value option without a
  ///         value (or followed by another option), a value given to a
  ///         switch, or an option given twice.
  CommandLine(const std::vector<std::string>& arguments, const CommandSpec& spec);

  const std::vector<std::string>& positionals() const { return positionals_; }
  bool Has(const std::string& name) const;
  std::optional<std::string> Value(const std::string& name) const;
  /// Every value of a repeatable option `name`, in command-line order (empty if absent).
  std::vector<std::string> Values(const std::string& name) const;
  /// Integer value of option `name` in [low, high], or `fallback` if absent.
  /// @throws UsageError naming the option for a malformed or out-of-range value.
  long long Integer(const std::string& name, long long fallback, long long low, long long high) const;
  /// Finite number given to option `name`, or nullopt if absent.
  /// @throws UsageError naming the option for a malformed value.
  std::optional<double> Real(const std::string& name) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> repeated_;
  std::set<std::string> switches_;
};

}  // namespace ridgeline::cli

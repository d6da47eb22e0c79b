#include "cli/command_line.h"

#include "campaigns/shard_selection.h"
#include "cli/commands.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

namespace ridgeline::cli {

namespace {

const OptionSpec* FindOption(const CommandSpec& spec, const std::string& name) {
  for (const OptionSpec& option : spec.options) {
    if (name == option.name) return &option;
  }
  return nullptr;
}

}  // namespace

std::string HelpText(const CommandSpec& spec) {
  std::string text = std::string("usage: ridgeline ") + spec.name + " " + spec.synopsis + "\n\n" + spec.summary + "\n";
  std::size_t width = 0;
  std::vector<std::string> left;
  left.reserve(spec.options.size() + 1);
  for (const OptionSpec& option : spec.options) {
    left.push_back(std::string("--") + option.name + (option.value != nullptr ? std::string(" ") + option.value : ""));
    width = std::max(width, left.back().size());
  }
  left.emplace_back("--help");
  width = std::max(width, left.back().size());
  text += "\noptions:\n";
  for (std::size_t i = 0; i < left.size(); ++i) {
    const char* description = i < spec.options.size() ? spec.options[i].description : "print this help and exit";
    text += "  " + left[i] + std::string(width + 2 - left[i].size(), ' ') + description + "\n";
  }
  text += std::string("\nexample:\n  ") + spec.example + "\n";
  return text;
}

CommandLine::CommandLine(const std::vector<std::string>& arguments, const CommandSpec& spec) {
  for (const std::string& argument : arguments) {
    if (argument == "--help" || argument == "-h") throw HelpRequest{HelpText(spec)};
  }
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument.rfind("--", 0) != 0) {
      positionals_.push_back(argument);
      continue;
    }
    std::string name = argument.substr(2);
    std::optional<std::string> inline_value;
    if (const auto equals = name.find('='); equals != std::string::npos) {
      inline_value = name.substr(equals + 1);
      name.resize(equals);
    }
    const OptionSpec* option = FindOption(spec, name);
    if (option == nullptr)
      throw UsageError("unknown option --" + name + " (ridgeline " + spec.name + " --help lists them)");
    const std::string_view placeholder = option->value != nullptr ? option->value : "";
    const bool repeatable = placeholder.ends_with("...");
    if (!repeatable && (values_.contains(name) || switches_.contains(name))) {
      throw UsageError("option --" + name + " given twice");
    }
    if (option->value == nullptr) {
      if (inline_value)
        throw UsageError("option --" + name + " is a switch and takes no value (found \"" + argument + "\")");
      switches_.insert(name);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= arguments.size() || arguments[i + 1].rfind("--", 0) == 0) {
        throw UsageError("option --" + name + " needs a value (--" + name + " " + option->value + ")");
      }
      inline_value = arguments[++i];
    }
    if (inline_value->empty())
      throw UsageError("option --" + name + " needs a value (--" + name + " " + option->value + ")");
    values_[name] = *inline_value;
    if (repeatable) repeated_[name].push_back(*inline_value);
  }
}

std::vector<std::string> CommandLine::Values(const std::string& name) const {
  const auto found = repeated_.find(name);
  return found == repeated_.end() ? std::vector<std::string>{} : found->second;
}

bool CommandLine::Has(const std::string& name) const { return switches_.contains(name) || values_.contains(name); }

std::optional<std::string> CommandLine::Value(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) return std::nullopt;
  return found->second;
}

long long CommandLine::Integer(const std::string& name, long long fallback, long long low, long long high) const {
  const auto text = Value(name);
  if (!text) return fallback;
  long long value = 0;
  const auto result = std::from_chars(text->data(), text->data() + text->size(), value);
  if (result.ec != std::errc() || result.ptr != text->data() + text->size() || value < low || value > high) {
    throw UsageError("--" + name + " expects an integer in [" + std::to_string(low) + ", " + std::to_string(high) +
                     "], found \"" + *text + "\"");
  }
  return value;
}

std::optional<double> CommandLine::Real(const std::string& name) const {
  const auto text = Value(name);
  if (!text) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(text->data(), text->data() + text->size(), value);
  if (result.ec != std::errc() || result.ptr != text->data() + text->size() || !std::isfinite(value)) {
    throw UsageError("--" + name + " expects a number, found \"" + *text + "\"");
  }
  return value;
}

campaigns::ShardSpec ShardFromCommandLine(const CommandLine& line) {
  try {
    return campaigns::SelectShard(line.Value("shard"), static_cast<int>(line.Integer("shard-count", 0, 1, 1'000'000)),
                                  campaigns::ProcessEnvironment);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
}

std::string RequireOneSpec(const std::vector<std::string>& positionals, const char* command) {
  if (positionals.size() != 1) throw UsageError(std::string(command) + " takes exactly one SPEC file");
  return positionals[0];
}

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  for (const char c : text) {
    if (c == ',') {
      if (!current.empty()) parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) parts.push_back(current);
  return parts;
}

}  // namespace ridgeline::cli

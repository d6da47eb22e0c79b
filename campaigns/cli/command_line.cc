#include "campaigns/cli/command_line.h"

#include "campaigns/cli/commands.h"

#include <charconv>
#include <cmath>

namespace ridgeline::cli {

CommandLine::CommandLine(const std::vector<std::string>& arguments,
                         const std::set<std::string>& value_options,
                         const std::set<std::string>& switches) {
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
    if (switches.contains(name) && !inline_value) {
      switches_.insert(name);
    } else if (value_options.contains(name)) {
      if (inline_value) {
        values_[name] = *inline_value;
      } else if (i + 1 < arguments.size()) {
        values_[name] = arguments[++i];
      } else {
        throw UsageError("option --" + name + " needs a value");
      }
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

bool CommandLine::Has(const std::string& name) const {
  return switches_.contains(name) || values_.contains(name);
}

std::optional<std::string> CommandLine::Value(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) return std::nullopt;
  return found->second;
}

long long CommandLine::Integer(const std::string& name, long long fallback, long long low,
                               long long high) const {
  const auto text = Value(name);
  if (!text) return fallback;
  long long value = 0;
  const auto result = std::from_chars(text->data(), text->data() + text->size(), value);
  if (result.ec != std::errc() || result.ptr != text->data() + text->size() || value < low || value > high) {
    throw UsageError("--" + name + " expects an integer in [" + std::to_string(low) + ", " +
                     std::to_string(high) + "], found \"" + *text + "\"");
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

#include "core/field_error.h"

#include <charconv>
#include <cmath>

namespace ridgeline {

void AppendNested(const std::string& prefix, const FieldErrors& nested, FieldErrors* errors) {
  for (const FieldError& error : nested) {
    errors->push_back({prefix + "/" + error.path, error.message});
  }
}

std::string FormatValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

void RequirePositive(const std::string& path, double value, FieldErrors* errors) {
  if (!(std::isfinite(value) && value > 0.0)) {
    errors->push_back({path, "expected a finite number > 0, found " + FormatValue(value)});
  }
}

void RequireNonNegative(const std::string& path, double value, FieldErrors* errors) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    errors->push_back({path, "expected a finite number >= 0, found " + FormatValue(value)});
  }
}

void RequireInRange(const std::string& path, double value, double low, double high, FieldErrors* errors) {
  if (!(std::isfinite(value) && value >= low && value <= high)) {
    errors->push_back({path, "expected a number in [" + FormatValue(low) + ", " + FormatValue(high) + "], found " +
                                 FormatValue(value)});
  }
}

void RequireFinite(const std::string& path, double value, FieldErrors* errors) {
  if (!std::isfinite(value)) {
    errors->push_back({path, "expected a finite number, found " + FormatValue(value)});
  }
}

namespace {

/// Counts and sizes as whole numbers ("72000000", not "7.2e+07") below 1e15.
std::string FormatAmount(double value) {
  if (!std::isfinite(value) || std::abs(value) < 1000.0 || std::abs(value) >= 1e15) return FormatValue(value);
  return std::to_string(std::llround(value));
}

}  // namespace

void RequireWithinLimit(const std::string& path, const std::string& what, double amount, double limit,
                        const char* limit_name, FieldErrors* errors) {
  if (!(amount <= limit)) {
    errors->push_back({path, what + " " + FormatAmount(amount) + "; the limit is " + FormatAmount(limit) +
                                 " (limits::" + limit_name + ", docs/campaign-spec.md#limits)"});
  }
}

}  // namespace ridgeline

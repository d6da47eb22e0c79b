#pragma once
/// @file
/// Validation errors shared by every configuration struct in Ridgeline.

#include <string>
#include <vector>

#include "core/spec_limits.h"  // the limits every Validate() enforces

namespace ridgeline {

/// One rejected configuration value.
struct FieldError {
  /// JSON-pointer-style path relative to the struct that produced it, e.g.
  /// "mass_kg" or "boxes/0/size_m". The spec reader prefixes the path of the
  /// struct inside the spec file.
  std::string path;
  /// What was expected and what was found, e.g. "expected > 0, found -1".
  std::string message;
};

using FieldErrors = std::vector<FieldError>;

/// Appends `nested`'s errors to `errors` with `prefix/` in front of each path.
void AppendNested(const std::string& prefix, const FieldErrors& nested, FieldErrors* errors);

/// Adds an error unless `value` is finite and > 0.
void RequirePositive(const std::string& path, double value, FieldErrors* errors);
/// Adds an error unless `value` is finite and >= 0.
void RequireNonNegative(const std::string& path, double value, FieldErrors* errors);
/// Adds an error unless `value` is finite and in [low, high].
void RequireInRange(const std::string& path, double value, double low, double high, FieldErrors* errors);
/// Adds an error unless `value` is finite.
void RequireFinite(const std::string& path, double value, FieldErrors* errors);

/// Adds a limit error unless `amount` <= `limit`: "<what> <amount>; the limit
/// is <limit> (limits::<limit_name>)". `what` says how the value at `path`
/// gives `amount`, e.g. "0.001 gives voxel columns:" (core/spec_limits.h).
void RequireWithinLimit(const std::string& path, const std::string& what, double amount, double limit,
                        const char* limit_name, FieldErrors* errors);
/// Formats a double the way error messages quote values (shortest round-trip).
std::string FormatValue(double value);

}  // namespace ridgeline

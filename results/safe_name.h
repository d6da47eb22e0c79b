#pragma once
/// @file
/// Names that become one component of an output path (campaign and variant
/// names: DIR/flights/<variant>/...), checked wherever they are read: from a
/// spec (campaigns/campaign_spec.h) and from a manifest on disk (RecordStore,
/// the FlightTable loader), so no name can reach outside the campaign
/// directory.

#include <string>

namespace ridgeline::results {

/// Longest accepted name [characters].
inline constexpr std::size_t kMaxNameLength = 64;

/// Why `name` cannot be a path component ("" when it can): empty, longer
/// than kMaxNameLength, "." or "..", an absolute path, a path separator, a
/// NUL or control byte, or any character outside [A-Za-z0-9_.-].
std::string UnsafeNameProblem(const std::string& name);

}  // namespace ridgeline::results

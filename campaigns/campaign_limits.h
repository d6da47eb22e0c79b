#pragma once
/// @file
/// The stated limits of a campaign spec beyond its scenario (flights,
/// variants, dispersion data), listed with core/spec_limits.h's in
/// docs/campaign-spec.md ("Limits"). A spec beyond a limit is refused (exit
/// 65) with the JSON path, the value and the limit; nothing is allocated first.

namespace ridgeline::limits {

/// Flights per variant of a campaign ("flights", --flights) [-].
inline constexpr int kMaxFlights = 10'000'000;
/// Variants of a campaign ("variants") [-].
inline constexpr int kMaxVariants = 256;
/// Size of a dispersion CSV file ("kind": "csv") [bytes].
inline constexpr long long kMaxDispersionCsvBytes = 64LL << 20;
/// Rows of a dispersion CSV column, or values of a "choice" [-].
inline constexpr long long kMaxDispersionValues = 1'000'000;

}  // namespace ridgeline::limits

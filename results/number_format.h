#pragma once
/// @file
/// Numbers in human-readable output (fly, run, gate, compare): rounded to
/// what a measurement supports. JSON output keeps full precision.

#include <string>

namespace ridgeline::results {

/// `value` to `significant` significant digits (printf %g: trailing zeros
/// dropped, exponent only below 1e-4), without an exponent at or above
/// 10^significant (rounded to an integer there); "-" for NaN (no value),
/// "+inf" / "-inf" for infinities, "0" for either zero.
/// E.g. 0.6219999999999999 -> "0.622", 1.9 -> "1.9", 123456.7 -> "123457".
std::string FormatNumber(double value, int significant = 4);

/// `value` with `decimals` digits after the point (3 for seconds and metres:
/// the 1 ms step and millimetres), "-" for NaN, "+inf" / "-inf" for
/// infinities, never a negative zero. E.g. 0.6219999999999999 -> "0.622",
/// 10.2820001 -> "10.282".
std::string FormatDecimals(double value, int decimals = 3);

}  // namespace ridgeline::results

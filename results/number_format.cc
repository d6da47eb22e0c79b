#include "results/number_format.h"

#include <cmath>
#include <cstdio>

namespace ridgeline::results {

std::string FormatNumber(double value, int significant) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0.0 ? "+inf" : "-inf";
  if (value == 0.0) return "0";
  char buffer[400];
  if (std::abs(value) >= std::pow(10.0, significant)) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.*g", significant, value);
  }
  return buffer;
}

std::string FormatDecimals(double value, int decimals) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0.0 ? "+inf" : "-inf";
  char buffer[400];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text = buffer;
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

}  // namespace ridgeline::results

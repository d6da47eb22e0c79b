#include "results/safe_name.h"

#include <cstdio>

namespace ridgeline::results {

std::string UnsafeNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxNameLength) {
    return "has " + std::to_string(name.size()) + " characters (at most " + std::to_string(kMaxNameLength) + ")";
  }
  if (name.find('\0') != std::string::npos) return "contains a NUL byte";
  if (name == "." || name == "..") return "is \"" + name + "\", a relative path component";
  if (name.front() == '/' || name.front() == '\\') return "is an absolute path (a name is one path component)";
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos) {
    return "contains a path separator (a name is one path component)";
  }
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) {
      char shown[16];
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
        std::snprintf(shown, sizeof(shown), "byte 0x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      } else {
        std::snprintf(shown, sizeof(shown), "\"%c\"", c);
      }
      return std::string("contains ") + shown + " (allowed: A-Z a-z 0-9 _ . -)";
    }
  }
  return "";
}

}  // namespace ridgeline::results

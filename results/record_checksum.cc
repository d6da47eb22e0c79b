#include "results/record_checksum.h"

#include <cstdio>

#include "core/random_stream.h"

namespace ridgeline::results {

std::string ContentHash(const std::string& text) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "fnv1a64:%016llx", static_cast<unsigned long long>(HashName(text)));
  return buffer;
}

nlohmann::json Seal(nlohmann::json document, const char* key) {
  document.erase(key);
  document[key] = ContentHash(document.dump());
  return document;
}

std::string ChecksumProblem(const nlohmann::json& document, const char* key) {
  if (!document.is_object()) return "not a JSON object";
  const auto stored = document.find(key);
  if (stored == document.end() || !stored->is_string()) {
    return std::string("no \"") + key + "\" (not written by `ridgeline run`, or by a version before checksums)";
  }
  nlohmann::json body = document;
  body.erase(key);
  const std::string computed = ContentHash(body.dump());
  if (stored->get<std::string>() != computed) {
    return "checksum mismatch (stored " + stored->get<std::string>() + ", computed " + computed +
           "): the file was changed or corrupted after it was written";
  }
  return "";
}

}  // namespace ridgeline::results

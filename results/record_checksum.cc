#include "results/record_checksum.h"

#include "core/content_hash.h"

namespace ridgeline::results {

std::string ContentHash(const std::string& text) { return FormatContentHash(Fnv1a64Hash(text)); }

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

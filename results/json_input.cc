#include "results/json_input.h"

#include <iterator>

namespace ridgeline::results {
namespace {

/// Refuses an array or object opened at depth limits::kMaxJsonDepth (the
/// outermost value is at depth 0).
bool RefuseDeepNesting(int depth, nlohmann::json::parse_event_t event, const nlohmann::json& /*parsed*/) {
  if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
      depth >= limits::kMaxJsonDepth) {
    throw JsonInputError("arrays and objects nested deeper than " + std::to_string(limits::kMaxJsonDepth) +
                         " levels; the limit is " + std::to_string(limits::kMaxJsonDepth) +
                         " (limits::kMaxJsonDepth, docs/campaign-spec.md#limits)");
  }
  return true;
}

/// Index <= `index` that does not split a UTF-8 multi-byte character.
std::size_t CharacterStart(std::string_view text, std::size_t index) {
  while (index > 0 && index < text.size() && (static_cast<unsigned char>(text[index]) & 0xC0U) == 0x80U) --index;
  return index;
}

}  // namespace

nlohmann::json ParseJson(std::string_view text) {
  try {
    return nlohmann::json::parse(text, RefuseDeepNesting, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::exception& error) {  // parse_error, and out_of_range for a number overflow
    throw JsonInputError(ShortenForMessage(error.what(), 2 * static_cast<std::size_t>(limits::kMaxEchoBytes)));
  }
}

nlohmann::json ParseJson(std::istream& in) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseJson(std::string_view(text));
}

std::string ShortenForMessage(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  const std::size_t head = CharacterStart(text, max_bytes * 2 / 3);
  const std::size_t tail = CharacterStart(text, text.size() - max_bytes / 3);
  return std::string(text.substr(0, head)) + " ... [" + std::to_string(text.size()) + " bytes] ... " +
         std::string(text.substr(tail));
}

std::string EchoJson(const nlohmann::json& value, std::size_t max_bytes) {
  return ShortenForMessage(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), max_bytes);
}

}  // namespace ridgeline::results

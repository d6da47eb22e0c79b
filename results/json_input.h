#pragma once
/// @file
/// Reading JSON from files Ridgeline did not necessarily write: one parser
/// for every reader (spec, gates file, record, manifest), bounded in nesting
/// depth before any tree is built, and bounded quoting of input in messages.

#include <cstddef>
#include <istream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ridgeline::limits {

/// Nested arrays and objects of any JSON file Ridgeline reads (spec, gates
/// file, record, manifest) [levels]; listed with core/spec_limits.h's in
/// docs/campaign-spec.md#limits.
inline constexpr int kMaxJsonDepth = 64;
/// Bytes of an input value or line quoted in an error message [bytes].
inline constexpr int kMaxEchoBytes = 160;

}  // namespace ridgeline::limits

namespace ridgeline::results {

/// A JSON text refused: invalid (nlohmann's message, shortened by
/// ShortenForMessage), a number that overflows a double, or nesting deeper
/// than limits::kMaxJsonDepth. The message does not name the file; the
/// caller prefixes it.
class JsonInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses `text` (comments not allowed). Nesting deeper than
/// limits::kMaxJsonDepth arrays/objects is refused when the parser reaches
/// it, so no deeper tree is ever built, printed or destroyed.
/// @throws JsonInputError
nlohmann::json ParseJson(std::string_view text);
/// ParseJson of everything `in` holds. @throws JsonInputError
nlohmann::json ParseJson(std::istream& in);

/// `text` if it has at most `max_bytes` bytes, else its head and tail
/// (cut at UTF-8 character boundaries) around "... [N bytes] ...".
std::string ShortenForMessage(std::string_view text, std::size_t max_bytes = limits::kMaxEchoBytes);

/// Compact JSON of `value` for an error message, shortened by ShortenForMessage.
std::string EchoJson(const nlohmann::json& value, std::size_t max_bytes = limits::kMaxEchoBytes);

}  // namespace ridgeline::results

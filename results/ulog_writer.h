#pragma once
/// @file
/// A generic PX4 ULog (version 1) writer, from the published format:
/// https://docs.px4.io/main/en/dev_log/ulog_file_format.html
///
/// File layout: the 16-byte header (magic "ULog" 0x01 0x12 0x35, version 1,
/// uint64 start timestamp [us]); the definitions section (the 'B' flag bits
/// message first, then 'I' information and 'F' format messages); the data
/// section ('A' subscriptions and 'D' data messages). Every message starts
/// with uint16 msg_size (bytes after this 3-byte header) and uint8 msg_type.
/// All values little endian, fields packed without padding.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace ridgeline::results {

/// A ULog field's base type (the C type names of the format string).
enum class UlogType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat, kDouble, kBool, kChar };

/// One field of a format: `type name` or `type[array_length] name`.
struct UlogField {
  UlogType type = UlogType::kFloat;
  std::string name;
  int array_length = 0;  ///< 0: a scalar; else the fixed array length [-].
};

/// Size of one element of `type` [bytes].
int UlogTypeSize(UlogType type);
/// The format's C type name: "uint64_t", "float", "bool", ...
const char* UlogTypeName(UlogType type);

/// Writes one ULog stream. Definitions (AddInfo, AddFormat) come before the
/// first Subscribe; a subscribed format's data messages then follow in any
/// order. Every format starts with `uint64_t timestamp` [us], as PX4 requires.
class UlogWriter {
 public:
  /// Writes the header (start timestamp [us]) and the flag bits message
  /// (no flags, no appended data) to `out`, which must outlive the writer.
  UlogWriter(std::ostream& out, std::uint64_t start_timestamp_us);

  /// An 'I' message with key "char[N] key" and `value` (no terminating NUL).
  /// @throws std::logic_error after the first Subscribe, or for a key or value
  ///         a ULog message cannot hold.
  void AddInfo(const std::string& key, const std::string& value);
  /// An 'F' message "name:type field;...;". Returns the message's payload
  /// size [bytes].
  /// @throws std::logic_error after the first Subscribe, for a repeated name,
  ///         or when the first field is not uint64_t timestamp.
  int AddFormat(const std::string& name, const std::vector<UlogField>& fields);
  /// An 'A' message subscribing `multi_id` of format `name`; returns its msg_id.
  /// @throws std::logic_error for an unknown format.
  std::uint16_t Subscribe(const std::string& name, std::uint8_t multi_id = 0);
  /// A 'D' message of subscription `msg_id` with the packed field values.
  /// @throws std::logic_error when `payload` does not have the format's size.
  void WriteData(std::uint16_t msg_id, const std::string& payload);

 private:
  void WriteMessage(char type, const std::string& body);

  struct Format {
    std::string name;
    int size = 0;
  };
  std::ostream& out_;
  std::vector<Format> formats_;
  std::vector<int> subscription_sizes_;  ///< Payload size per msg_id [bytes].
  bool data_section_ = false;
};

/// Packs field values little endian, in field order, for UlogWriter::WriteData.
class UlogPayload {
 public:
  UlogPayload& Uint64(std::uint64_t value);
  UlogPayload& Int8(std::int8_t value);
  UlogPayload& Uint8(std::uint8_t value);
  UlogPayload& Uint32(std::uint32_t value);
  UlogPayload& Float(float value);
  UlogPayload& Double(double value);
  UlogPayload& Bool(bool value);
  const std::string& bytes() const { return bytes_; }
  void Clear() { bytes_.clear(); }

 private:
  void Little(std::uint64_t value, int size);
  std::string bytes_;
};

}  // namespace ridgeline::results

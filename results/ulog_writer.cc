#include "results/ulog_writer.h"

#include <bit>
#include <limits>
#include <stdexcept>

namespace ridgeline::results {
namespace {

constexpr char kMagic[] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kMaxMessageBody = std::numeric_limits<std::uint16_t>::max();

void AppendLittle(std::string& bytes, std::uint64_t value, int size) {
  for (int i = 0; i < size; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xFFU));
}

}  // namespace

int UlogTypeSize(UlogType type) {
  switch (type) {
    case UlogType::kInt8:
    case UlogType::kUint8:
    case UlogType::kBool:
    case UlogType::kChar:
      return 1;
    case UlogType::kInt16:
    case UlogType::kUint16:
      return 2;
    case UlogType::kInt32:
    case UlogType::kUint32:
    case UlogType::kFloat:
      return 4;
    case UlogType::kInt64:
    case UlogType::kUint64:
    case UlogType::kDouble:
      return 8;
  }
  return 0;
}

const char* UlogTypeName(UlogType type) {
  switch (type) {
    case UlogType::kInt8:
      return "int8_t";
    case UlogType::kUint8:
      return "uint8_t";
    case UlogType::kInt16:
      return "int16_t";
    case UlogType::kUint16:
      return "uint16_t";
    case UlogType::kInt32:
      return "int32_t";
    case UlogType::kUint32:
      return "uint32_t";
    case UlogType::kInt64:
      return "int64_t";
    case UlogType::kUint64:
      return "uint64_t";
    case UlogType::kFloat:
      return "float";
    case UlogType::kDouble:
      return "double";
    case UlogType::kBool:
      return "bool";
    case UlogType::kChar:
      return "char";
  }
  return "";
}

UlogWriter::UlogWriter(std::ostream& out, std::uint64_t start_timestamp_us) : out_(out) {
  std::string header(kMagic, sizeof(kMagic));
  header.push_back(static_cast<char>(kVersion));
  AppendLittle(header, start_timestamp_us, 8);
  out_.write(header.data(), static_cast<std::streamsize>(header.size()));
  // compat_flags[8], incompat_flags[8], appended_offsets[3]: all zero.
  WriteMessage('B', std::string(8 + 8 + 3 * 8, '\0'));
}

void UlogWriter::AddInfo(const std::string& key, const std::string& value) {
  if (data_section_) throw std::logic_error("ULog info " + key + " after the first subscription");
  const std::string typed_key = "char[" + std::to_string(value.size()) + "] " + key;
  if (typed_key.size() > std::numeric_limits<std::uint8_t>::max() ||
      1 + typed_key.size() + value.size() > kMaxMessageBody) {
    throw std::logic_error("ULog info " + key + ": key or value too long");
  }
  std::string body(1, static_cast<char>(typed_key.size()));
  body += typed_key;
  body += value;
  WriteMessage('I', body);
}

int UlogWriter::AddFormat(const std::string& name, const std::vector<UlogField>& fields) {
  if (data_section_) throw std::logic_error("ULog format " + name + " after the first subscription");
  for (const Format& format : formats_) {
    if (format.name == name) throw std::logic_error("ULog format " + name + " defined twice");
  }
  if (fields.empty() || fields.front().type != UlogType::kUint64 || fields.front().name != "timestamp" ||
      fields.front().array_length != 0) {
    throw std::logic_error("ULog format " + name + ": the first field must be uint64_t timestamp");
  }
  std::string text = name + ":";
  int size = 0;
  for (const UlogField& field : fields) {
    text += UlogTypeName(field.type);
    if (field.array_length > 0) text += "[" + std::to_string(field.array_length) + "]";
    text += " " + field.name + ";";
    size += UlogTypeSize(field.type) * (field.array_length > 0 ? field.array_length : 1);
  }
  if (text.size() > kMaxMessageBody) throw std::logic_error("ULog format " + name + " too long");
  WriteMessage('F', text);
  formats_.push_back({name, size});
  return size;
}

std::uint16_t UlogWriter::Subscribe(const std::string& name, std::uint8_t multi_id) {
  for (const Format& format : formats_) {
    if (format.name != name) continue;
    data_section_ = true;
    const auto msg_id = static_cast<std::uint16_t>(subscription_sizes_.size());
    std::string body(1, static_cast<char>(multi_id));
    AppendLittle(body, msg_id, 2);
    body += name;
    WriteMessage('A', body);
    subscription_sizes_.push_back(format.size);
    return msg_id;
  }
  throw std::logic_error("ULog subscription to unknown format " + name);
}

void UlogWriter::WriteData(std::uint16_t msg_id, const std::string& payload) {
  if (msg_id >= subscription_sizes_.size() || static_cast<int>(payload.size()) != subscription_sizes_[msg_id]) {
    throw std::logic_error("ULog data of msg_id " + std::to_string(msg_id) + ": wrong subscription or size");
  }
  std::string body;
  body.reserve(2 + payload.size());
  AppendLittle(body, msg_id, 2);
  body += payload;
  WriteMessage('D', body);
}

void UlogWriter::WriteMessage(char type, const std::string& body) {
  std::string header;
  AppendLittle(header, body.size(), 2);
  header.push_back(type);
  out_.write(header.data(), static_cast<std::streamsize>(header.size()));
  out_.write(body.data(), static_cast<std::streamsize>(body.size()));
}

void UlogPayload::Little(std::uint64_t value, int size) { AppendLittle(bytes_, value, size); }

UlogPayload& UlogPayload::Uint64(std::uint64_t value) {
  Little(value, 8);
  return *this;
}

UlogPayload& UlogPayload::Int8(std::int8_t value) {
  Little(static_cast<std::uint8_t>(value), 1);
  return *this;
}

UlogPayload& UlogPayload::Uint8(std::uint8_t value) {
  Little(value, 1);
  return *this;
}

UlogPayload& UlogPayload::Uint32(std::uint32_t value) {
  Little(value, 4);
  return *this;
}

UlogPayload& UlogPayload::Float(float value) {
  Little(std::bit_cast<std::uint32_t>(value), 4);
  return *this;
}

UlogPayload& UlogPayload::Double(double value) {
  Little(std::bit_cast<std::uint64_t>(value), 8);
  return *this;
}

UlogPayload& UlogPayload::Bool(bool value) {
  Little(value ? 1U : 0U, 1);
  return *this;
}

}  // namespace ridgeline::results

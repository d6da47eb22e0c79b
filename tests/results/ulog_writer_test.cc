#include "results/ulog_writer.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace ridgeline::results {
namespace {

std::string Bytes(std::initializer_list<int> values) {
  std::string bytes;
  for (int value : values) bytes.push_back(static_cast<char>(value));
  return bytes;
}

// Expected bytes written out by hand from the ULog format specification.
TEST(UlogWriter, HeaderAndFlagBitsAreTheSpecifiedBytes) {
  std::ostringstream out;
  // cppcheck-suppress unreadVariable ; the constructor writes the header and flag bits
  const UlogWriter writer(out, 0x0102030405060708ULL);
  std::string expected = Bytes({0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35, 0x01,  // magic, version 1
                                0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // timestamp LE
                                40, 0x00, 'B'});                                 // 40-byte 'B'
  expected += std::string(40, '\0');
  EXPECT_EQ(out.str(), expected);
}

TEST(UlogWriter, InfoFormatSubscriptionAndDataAreTheSpecifiedBytes) {
  std::ostringstream out;
  UlogWriter writer(out, 0);
  const std::size_t definitions_start = out.str().size();
  writer.AddInfo("sys_name", "RL");
  EXPECT_EQ(writer.AddFormat("t", {{UlogType::kUint64, "timestamp"}, {UlogType::kFloat, "x"}}), 12);
  const std::uint16_t id = writer.Subscribe("t");
  EXPECT_EQ(id, 0);
  writer.WriteData(id, UlogPayload().Uint64(1000).Float(1.0F).bytes());

  std::string expected = Bytes({19, 0x00, 'I', 16}) + "char[2] sys_name" + "RL";
  expected += Bytes({29, 0x00, 'F'}) + "t:uint64_t timestamp;float x;";
  expected += Bytes({4, 0x00, 'A', 0x00, 0x00, 0x00, 't'});
  expected += Bytes({14, 0x00, 'D', 0x00, 0x00,                       // msg_id 0
                     0xE8, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 1000 us
                     0x00, 0x00, 0x80, 0x3F});                        // 1.0f
  EXPECT_EQ(out.str().substr(definitions_start), expected);
}

TEST(UlogWriter, PayloadPacksLittleEndianWithoutPadding) {
  UlogPayload payload;
  payload.Uint8(0xAB).Int8(-1).Uint32(0x01020304).Bool(true).Double(-2.0);
  EXPECT_EQ(payload.bytes(), Bytes({0xAB, 0xFF, 0x04, 0x03, 0x02, 0x01, 0x01,           // uint8, int8, uint32, bool
                                    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0}));  // -2.0 double
}

TEST(UlogWriter, ArrayFieldsSizeTheFormat) {
  std::ostringstream out;
  UlogWriter writer(out, 0);
  EXPECT_EQ(writer.AddFormat("q", {{UlogType::kUint64, "timestamp"}, {UlogType::kFloat, "q", 4}}), 24);
  EXPECT_NE(out.str().find("q:uint64_t timestamp;float[4] q;"), std::string::npos);
}

TEST(UlogWriter, RefusesWhatTheFormatForbids) {
  std::ostringstream out;
  UlogWriter writer(out, 0);
  EXPECT_THROW(writer.AddFormat("bad", {{UlogType::kFloat, "x"}}), std::logic_error);
  writer.AddFormat("t", {{UlogType::kUint64, "timestamp"}});
  EXPECT_THROW(writer.AddFormat("t", {{UlogType::kUint64, "timestamp"}}), std::logic_error);
  EXPECT_THROW(writer.Subscribe("unknown"), std::logic_error);
  const std::uint16_t id = writer.Subscribe("t");
  EXPECT_THROW(writer.WriteData(id, UlogPayload().Uint8(1).bytes()), std::logic_error);
  EXPECT_THROW(writer.AddInfo("late", "x"), std::logic_error);
}

}  // namespace
}  // namespace ridgeline::results

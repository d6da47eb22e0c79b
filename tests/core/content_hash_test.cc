// FNV-1a 64 against the published test vectors of its authors (Fowler, Noll
// and Vo, "FNV hash" reference page: "" -> cbf29ce484222325, "a" ->
// af63dc4c8601ec8c, "foobar" -> 85944171f73967e8), fed at once and in pieces,
// and its one text form. Catches a wrong offset basis or prime, FNV-1 (multiply
// before xor) in place of FNV-1a, a hasher that restarts per call, and a
// formatter that drops leading zeros or the prefix.
#include "core/content_hash.h"

#include <gtest/gtest.h>

namespace ridgeline {
namespace {

TEST(ContentHashTest, GivenPublishedTestVectorsThenFnv1a64MatchesThem) {
  EXPECT_EQ(Fnv1a64Hash(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(Fnv1a64Hash("a"), 0xAF63DC4C8601EC8CULL);
  EXPECT_EQ(Fnv1a64Hash("foobar"), 0x85944171F73967E8ULL);
}

TEST(ContentHashTest, GivenTheBytesFedInPiecesThenTheHashEqualsTheOneShotHash) {
  Fnv1a64 hasher;
  EXPECT_EQ(hasher.value(), 0xCBF29CE484222325ULL);
  hasher.Text("foo");
  hasher.Text("");
  hasher.Bytes("bar", 3);
  EXPECT_EQ(hasher.value(), 0x85944171F73967E8ULL);
  Fnv1a64 of_double;
  const double value = 0.5;
  of_double.Double(value);
  Fnv1a64 of_bytes;
  of_bytes.Bytes(&value, sizeof value);
  EXPECT_EQ(of_double.value(), of_bytes.value());
}

TEST(ContentHashTest, GivenAHashThenItsTextIsThePrefixAndSixteenLowercaseHexDigits) {
  EXPECT_EQ(FormatContentHash(0xCBF29CE484222325ULL), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(FormatContentHash(1), "fnv1a64:0000000000000001");
  EXPECT_EQ(FormatContentHash(0xFFFFFFFFFFFFFFFFULL), "fnv1a64:ffffffffffffffff");
}

}  // namespace
}  // namespace ridgeline

// AdviseHugePages: only whole huge pages inside a buffer are advised, and a
// buffer advised before its first touch faults in with a small fraction of
// the page faults of 4 KiB pages (getrusage's minor faults).
#include "core/huge_pages.h"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ridgeline {
namespace {

constexpr std::size_t kSmallPageBytes = 4096;

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// An anonymous mapping of `bytes`, unmapped on destruction.
class Mapping {
 public:
  explicit Mapping(std::size_t bytes)
      : bytes_(bytes), data_(::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0)) {}
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping() {
    if (data_ != MAP_FAILED) ::munmap(data_, bytes_);
  }
  bool ok() const { return data_ != MAP_FAILED; }
  char* data() const { return static_cast<char*>(data_); }

 private:
  std::size_t bytes_;
  void* data_;
};

TEST(HugePagesTest, GivenARangeThenOnlyTheWholeHugePagesInsideItAreAdvised) {
  const std::size_t page = HugePageBytes();
  if (page == 0) GTEST_SKIP() << "the kernel has no transparent huge pages";
  const Mapping mapping(8 * page);
  ASSERT_TRUE(mapping.ok());
  const auto base = reinterpret_cast<std::uintptr_t>(mapping.data());
  char* aligned = mapping.data() + ((page - base % page) % page);
  // Inside the mapping's first 7 pages from the first huge-page boundary.
  EXPECT_EQ(AdviseHugePages(aligned, 3 * page), 3 * page);
  EXPECT_EQ(AdviseHugePages(aligned + 1, 3 * page), 2 * page);
  EXPECT_EQ(AdviseHugePages(aligned + 1, 3 * page - 1), 2 * page);
  EXPECT_EQ(AdviseHugePages(aligned + 1, 3 * page - 2), page);
  EXPECT_EQ(AdviseHugePages(aligned + 1, page), 0U);
  EXPECT_EQ(AdviseHugePages(aligned, page - 1), 0U);
  EXPECT_EQ(AdviseHugePages(nullptr, 3 * page), 0U);
}

TEST(HugePagesTest, GivenABufferAdvisedBeforeItsFirstTouchThenItFaultsInWithFewFaults) {
  const std::size_t page = HugePageBytes();
  if (page == 0) GTEST_SKIP() << "the kernel has no transparent huge pages";
  const std::size_t bytes = 32 * page;
  const long small_pages = static_cast<long>(bytes / kSmallPageBytes);
  const auto touch = [](char* data, std::size_t length) {
    for (std::size_t offset = 0; offset < length; offset += kSmallPageBytes)
      static_cast<volatile char*>(data)[offset] = 1;
  };
  {
    const Mapping plain(bytes);
    ASSERT_TRUE(plain.ok());
    ::madvise(plain.data(), bytes, MADV_NOHUGEPAGE);
    const long before = MinorFaults();
    touch(plain.data(), bytes);
    EXPECT_GE(MinorFaults() - before, small_pages / 2);
  }
  const Mapping advised(bytes + page);
  ASSERT_TRUE(advised.ok());
  ASSERT_GE(AdviseHugePages(advised.data(), bytes + page), bytes);
  const long before = MinorFaults();
  touch(advised.data(), bytes + page);
  // 32 or 33 faults when every huge page is granted; the kernel may fall back
  // to small pages for some when memory is fragmented.
  EXPECT_LT(MinorFaults() - before, small_pages / 4);
}

TEST(HugePagesTest, GivenAHugePageVectorThenItHoldsTheValuesAsked) {
  const std::vector<double> values = HugePageVector(std::size_t{3} << 20, 2.5);
  ASSERT_EQ(values.size(), std::size_t{3} << 20);
  for (const double v : values) ASSERT_EQ(v, 2.5);
  std::vector<int> grown = {1, 2, 3};
  ReserveOnHugePages(&grown, std::size_t{1} << 22);
  EXPECT_GE(grown.capacity(), std::size_t{1} << 22);
  EXPECT_EQ(grown, (std::vector<int>{1, 2, 3}));
}

}  // namespace
}  // namespace ridgeline

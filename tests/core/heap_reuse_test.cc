// KeepFreedHeapForReuse: a freed multi-megabyte block is reused by the next
// allocation without page faults (getrusage's minor faults), where glibc's
// defaults fault every page in again.
#include "core/heap_reuse.h"

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

#include <cstddef>
#include <cstdlib>

namespace ridgeline {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RIDGELINE_SANITIZED_HEAP 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RIDGELINE_SANITIZED_HEAP 1
#endif

#ifdef RIDGELINE_SANITIZED_HEAP
TEST(HeapReuseTest, GivenTheThresholdsRaisedThenAFreedBlockIsReusedWithoutPageFaults) {
  GTEST_SKIP() << "the sanitizer's allocator replaces glibc's malloc and ignores mallopt";
}
#else
constexpr std::size_t kBlockBytes = std::size_t{8} << 20;
constexpr std::size_t kPageBytes = 4096;

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Page faults of allocating, touching every page of and freeing a block.
long FaultsOfOneBlock() {
  const long before = MinorFaults();
  auto* volatile block = static_cast<volatile char*>(std::malloc(kBlockBytes));
  for (std::size_t offset = 0; offset < kBlockBytes; offset += kPageBytes) block[offset] = 1;
  std::free(const_cast<char*>(block));
  return MinorFaults() - before;
}

TEST(HeapReuseTest, GivenTheThresholdsRaisedThenAFreedBlockIsReusedWithoutPageFaults) {
  const long pages = static_cast<long>(kBlockBytes / kPageBytes);
  // glibc's defaults: the block is mmap'd and unmapped, so each round faults every page.
  ASSERT_EQ(mallopt(M_MMAP_THRESHOLD, 128 * 1024), 1);
  ASSERT_EQ(mallopt(M_TRIM_THRESHOLD, 128 * 1024), 1);
  FaultsOfOneBlock();
  EXPECT_GE(FaultsOfOneBlock(), pages / 2);

  ASSERT_TRUE(KeepFreedHeapForReuse());
  FaultsOfOneBlock();  // the first round grows the heap
  EXPECT_LT(FaultsOfOneBlock(), pages / 20);
}
#endif

}  // namespace
}  // namespace ridgeline

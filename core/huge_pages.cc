#include "core/huge_pages.h"

#include <sys/mman.h>

#include <cstdint>
#include <fstream>
#include <string>

namespace ridgeline {
namespace {

std::size_t ReadHugePageBytes() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(mode, line) || line.find("[never]") != std::string::npos) return 0;
  std::ifstream size("/sys/kernel/mm/transparent_hugepage/hpage_pmd_size");
  std::size_t bytes = 0;
  if (!(size >> bytes)) return 0;
  // A power of two of at least one 4 KiB page, or none.
  return bytes >= 4096 && (bytes & (bytes - 1)) == 0 ? bytes : 0;
}

}  // namespace

std::size_t HugePageBytes() {
  static const std::size_t bytes = ReadHugePageBytes();
  return bytes;
}

std::size_t AdviseHugePages(void* data, std::size_t bytes) {
  const std::size_t page = HugePageBytes();
  if (page == 0 || data == nullptr) return 0;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  if (bytes > UINTPTR_MAX - begin - page) return 0;
  const std::uintptr_t first = (begin + page - 1) & ~(page - 1);
  const std::uintptr_t end = (begin + bytes) & ~(page - 1);
  if (end <= first) return 0;
  const std::size_t length = end - first;
  // NOLINTNEXTLINE(performance-no-int-to-ptr): the page-aligned start of the caller's own buffer
  if (::madvise(reinterpret_cast<void*>(first), length, MADV_HUGEPAGE) != 0) return 0;
  return length;
}

}  // namespace ridgeline

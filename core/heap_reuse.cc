#include "core/heap_reuse.h"

#include <malloc.h>

namespace ridgeline {

bool KeepFreedHeapForReuse() {
  const bool mmap_set = ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThresholdBytes)) == 1;
  const bool trim_set = ::mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrimThresholdBytes)) == 1;
  return mmap_set && trim_set;
}

}  // namespace ridgeline

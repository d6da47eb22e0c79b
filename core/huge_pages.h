#pragma once
/// @file
/// Transparent huge pages for large buffers.
///
/// A buffer of tens or hundreds of megabytes (the terrain grid of a DEM
/// corridor, the raster window it is sampled from) is faulted in one 4 KiB
/// page at a time on its first touch, and on a virtual machine each fault
/// costs microseconds. Where the kernel's transparent huge pages are enabled
/// ("always" or "madvise", the Debian default: transhuge(7)),
/// madvise(MADV_HUGEPAGE) on the buffer before its first touch lets it fault
/// in 2 MiB at a time. Only whole huge pages inside a buffer are advised, so
/// its memory is never rounded up, and no value changes.

#include <cstddef>
#include <vector>

namespace ridgeline {

/// The size of the kernel's transparent huge page [bytes]
/// (/sys/kernel/mm/transparent_hugepage/hpage_pmd_size); 0 when the kernel
/// has none or they are disabled ("never"). Read once per process.
std::size_t HugePageBytes();

/// Advises the whole huge pages inside [data, data + bytes) with
/// madvise(MADV_HUGEPAGE). Returns the bytes advised: 0 when the range holds
/// no whole huge page, HugePageBytes() is 0 or the kernel refuses.
std::size_t AdviseHugePages(void* data, std::size_t bytes);

/// Reserves room for `count` elements in `*values` and advises its storage
/// for huge pages before its new part is touched.
template <class T>
void ReserveOnHugePages(std::vector<T>* values, std::size_t count) {
  values->reserve(count);
  if (values->capacity() > values->size()) {
    AdviseHugePages(values->data() + values->size(), (values->capacity() - values->size()) * sizeof(T));
  }
}

/// `count` copies of `value`, stored on huge pages where the kernel has them.
template <class T>
std::vector<T> HugePageVector(std::size_t count, const T& value = T()) {
  std::vector<T> values;
  ReserveOnHugePages(&values, count);
  values.assign(count, value);
  return values;
}

}  // namespace ridgeline

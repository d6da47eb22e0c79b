#pragma once
/// @file
/// Keeps freed heap memory in the process for the next flight.
///
/// A flight allocates its world (the terrain grid, the voxel map) and its
/// buffers afresh, megabytes each. With glibc's defaults a block that large
/// is mmap'd and returned to the kernel when freed, and a freed heap top
/// above 128 KiB is trimmed, so every flight faults its pages in again and
/// the kernel zeroes them (docs/performance.md#design-choices-for-speed). Raising
/// glibc's mmap threshold to kMmapThresholdBytes and its trim threshold to
/// kTrimThresholdBytes keeps such blocks on the heap for reuse; the process
/// holds at most its peak working set, which the campaign's memory figures
/// measure.

#include <cstddef>

namespace ridgeline {

inline constexpr std::size_t kMmapThresholdBytes = std::size_t{32} << 20;   ///< 32 MiB.
inline constexpr std::size_t kTrimThresholdBytes = std::size_t{256} << 20;  ///< 256 MiB.

/// Sets glibc's M_MMAP_THRESHOLD and M_TRIM_THRESHOLD (mallopt(3)) for the
/// whole process; call once at start-up, before threads. Returns false when
/// the C library refuses either (then its defaults stay).
bool KeepFreedHeapForReuse();

}  // namespace ridgeline

#pragma once
/// @file
/// Fixed-capacity delay line that holds sensor samples until their delivery time.

#include <cstddef>
#include <vector>

namespace ridgeline::vehicle {

/// First-in first-out queue of samples, each released at the first physics
/// step whose time is >= its delivery time (so a latency is exact to one
/// step). Storage is allocated once at construction; Push and Pop never allocate.
template <class Sample>
class SampleDelay {
 public:
  /// Holds up to `capacity` (>= 1) samples in flight; a Push into a full line
  /// drops the oldest sample (never happens when capacity >= latency * rate + 1).
  explicit SampleDelay(std::size_t capacity) : slots_(capacity < 1 ? 1 : capacity) {}

  /// Capacity for a sensor of `rate_hz` with `latency_s`: ceil(latency * rate) + 2.
  static std::size_t CapacityFor(double rate_hz, double latency_s) {
    return static_cast<std::size_t>(latency_s * rate_hz) + 2;
  }

  /// Queues `sample` for delivery at `delivery_time_s` [s] (non-decreasing between calls).
  void Push(const Sample& sample, double delivery_time_s) {
    if (size_ == slots_.size()) {
      head_ = Next(head_);
      --size_;
    }
    std::size_t tail = head_ + size_;
    if (tail >= slots_.size()) tail -= slots_.size();
    slots_[tail] = Slot{sample, delivery_time_s};
    ++size_;
  }

  /// Moves the oldest sample due at `time_s` into `out`; false when none is due.
  bool Pop(double time_s, Sample* out) {
    if (size_ == 0) return false;
    const Slot& oldest = slots_[head_];
    // The nanosecond tolerance absorbs rounding of accumulated step times.
    if (oldest.delivery_time_s > time_s + 1e-9) return false;
    *out = oldest.sample;
    head_ = Next(head_);
    --size_;
    return true;
  }

  std::size_t size() const { return size_; }

 private:
  // The ring's next index (a compare, not a modulo: this runs every step).
  std::size_t Next(std::size_t index) const { return index + 1 == slots_.size() ? 0 : index + 1; }

  struct Slot {
    Sample sample{};
    double delivery_time_s = 0.0;
  };
  std::vector<Slot> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace ridgeline::vehicle

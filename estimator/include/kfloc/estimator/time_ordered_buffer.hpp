#pragma once
// Measurements waiting for fusion, kept sorted by measurement time. Capacity is fixed at
// construction: inserting never allocates (a full buffer refuses, and the caller counts it).

#include <algorithm>
#include <cstddef>
#include <vector>

#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator {

class TimeOrderedBuffer {
 public:
  explicit TimeOrderedBuffer(std::size_t capacity) { items_.reserve(capacity); }

  // Keeps (utime, sensor, id) order, so that the fusion order does not depend on the order
  // of arrival; arrival order only breaks a tie of all three.
  bool insert(const Measurement& m) {
    if (items_.size() == items_.capacity()) return false;
    const auto at = std::upper_bound(items_.begin(), items_.end(), m, earlier);
    items_.insert(at, m);
    return true;
  }

  // Whether the same measurement (MeasurementKey) is queued already.
  bool contains(const Measurement& m) const {
    const auto first = std::lower_bound(items_.begin(), items_.end(), m.utime,
                                        [](const Measurement& a, Utime t) { return a.utime < t; });
    for (auto it = first; it != items_.end() && it->utime == m.utime; ++it) {
      if (MeasurementKey::of(*it).same_as(m)) return true;
    }
    return false;
  }

  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  std::size_t capacity() const { return items_.capacity(); }
  const Measurement& front() const { return items_.front(); }
  // Removes the first `count` items (those just fused).
  void pop_front(std::size_t count) {
    items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(count));
  }
  const Measurement& operator[](std::size_t i) const { return items_[i]; }
  const Measurement* data() const { return items_.data(); }
  void clear() { items_.clear(); }

 private:
  static bool earlier(const Measurement& a, const Measurement& b) {
    if (a.utime != b.utime) return a.utime < b.utime;
    if (a.sensor != b.sensor) return a.sensor < b.sensor;
    if (a.id != b.id) return a.id < b.id;
    return a.order < b.order;
  }
  std::vector<Measurement> items_;
};

}  // namespace kfloc::estimator

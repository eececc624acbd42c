#pragma once
// Values computed from an attitude's three angles, kept for the last distinct attitudes: a
// direct-mapped table on the bits of the angles. A fusion engine's rewind takes the same AHRS
// samples again, and each would otherwise pay the sin/cos and the 3 x 3 products again. A slot
// holds the value of its own angles, so a hit returns exactly what a new computation would.
//   AttitudeTable<Value>   any value, computed by the caller's function on a miss
//   RotationCache          R_nb = body_to_world(roll, pitch, yaw)
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Eigen/Core>

#include "kfloc/models/rotation.hpp"

namespace kfloc::models {

template <class Value>
class AttitudeTable {
 public:
  // The value of (roll, pitch, yaw): compute(roll, pitch, yaw) unless a slot holds it. The slot
  // returned last is looked at first (the same attitude is asked for several times a step).
  template <class Compute>
  const Value& of(double roll, double pitch, double yaw, Compute compute) {
    if (slots_[last_].holds(roll, pitch, yaw)) return slots_[last_].value;
    last_ = index(roll, pitch, yaw);
    Slot& s = slots_[last_];
    if (!s.holds(roll, pitch, yaw)) {
      s.value = compute(roll, pitch, yaw);
      s.roll = roll;
      s.pitch = pitch;
      s.yaw = yaw;
    }
    return s.value;
  }

 private:
  static constexpr int kBits = 6;  // 64 slots: more than the 50 AHRS samples of the 0.5 s lag

  static std::size_t index(double roll, double pitch, double yaw) {
    std::uint64_t a = 0, b = 0, c = 0;
    std::memcpy(&a, &roll, sizeof a);
    std::memcpy(&b, &pitch, sizeof b);
    std::memcpy(&c, &yaw, sizeof c);
    const std::uint64_t h = (a * 0x9E3779B97F4A7C15ull) ^ (b * 0xC2B2AE3D27D4EB4Full) ^
                            (c * 0x165667B19E3779F9ull);
    return static_cast<std::size_t>(h >> (64 - kBits));
  }

  struct Slot {
    double roll = std::numeric_limits<double>::quiet_NaN();  // NaN equals no angle: empty
    double pitch = 0.0, yaw = 0.0;
    Value value{};
    bool holds(double r, double p, double y) const { return roll == r && pitch == p && yaw == y; }
  };
  std::array<Slot, std::size_t{1} << kBits> slots_{};
  std::size_t last_ = 0;
};

class RotationCache {
 public:
  const Eigen::Matrix3d& of(double roll, double pitch, double yaw) {
    return table_.of(roll, pitch, yaw, body_to_world);
  }

 private:
  AttitudeTable<Eigen::Matrix3d> table_;
};

}  // namespace kfloc::models

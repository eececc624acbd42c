#pragma once
// R_nb(roll, pitch, yaw) of the last distinct attitudes: a direct-mapped table on the bits of
// the angles. A fusion engine's rewind takes the same AHRS samples again, and each would
// otherwise pay six sin/cos and the products of body_to_world() again. A slot holds
// body_to_world() of its own angles, so a hit returns exactly what a new computation would.
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Eigen/Core>

#include "kfloc/models/rotation.hpp"

namespace kfloc::models {

class RotationCache {
 public:
  const Eigen::Matrix3d& of(double roll, double pitch, double yaw) {
    Slot& s = slots_[index(roll, pitch, yaw)];
    if (!(s.roll == roll && s.pitch == pitch && s.yaw == yaw)) {
      s.R = body_to_world(roll, pitch, yaw);
      s.roll = roll;
      s.pitch = pitch;
      s.yaw = yaw;
    }
    return s.R;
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
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  };
  std::array<Slot, std::size_t{1} << kBits> slots_{};
};

}  // namespace kfloc::models

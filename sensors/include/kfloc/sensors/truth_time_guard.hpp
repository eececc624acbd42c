#pragma once
// Time sanity for the truth stream a driver samples. The simulator publishes truth every
// 0.01 s of its time, so a message far ahead of the last one is corrupt, not a gap: taking
// it would make the sampler run through every sample instant up to it (a hang for a time
// near the int64 limit). A forward jump is taken only when `confirmations` messages in a
// row agree on it (each within max_jump of the one before), as after a simulator that was
// restarted with another start time; a jump back by more than a second is a restart too.

#include <cstdint>

#include "kfloc/common/clock.hpp"

namespace kfloc::sensors {

class TruthTimeGuard {
 public:
  enum class Verdict { Accept, Reject, Restart };

  explicit TruthTimeGuard(Utime max_jump = 2000000, int confirmations = 3)
      : max_jump_(max_jump), confirmations_(confirmations) {}

  Verdict judge(Utime t) {
    if (!valid_utime(t)) return Verdict::Reject;
    if (last_ < 0) return accept(t);
    if (t + kMaxBack < last_) return restart(t);  // the simulator started again
    if (t - last_ <= max_jump_) return accept(t);
    // Far ahead: a candidate until enough successive messages agree.
    if (pending_ > 0 && t >= candidate_ && t - candidate_ <= max_jump_) {
      ++pending_;
    } else {
      pending_ = 1;
    }
    candidate_ = t;
    ++rejected_;
    return pending_ >= confirmations_ ? restart(t) : Verdict::Reject;
  }

  std::int64_t rejected() const { return rejected_; }

 private:
  static constexpr Utime kMaxBack = 1000000;  // us

  Verdict accept(Utime t) {
    pending_ = 0;
    if (t > last_) last_ = t;
    return Verdict::Accept;
  }
  Verdict restart(Utime t) {
    pending_ = 0;
    last_ = t;
    return Verdict::Restart;
  }

  Utime max_jump_;
  int confirmations_;
  Utime last_ = -1;
  Utime candidate_ = 0;
  int pending_ = 0;
  std::int64_t rejected_ = 0;
};

}  // namespace kfloc::sensors

#include "kfloc/estimator/input_order.hpp"

namespace kfloc::estimator {

InputOrder::InputOrder(const std::vector<std::string>& channels, const std::string& filter) {
  msg_.utime = 0;
  msg_.seq = 0;
  msg_.filter = filter;
  msg_.channels = channels;
  msg_.num_channels = static_cast<std::int32_t>(channels.size());
  msg_.n = 0;
  // LCM encodes the first n entries of each array: sized once, never resized.
  msg_.channel.assign(kCapacity, 0);
  msg_.message_utime.assign(kCapacity, 0);
  msg_.message_seq.assign(kCapacity, 0);
  msg_.receive_utime.assign(kCapacity, 0);
  msg_.n = kCapacity;
  max_encoded_size_ = static_cast<std::size_t>(msg_.getEncodedSize());
  msg_.n = 0;
}

void InputOrder::record(int channel, Utime utime, std::int64_t seq, Utime received) {
  if (full()) return;  // the caller sends a full batch before recording more
  const auto i = static_cast<std::size_t>(msg_.n++);
  msg_.channel[i] = static_cast<std::int16_t>(channel);
  msg_.message_utime[i] = utime;
  msg_.message_seq[i] = seq;
  msg_.receive_utime[i] = received;
}

input_order_t& InputOrder::batch(Utime now) {
  msg_.utime = now;
  return msg_;
}

}  // namespace kfloc::estimator

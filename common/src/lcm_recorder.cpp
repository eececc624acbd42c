#include "kfloc/common/lcm_recorder.hpp"

#include <algorithm>
#include <utility>

namespace kfloc {

LcmRecorder::LcmRecorder(lcm::LCM& lcm, RecorderOptions options)
    : lcm_(lcm), options_(std::move(options)), writer_(options_.path) {
  subscription_ = lcm_.subscribe(options_.channels, &LcmRecorder::on_message, this);
  subscription_->setQueueCapacity(options_.queue_capacity);
}

LcmRecorder::~LcmRecorder() {
  if (subscription_ != nullptr) lcm_.unsubscribe(subscription_);
}

void LcmRecorder::on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  // What is still queued behind this message (liblcm counted this one out before the call).
  counts_.queue_high_water = std::max(counts_.queue_high_water, subscription_->getQueueSize());
  if (options_.skip.count(channel) != 0) {
    ++counts_.skipped;
    return;
  }
  writer_.write(rbuf->recv_utime, channel, rbuf->data, static_cast<std::int32_t>(rbuf->data_size));
  ++counts_.events;
  counts_.bytes += static_cast<std::int64_t>(rbuf->data_size);
}

void LcmRecorder::poll(std::int64_t now) {
  if (now - last_flush_ < static_cast<std::int64_t>(options_.flush_interval_s * 1e6)) return;
  last_flush_ = now;
  writer_.flush();
}

void LcmRecorder::close() {
  if (subscription_ != nullptr) {
    lcm_.unsubscribe(subscription_);
    subscription_ = nullptr;
  }
  writer_.close();
}

bool LcmRecorder::queue_was_full() const {
  return options_.queue_capacity > 0 && counts_.queue_high_water >= options_.queue_capacity - 1;
}

}  // namespace kfloc

#include "kfloc/estimator/output_publisher.hpp"

#include <algorithm>
#include <cctype>

namespace kfloc::estimator {
namespace {
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}
}  // namespace

OutputPublisher::OutputPublisher(Publisher& publisher, const EstimatorCore& core,
                                 const std::string& name)
    : publisher_(publisher), core_(core) {
  const std::string suffix = upper(name);
  est_channel_ = "EST_" + suffix;
  status_channel_ = "STATUS_" + suffix;
  innov_channel_ = "INNOV_" + suffix;
  inputs_channel_ = "INPUTS_" + suffix;
  est_msg_.filter = name;
  est_msg_.algorithm = core.algorithm();
  est_msg_.model = core.model();
  est_msg_.frame = core.frame();
  est_msg_.state_names = core.state_names();
  est_msg_.n = static_cast<int32_t>(est_msg_.state_names.size());
  est_msg_.state.assign(static_cast<std::size_t>(est_msg_.n), 0.0);
  est_msg_.covariance.assign(static_cast<std::size_t>(est_msg_.n),
                             std::vector<double>(static_cast<std::size_t>(est_msg_.n), 0.0));
  innov_msg_.filter = name;
  // Sized once for the largest measurement: LCM encodes the first nz of each, so filling
  // a message never resizes (nor allocates) a vector.
  constexpr auto kMax = static_cast<std::size_t>(Measurement::kMaxDim);
  innov_msg_.innovation.assign(kMax, 0.0);
  innov_msg_.measurement.assign(kMax, 0.0);
  innov_msg_.innovation_covariance.assign(kMax, std::vector<double>(kMax, 0.0));
  buffer_.reserve(4096);
}

template <typename T>
void OutputPublisher::send(const std::string& channel, const T& msg) {
  buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  publisher_.publish(channel, buffer_.data(), static_cast<int>(buffer_.size()));
}

void OutputPublisher::estimate(const Estimate& e, bool after_update) {
  est_msg_.utime = e.utime;
  est_msg_.seq = est_seq_++;
  est_msg_.after_update = after_update;
  for (int i = 0; i < 3; ++i) {
    est_msg_.position[i] = e.position[i];
    est_msg_.attitude[i] = e.attitude[i];
    for (int j = 0; j < 3; ++j) {
      est_msg_.position_covariance[i][j] = e.position_covariance(i, j);
      est_msg_.attitude_covariance[i][j] = e.attitude_covariance(i, j);
    }
  }
  for (int i = 0; i < est_msg_.n; ++i) {
    est_msg_.state[static_cast<std::size_t>(i)] = e.x[i];
    for (int j = 0; j < est_msg_.n; ++j)
      est_msg_.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = e.P(i, j);
  }
  send(est_channel_, est_msg_);
}

void OutputPublisher::innovation(const UpdateRecord& record) {
  innov_msg_.utime = record.utime;
  innov_msg_.sensor = core_.sensors()[static_cast<std::size_t>(record.sensor)].name;
  innov_msg_.nz = record.nz;
  for (int i = 0; i < record.nz; ++i) {
    innov_msg_.innovation[static_cast<std::size_t>(i)] = record.innovation[i];
    innov_msg_.measurement[static_cast<std::size_t>(i)] = record.measurement[i];
    auto& row = innov_msg_.innovation_covariance[static_cast<std::size_t>(i)];
    for (int j = 0; j < record.nz; ++j)
      row[static_cast<std::size_t>(j)] = record.innovation_covariance(i, j);
  }
  innov_msg_.nis = record.nis;
  innov_msg_.gate = record.gate;
  innov_msg_.fused = record.result == FuseResult::Fused;
  send(innov_channel_, innov_msg_);
}

void OutputPublisher::status(estimator_status_t& msg) {
  msg.seq = status_seq_++;
  send(status_channel_, msg);
}

void OutputPublisher::inputs(input_order_t& msg) {
  msg.seq = inputs_seq_++;
  send(inputs_channel_, msg);
}

}  // namespace kfloc::estimator

#include "kfloc/sensors/messages.hpp"

#include <algorithm>
#include <cctype>

#include "kfloc/common/lcm_io.hpp"
#include "kfloc/sensor_noise_t.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors {
namespace {
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}
std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

std::string sensor_channel(const std::string& name) { return "SENSOR_" + upper(name); }
std::string noise_channel(const std::string& name) { return "SIM_NOISE_" + upper(name); }

EncodedMessage encode_measurement(const Measurement& m) {
  return {sensor_channel(m.params->name), kind_model(m.params->kind).encode(m)};
}

EncodedMessage encode_noise(const Measurement& m) {
  sensor_noise_t msg;
  msg.utime = m.utime;
  msg.seq = m.seq;
  msg.sensor = m.params->name;
  msg.latency = m.latency;
  msg.status = m.outcome == SampleOutcome::Measured  ? sensor_noise_t::STATUS_MEASURED
               : m.outcome == SampleOutcome::Dropout ? sensor_noise_t::STATUS_DROPOUT
                                                     : sensor_noise_t::STATUS_NO_TRUTH;
  if (m.outcome == SampleOutcome::NoTruth) {  // nothing was measured: no values
    msg.n = 0;
    return {noise_channel(m.params->name), encode(msg)};
  }
  msg.n = static_cast<std::int32_t>(m.clean.size());
  msg.clean = to_std(m.clean);
  msg.measured = to_std(m.noise.measured);
  msg.error = to_std(m.noise.error);
  msg.gaussian = to_std(m.noise.gaussian);
  msg.correlated = to_std(m.noise.correlated);
  msg.bias = to_std(m.noise.bias);
  msg.outlier = m.noise.outlier;
  return {noise_channel(m.params->name), encode(msg)};
}

}  // namespace kfloc::sensors

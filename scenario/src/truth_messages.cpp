#include "kfloc/scenario/truth_messages.hpp"

namespace kfloc::scenario {
namespace {
void copy3(const Eigen::Vector3d& v, double (&out)[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
Eigen::Vector3d vec3(const double (&in)[3]) { return {in[0], in[1], in[2]}; }
}  // namespace

truth_t to_message(const TruthState& s, const std::string& vehicle) {
  truth_t m;
  m.utime = s.utime;
  m.seq = s.seq;
  m.vehicle = vehicle;
  copy3(s.position, m.position);
  copy3(s.attitude, m.attitude);
  copy3(s.velocity_world, m.velocity_world);
  copy3(s.velocity_body, m.velocity_body);
  copy3(s.angular_rate, m.angular_rate);
  return m;
}

bool from_message(const truth_t& m, TruthState& s) {
  s.utime = m.utime;
  s.seq = m.seq;
  s.position = vec3(m.position);
  s.attitude = vec3(m.attitude);
  s.velocity_world = vec3(m.velocity_world);
  s.velocity_body = vec3(m.velocity_body);
  s.angular_rate = vec3(m.angular_rate);
  return m.utime >= 0 && s.finite();
}

scenario_t scenario_message(const Scenario& scenario, Utime utime, const std::string& resolved) {
  scenario_t m;
  m.utime = utime;
  m.name = scenario.name;
  m.path = scenario.file;
  m.seed = static_cast<std::int64_t>(scenario.seed);
  m.resolved_yaml = resolved;
  return m;
}

}  // namespace kfloc::scenario

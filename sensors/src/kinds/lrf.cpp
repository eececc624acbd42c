// Laser range finder: (range, bearing) of the landmarks it sees, from its own source
// (LrfSource, lrf.hpp), published as one scan.
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/lrf.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors::kinds {
namespace {

std::vector<std::uint8_t> encode_lrf(const Measurement& m) {
  const Eigen::VectorXd& z = m.noise.measured;
  auto msg = stamped<lrf_scan_t>(m);
  msg.num_observations = static_cast<std::int32_t>(m.landmark_ids.size());
  for (size_t i = 0; i < m.landmark_ids.size(); ++i) {
    landmark_observation_t o;
    o.landmark_id = m.landmark_ids[i];
    o.range = z[static_cast<Eigen::Index>(2 * i)];
    o.bearing = z[static_cast<Eigen::Index>(2 * i + 1)];
    msg.observations.push_back(o);
  }
  return encode(msg);
}

std::unique_ptr<MeasurementSource> make_source(const scenario::Scenario& scenario,
                                               const scenario::SensorParams& p) {
  return std::make_unique<LrfSource>(p, scenario.world, scenario.seed);
}

}  // namespace

const SensorKindModel& lrf() {
  static constexpr SensorKindModel row{nullptr, encode_lrf, make_source};
  return row;
}

}  // namespace kfloc::sensors::kinds

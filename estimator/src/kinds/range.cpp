// An acoustic range to one beacon (`beacon: <id>`, its position from the scenario's
// `beacons`). All beacons may share one channel: each range sensor decodes its own beacon's.
#include <cmath>
#include <string>
#include <vector>

#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/models/trilateration.hpp"
#include "kfloc/range_t.hpp"

namespace kfloc::estimator::kinds {
namespace {

// A range of another beacon is not this sensor's.
Decoded decode_range(const SensorSpec& spec, const void* data, int size, Measurement& m,
                     DecodedMessage& out) {
  range_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  if (msg.beacon_id != spec.id) return Decoded::OtherSensor;
  m.utime = msg.utime;
  m.seq = msg.seq;
  m.id = msg.beacon_id;
  m.z[RangeZ::range] = msg.range;
  out.parts.push_back(m);
  return Decoded::Ok;
}

Eigen::Vector3d beacon_position(const Config& scenario, int id, const Config& sensor) {
  for (const auto& b : scenario.sequence("beacons")) {
    if (b.get<int>("id") == id) {
      const Eigen::VectorXd p = b.get_vector("position", 3);
      return p;
    }
  }
  sensor.fail("beacon", "names beacon " + std::to_string(id) + ", which `beacons` does not list");
}

void read_keys(const Config& s, const Config& scenario, int index, SensorSpec& spec,
               UnderwaterSensorSettings& out) {
  spec.id = s.get<int>("beacon");
  if (out.count(SensorKind::Range) > UnderwaterSensorSettings::kMaxBeacons) {
    s.fail("beacon", "more than " + std::to_string(UnderwaterSensorSettings::kMaxBeacons) +
                         " beacons are not supported");
  }
  UnderwaterSensor& beacon = out.sensors[static_cast<std::size_t>(index)];
  beacon.id = spec.id;
  beacon.anchor = beacon_position(scenario, spec.id, s);
  beacon.noise = read_noise<1>(s.child("noise"));
}

}  // namespace

template <class Filter>
void range_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& beacon,
                  const Measurement& m, UpdateRecord& out) {
  const models::RangeToBeaconT<Filter::ProcessModel::N> model(beacon.anchor);
  const filter::Vector<1> z(m.z[RangeZ::range]);
  fuser.fuse(model, z, beacon.noise_of<1>().covariance_for(model, fuser.filter().state()), out);
  fuser.count_refusals(out, m, false);
}
KFLOC_UNDERWATER_UPDATE_INSTANCES(range)

// Trilaterated from the latest range of three or more beacons inside the window and the
// latest depth (docs/models.md, "Initialisation").
bool range_initial_position(const UnderwaterStart& start, Eigen::Vector3d& position,
                            Eigen::Matrix3d& covariance) {
  const UnderwaterSample* depth = start.latest_of(SensorKind::Depth);
  if (depth == nullptr || !depth->valid) return false;
  // Runs until the first fix only: the vector here is the one allocation outside set-up.
  std::vector<models::BeaconRange> ranges;
  for (std::size_t i = 0; i < start.settings.sensors.size(); ++i) {
    const UnderwaterSensor& beacon = start.settings.sensors[i];
    const UnderwaterSample& s = start.latest[i];
    if (beacon.kind != SensorKind::Range || !s.valid || start.now - s.utime > start.window) {
      continue;
    }
    const double range = s.z[RangeZ::range];
    const double sigma = std::sqrt(beacon.noise_of<1>().covariance(range)(0, 0));
    ranges.push_back({beacon.anchor, range, sigma});
  }
  if (ranges.size() < 3) return false;
  const double depth_sigma =
      std::sqrt(start.settings.first_entry(SensorKind::Depth)->noise_of<1>().base()(0, 0));
  const auto fix = models::trilaterate(ranges, depth->z[DepthZ::depth], depth_sigma);
  if (!fix.ok()) return false;
  // The fix must explain its samples: one outlier among them (a multipath range) would start
  // the filter metres off with a covariance that believes it, and a filter that some beacons'
  // ranges still pass refuses the others without ever reaching the run of refusals that
  // resets it. Its residual's chi-square (dof: the ranges and the depth less 3) against the
  // gate's probability; a fix that fails waits for the next ranges.
  const int measured = static_cast<int>(ranges.size()) + 1;
  const double chi2 = fix.rms_normalized_residual * fix.rms_normalized_residual * measured;
  const double limit =
      measured > 3 ? filter::chi_square_quantile(measured - 3, start.gate3.probability()) : 0.0;
  if (measured > 3 && !(chi2 <= limit)) return false;
  position = fix.position;
  covariance = fix.covariance;
  return true;
}

const SensorKindInfo& range() {
  // m: acoustic ranges reach about 7 km
  static constexpr SensorKindInfo row{SensorKind::Range, "range", "underwater", 1,
                                      {{0.0}, {10000.0}}, decode_range, read_keys,
                                      // A filter that refuses every range has lost track.
                                      {"max_consecutive_range_rejections", 40}};
  return row;
}

}  // namespace kfloc::estimator::kinds

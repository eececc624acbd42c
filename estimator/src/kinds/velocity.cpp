// The DVL's body velocity: decoded only with bottom lock, fused with its noise policy (which
// may grow with speed) through the 3-dof gate.
#include "kfloc/dvl_t.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"

namespace kfloc::estimator::kinds {
namespace {

Decoded decode_dvl(const SensorSpec&, const void* data, int size, Measurement& m,
                   DecodedMessage& out) {
  dvl_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  if (!msg.bottom_lock) return Decoded::NoFix;  // no valid velocity without bottom lock
  for (std::size_t k = 0; k < 3; ++k) m.z[VelocityZ::u + k] = msg.velocity[k];
  out.parts.push_back(m);
  return Decoded::Ok;
}

void read_keys(const Config& s, const Config&, int index, SensorSpec&,
               UnderwaterSensorSettings& out) {
  out.sensors[static_cast<std::size_t>(index)].noise = read_noise<3>(s.child("noise"));
}

}  // namespace

template <class Filter>
void velocity_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& sensor,
                     const Measurement& m, UpdateRecord& out) {
  const models::DvlT<Filter::ProcessModel::N> dvl;
  const filter::Vector<3> z = velocity_of(m.z);
  fuser.fuse(dvl, z, sensor.noise_of<3>().covariance_for(dvl, fuser.filter().state()), out);
  // Re-initialise with this (agreeing) sample, not the stale one.
  fuser.count_refusals(out, m, true);
}
KFLOC_UNDERWATER_UPDATE_INSTANCES(velocity)

const SensorKindInfo& velocity() {
  // u, v, w (m/s): DVLs track to about 9 m/s
  // A velocity that the DVL contradicts five times in a row is wrong, not the DVL (at 5 Hz
  // and 0.5 % outliers, five in a row by chance is a 3e-12 event): the filter is reset and
  // re-initialises with the DVL's latest sample. It was added for an outlier as the first
  // DVL sample after a start with the broad velocity prior, which pinned the velocity and had
  // every good sample after it gated out; the start's two agreeing DVL samples now keep that
  // one out (underwater_fuser.hpp), and this stays for a velocity that goes wrong later.
  static constexpr SensorKindInfo row{SensorKind::Velocity, "velocity", "underwater", 3,
                                      {{-10.0, -10.0, -10.0}, {10.0, 10.0, 10.0}},
                                      decode_dvl, read_keys,
                                      {"max_consecutive_dvl_rejections", 5}};
  return row;
}

}  // namespace kfloc::estimator::kinds

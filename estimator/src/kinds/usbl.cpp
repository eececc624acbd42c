// The USBL position fix (NED, m) with the transceiver position it was measured from: R on
// the fix follows from the geometry between them (models::UsblFixT::covariance), so its
// noise is given over (slant range, azimuth, elevation).
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"
#include "kfloc/usbl_t.hpp"

namespace kfloc::estimator::kinds {
namespace {

Decoded decode_usbl(const SensorSpec&, const void* data, int size, Measurement& m,
                    DecodedMessage& out) {
  usbl_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  for (std::size_t k = 0; k < 3; ++k) {
    m.z[UsblZ::n + k] = msg.position[k];
    m.z[UsblZ::transceiver_n + k] = msg.transceiver[k];
  }
  out.parts.push_back(m);
  return Decoded::Ok;
}

// `covariance` over (slant range m, azimuth rad, elevation rad): sigmas or a 3x3 matrix.
// R on the fix follows from the geometry, so there is no distance form.
void read_keys(const Config& s, const Config&, int index, SensorSpec&,
               UnderwaterSensorSettings& out) {
  const Config noise = s.child("noise");
  const auto policy = read_noise<3>(noise);
  if (policy.form() != filter::NoiseForm::Fixed) {
    noise.fail("form", "must be fixed for a USBL (its R grows with range by geometry)");
  }
  out.sensors[static_cast<std::size_t>(index)].noise = policy;
}

}  // namespace

template <class Filter>
void usbl_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& sensor,
                 const Measurement& m, UpdateRecord& out) {
  const models::UsblFixT<Filter::ProcessModel::N> fix(Eigen::Vector3d(
      m.z[UsblZ::transceiver_n], m.z[UsblZ::transceiver_e], m.z[UsblZ::transceiver_d]));
  const filter::Vector<3> z(m.z[UsblZ::n], m.z[UsblZ::e], m.z[UsblZ::d]);
  fuser.fuse(fix, z, fix.covariance(fuser.filter().state(), sensor.noise_of<3>().base()), out);
  // Re-initialise from this fix (and the next that agrees with it).
  fuser.count_refusals(out, m, true);
}
KFLOC_UNDERWATER_UPDATE_INSTANCES(usbl)

const SensorKindInfo& usbl() {
  // m: fix and transceiver, NED, inside 100 km (an acoustic link's reach)
  static constexpr SensorKindInfo row{
      SensorKind::Usbl, "usbl", "underwater", 6,
      {{-1e5, -1e5, -1e5, -1e5, -1e5, -1e5}, {1e5, 1e5, 1e5, 1e5, 1e5, 1e5}},
      decode_usbl, read_keys,
      // At 1 Hz and 1-2 % outliers, a filter that refuses five fixes in a row has lost track
      // (without beacons nothing else would bring it back): it re-initialises from the fix.
      {"max_consecutive_usbl_rejections", 5}};
  return row;
}

}  // namespace kfloc::estimator::kinds

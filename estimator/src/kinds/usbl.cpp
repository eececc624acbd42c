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

namespace {

// A kept fix and its R, at the fix itself (there is no state yet).
void fix_of(const UnderwaterSample& u, const filter::Covariance<3>& sigma,
            Eigen::Vector3d& position, Eigen::Matrix3d& covariance) {
  const models::UsblFixT<models::uw::kStateDim> fix(Eigen::Vector3d(
      u.z[UsblZ::transceiver_n], u.z[UsblZ::transceiver_e], u.z[UsblZ::transceiver_d]));
  filter::State<models::uw::kStateDim> at = filter::State<models::uw::kStateDim>::Zero();
  at.head<3>() = Eigen::Vector3d(u.z[UsblZ::n], u.z[UsblZ::e], u.z[UsblZ::d]);
  position = at.head<3>();
  covariance = fix.covariance(at, sigma);  // R depends on the position alone
}

}  // namespace

// One fix cannot be told from an outlier (a 1-2 % wrong detection is metres off), so the
// filter starts from the latest fix only when the one before agrees with it: their
// difference, less the displacement the latest DVL velocity gives over the interval (held
// attitude), inside the chi-square gate of R_1 + R_2 plus the velocity's uncertainty over
// the interval.
bool usbl_initial_position(const UnderwaterStart& start, Eigen::Vector3d& position,
                           Eigen::Matrix3d& covariance) {
  const int u = start.settings.first(SensorKind::Usbl);
  if (u < 0) return false;
  const UnderwaterSample& latest = start.latest[u];
  const UnderwaterSample& previous = start.previous[u];
  if (!latest.valid || !previous.valid || start.now - latest.utime > start.window) return false;
  const filter::Covariance<3>& sigma =
      start.settings.sensors[static_cast<std::size_t>(u)].noise_of<3>().base();
  Eigen::Vector3d before;
  Eigen::Matrix3d before_covariance;
  fix_of(latest, sigma, position, covariance);
  fix_of(previous, sigma, before, before_covariance);

  const double dt = to_seconds(latest.utime - previous.utime);
  if (!(dt > 0.0) || dt > 3.0) return false;
  Eigen::Vector3d moved = Eigen::Vector3d::Zero();
  double velocity_sigma = start.velocity_sigma;
  const UnderwaterSample* dvl = start.latest_of(SensorKind::Velocity);
  if (dvl != nullptr && dvl->valid && latest.utime - dvl->utime <= start.window) {
    const Eigen::Vector3d v = velocity_of(dvl->z);
    moved = start.rotation * v * dt;
    const auto& dvl_noise = start.settings.first_entry(SensorKind::Velocity)->noise_of<3>();
    velocity_sigma = std::sqrt(dvl_noise.covariance(v.norm()).diagonal().maxCoeff());
  }
  const Eigen::Vector3d d = position - before - moved;
  const Eigen::Matrix3d S = covariance + before_covariance +
                            Eigen::Matrix3d::Identity() * (velocity_sigma * velocity_sigma * dt * dt);
  return start.gate3.accepts(d.dot(S.ldlt().solve(d)));
}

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

// The LRF's observations of point landmarks: one measurement per observation of a scan,
// id = landmark id (-1: unknown, to be associated). The indoor model's builder reads its
// keys (indoor_estimator.cpp).
#include <cmath>
#include <cstdint>

#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/lrf_scan_t.hpp"

namespace kfloc::estimator::kinds {
namespace {

// The observation count comes from the sender: before LCM allocates that many, it must fit
// the bytes (fingerprint 8, utime 8, seq 8, count 4, then 4 + 8 + 8 per observation), or a
// 28-byte message could claim a gigabyte.
bool lrf_count_fits(const void* data, int size) {
  constexpr int kHeader = 28, kObservation = 20;
  if (size < kHeader) return false;
  const auto* b = static_cast<const unsigned char*>(data);
  const std::int32_t n = static_cast<std::int32_t>((std::uint32_t{b[24]} << 24) |
                                                   (std::uint32_t{b[25]} << 16) |
                                                   (std::uint32_t{b[26]} << 8) | b[27]);
  return n >= 0 && n <= (size - kHeader) / kObservation;
}

Decoded decode_lrf(const SensorSpec&, const void* data, int size, Measurement& m,
                   DecodedMessage& out) {
  lrf_scan_t msg{};
  if (!lrf_count_fits(data, size) || !decode_stamped(data, size, msg, m)) {
    return Decoded::Malformed;
  }
  int part = 0;
  for (const auto& obs : msg.observations) {
    Measurement& o = out.parts.emplace_back(m);
    o.id = obs.landmark_id;
    o.part = part++;
    o.z[LandmarkZ::range] = obs.range;
    o.z[LandmarkZ::bearing] = obs.bearing;
  }
  return Decoded::Ok;
}

constexpr double kPi = M_PI;

}  // namespace

const SensorKindInfo& landmark() {
  // range (m), bearing (rad)
  static constexpr SensorKindInfo row{SensorKind::Landmark, "landmark", "indoor", 2,
                                      {{0.0, -2 * kPi}, {500.0, 2 * kPi}}, decode_lrf, nullptr, {}};
  return row;
}

}  // namespace kfloc::estimator::kinds

#pragma once
// The estimator's sensor kinds: the one list of them, and the layout of each kind's
// Measurement::z. Everything else about a kind (its name, dimension, limits, decoder and
// configuration keys) is its row, defined with its decoder and its update in
// estimator/src/kinds/<name>.cpp and looked up with kind_info() (sensor_kind_info.hpp). Adding
// a kind: its line in the list, its z layout below, and its file in src/kinds/
// (docs/adding-a-sensor.md).

#include <cstddef>
#include <cstdint>

namespace kfloc::estimator {

// X(Enumerator, row, fusion): the kind; the function kinds::<row>() (src/kinds/<row>.cpp)
// that gives its row; and what its file does for the underwater fuser (underwater_fuser.hpp):
// `aids` (its update kinds::<row>_update is there), `aids_starts` (and a first position from
// its samples, kinds::<row>_initial_position), or `fuser` for what a fuser does itself (the
// AHRS attitude, the underwater process model's input; the indoor robot's two kinds,
// indoor_fuser.hpp). The enum, the count and the tables are generated from this one list,
// so they cannot disagree; a kind without its row or update fails to link.
#define KFLOC_ESTIMATOR_SENSOR_KINDS(X)                                                      \
  X(Attitude, attitude, fuser)     /* AHRS attitude: an input to the underwater model */     \
  X(Velocity, velocity, aids)      /* DVL body velocity */                                   \
  X(Depth, depth, aids)            /* pressure depth */                                      \
  X(Range, range, aids_starts)     /* acoustic range to beacon `id` */                       \
  X(Usbl, usbl, aids_starts)       /* USBL position fix, and the transceiver it is from */   \
  X(Odometry, odometry, fuser)     /* wheel odometry: the indoor motion input */             \
  X(Landmark, landmark, fuser)     /* LRF range and bearing to landmark `id` (-1: to find) */

enum class SensorKind : std::uint8_t {
#define KFLOC_SENSOR_KIND_ENUMERATOR(kind, row, fusion) kind,
  KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_SENSOR_KIND_ENUMERATOR)
#undef KFLOC_SENSOR_KIND_ENUMERATOR
};

#define KFLOC_SENSOR_KIND_ONE(kind, row, fusion) +1
inline constexpr std::size_t kSensorKindCount =
    0 KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_SENSOR_KIND_ONE);
#undef KFLOC_SENSOR_KIND_ONE

struct SensorKindInfo;
namespace kinds {
#define KFLOC_SENSOR_KIND_ROW(kind, row, fusion) const SensorKindInfo& row();
KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_SENSOR_KIND_ROW)
#undef KFLOC_SENSOR_KIND_ROW
}  // namespace kinds

// The kind's name (its `type` in the estimator section).
const char* to_string(SensorKind kind);

// What each component of Measurement::z holds, per kind: the decoders (src/kinds/) write
// them and the fusers read them by these names, so the layout is stated once.
struct AttitudeZ { enum : std::size_t { roll, pitch, yaw, p, q, r }; };    // rad, rad/s
struct VelocityZ { enum : std::size_t { u, v, w }; };                      // body, m/s
struct DepthZ { enum : std::size_t { depth }; };                           // m, down
struct RangeZ { enum : std::size_t { range }; };                           // m
struct UsblZ {  // NED, m
  enum : std::size_t { n, e, d, transceiver_n, transceiver_e, transceiver_d };
};
struct OdometryZ { enum : std::size_t { velocity, yaw_rate, delta_left, delta_right }; };
struct LandmarkZ { enum : std::size_t { range, bearing }; };               // m, rad

}  // namespace kfloc::estimator

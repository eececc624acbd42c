#pragma once
// The kinds of simulated sensor, one row each: everything the scenario layer knows about a
// kind (its name, its channels, which of them are angles, whether it is acoustic). What the
// sensors layer adds (the clean model and the message) is the kind's file
// sensors/src/kinds/<name>.cpp; adding a kind is a line in the list, a row in the table and
// that file (docs/adding-a-sensor.md).

#include <array>
#include <cstddef>
#include <string_view>

namespace kfloc::scenario {

// X(name): the kind. The enum and the sensors layer's table of models are generated from
// this one list, in this order; a kind without its file in sensors/src/kinds/ fails to link.
#define KFLOC_SCENARIO_SENSOR_KINDS(X) X(dvl) X(ahrs) X(depth) X(range) X(usbl) X(odometry) X(lrf)

enum class SensorKind {
#define KFLOC_SCENARIO_SENSOR_KIND_ENUMERATOR(name) name,
  KFLOC_SCENARIO_SENSOR_KINDS(KFLOC_SCENARIO_SENSOR_KIND_ENUMERATOR)
#undef KFLOC_SCENARIO_SENSOR_KIND_ENUMERATOR
};

#define KFLOC_SCENARIO_SENSOR_KIND_ONE(name) +1
inline constexpr std::size_t kSensorKindCount =
    0 KFLOC_SCENARIO_SENSOR_KINDS(KFLOC_SCENARIO_SENSOR_KIND_ONE);
#undef KFLOC_SCENARIO_SENSOR_KIND_ONE

inline constexpr std::size_t kMaxChannels = 6;

// A station a kind measures from, placed by the scenario: its section and the key of its
// position in it (`usbl: {transceiver: [n, e, d]}`, world NED, m).
struct Station {
  std::string_view section;  // empty: the kind has no station
  std::string_view position;
};

struct SensorKindRow {
  SensorKind kind;
  std::string_view name;  // the sensor's name (with `numbered`: its prefix)
  int channels;           // per measurement; for the LRF per observation
  std::array<std::string_view, kMaxChannels> channel_names;
  // Angle channels are wrapped to (-pi, pi] after the noise is added.
  std::array<bool, kMaxChannels> angles;
  // One sensor per beacon, named <name><id> (range1, range2, ...), measured from it.
  bool numbered;
  // Acoustic: the slant range / sound_speed may add to the latency (`time_of_flight`, on by
  // default).
  bool time_of_flight;
  bool indoor;  // a sensor of the indoor robot (its own keys: indoor_sensor_params.hpp)
  // Measured from a station: the sensor exists only in a scenario that places it.
  Station station;
};

// In the order of the list above.
inline constexpr std::array<SensorKindRow, kSensorKindCount> kSensorKinds{{
    {SensorKind::dvl, "dvl", 3, {"u", "v", "w"}, {}, false, false, false, {}},
    {SensorKind::ahrs, "ahrs", 6, {"roll", "pitch", "yaw", "p", "q", "r"},
     {true, true, true}, false, false, false, {}},
    {SensorKind::depth, "depth", 1, {"depth"}, {}, false, false, false, {}},
    {SensorKind::range, "range", 1, {"range"}, {}, true, true, false, {}},
    // A ship on station with a USBL transceiver: the vehicle's fix measured from its head.
    {SensorKind::usbl, "usbl", 3, {"range", "azimuth", "elevation"}, {false, true, true},
     false, true, false, {"usbl", "transceiver"}},
    {SensorKind::odometry, "odometry", 2, {"left", "right"}, {}, false, false, true, {}},
    {SensorKind::lrf, "lrf", 2, {"range", "bearing"}, {false, true}, false, false, true, {}},
}};

constexpr const SensorKindRow& kind_row(SensorKind kind) {
  return kSensorKinds[static_cast<std::size_t>(kind)];
}

namespace detail {
// Each row sits at its kind's index and carries the kind's name from the list.
constexpr bool rows_follow_the_list() {
  constexpr std::string_view names[] = {
#define KFLOC_SCENARIO_SENSOR_KIND_NAME(name) #name,
      KFLOC_SCENARIO_SENSOR_KINDS(KFLOC_SCENARIO_SENSOR_KIND_NAME)
#undef KFLOC_SCENARIO_SENSOR_KIND_NAME
  };
  for (std::size_t i = 0; i < kSensorKindCount; ++i) {
    const SensorKindRow& row = kSensorKinds[i];
    if (static_cast<std::size_t>(row.kind) != i || row.name != names[i]) return false;
    if (row.channels < 1 || static_cast<std::size_t>(row.channels) > kMaxChannels) return false;
  }
  return true;
}
}  // namespace detail
static_assert(detail::rows_follow_the_list(), "kSensorKinds must follow KFLOC_SCENARIO_SENSOR_KINDS");

}  // namespace kfloc::scenario

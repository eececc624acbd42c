#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors {
namespace {

using RowFn = const SensorKindModel& (*)();
// Indexed by scenario::SensorKind: generated from the scenario's list of kinds.
constexpr RowFn kRows[] = {
#define KFLOC_SENSORS_KIND_ROW_FN(name) &kinds::name,
    KFLOC_SCENARIO_SENSOR_KINDS(KFLOC_SENSORS_KIND_ROW_FN)
#undef KFLOC_SENSORS_KIND_ROW_FN
};
static_assert(sizeof(kRows) / sizeof(kRows[0]) == scenario::kSensorKindCount);

}  // namespace

const SensorKindModel& kind_model(scenario::SensorKind kind) {
  return kRows[static_cast<std::size_t>(kind)]();
}

Eigen::VectorXd clean_measurement(scenario::SensorKind kind, const scenario::TruthState& s,
                                  const Eigen::Vector3d& anchor) {
  const auto clean = kind_model(kind).clean;
  return clean != nullptr ? clean(s, anchor) : Eigen::VectorXd();
}

}  // namespace kfloc::sensors

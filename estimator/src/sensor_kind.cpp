#include "kfloc/estimator/sensor_kind_info.hpp"

#include <cmath>
#include <stdexcept>

namespace kfloc::estimator {

namespace {

using RowFn = const SensorKindInfo& (*)();
// Indexed by SensorKind: generated from the same list as the enum.
constexpr RowFn kRows[] = {
#define KFLOC_SENSOR_KIND_ROW_FN(kind, row, fusion) &kinds::row,
    KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_SENSOR_KIND_ROW_FN)
#undef KFLOC_SENSOR_KIND_ROW_FN
};
static_assert(sizeof(kRows) / sizeof(kRows[0]) == kSensorKindCount);

}  // namespace

const SensorKindInfo& kind_info(SensorKind kind) {
  return kRows[static_cast<std::size_t>(kind)]();
}

const char* to_string(SensorKind kind) {
  return static_cast<std::size_t>(kind) < kSensorKindCount ? kind_info(kind).name : "unknown";
}

int dimension(SensorKind kind) { return kind_info(kind).dimension; }

Limits default_limits(SensorKind kind) { return kind_info(kind).limits; }

std::vector<std::string> kind_names(const std::string& model) {
  std::vector<std::string> names;
  for (const RowFn row : kRows) {
    if (model == row().model) names.emplace_back(row().name);
  }
  return names;
}

SensorKind kind_named(const std::string& name) {
  for (const RowFn row : kRows) {
    if (name == row().name) return row().kind;
  }
  throw std::invalid_argument("unknown sensor kind '" + name + "'");
}

SensorSpec read_sensor_spec(const Config& s, const std::string& name, SensorKind kind) {
  SensorSpec spec;
  spec.name = name;
  spec.kind = kind;
  spec.channel = s.get<std::string>("channel");
  spec.period = s.get_nonnegative("period", 0.0);
  if (spec.period > 3600.0) s.fail("period", "must be <= 3600 s");
  const double stale_periods = s.get_positive("stale_periods", 3.0);
  // Three periods plus the scheduling slack of a loaded computer; 1 s when the period is
  // not given.
  const double stale_default = spec.period > 0.0 ? stale_periods * spec.period + 0.05 : 1.0;
  spec.stale_timeout = s.get_positive("stale_timeout", stale_default);
  if (spec.stale_timeout > 3600.0) s.fail("stale_timeout", "must be <= 3600 s");
  spec.limits = default_limits(kind);
  if (const auto limits = s.optional_child("limits")) {
    const int n = dimension(kind);
    for (const char* key : {"min", "max"}) {
      if (!limits->has(key)) continue;
      const Eigen::VectorXd v = limits->get_vector(key, n);
      auto& out = std::string(key) == "min" ? spec.limits.min : spec.limits.max;
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) limits->fail(key, "must be finite numbers");
        out[static_cast<std::size_t>(i)] = v[i];
      }
    }
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!(spec.limits.min[k] < spec.limits.max[k])) {
        limits->fail("max", "must be above min in every component");
      }
    }
  }
  return spec;
}

bool within_limits(const SensorSpec& spec, const Measurement& m) {
  for (int i = 0; i < m.dim; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(m.z[k] >= spec.limits.min[k] && m.z[k] <= spec.limits.max[k])) return false;
  }
  return true;
}

}  // namespace kfloc::estimator

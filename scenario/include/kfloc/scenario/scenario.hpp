#pragma once
// The scenario file (config/underwater.yaml, config/indoor.yaml) that the simulator,
// every driver, the batch generator and the estimator read: run settings, the world
// (underwater: mission, beacons, sound speed; indoor: floor plan, route, robot) and the
// sensors (a preset plus per-sensor overrides). A file with a `world:` section is an
// indoor scenario, one with `mission:` an underwater one. Loading resolves the preset, so every
// sensor is complete; resolved_yaml() writes the whole scenario back with nothing left
// implicit (it loads again to the same scenario). Keys: docs/sensors.md.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kfloc/scenario/floor_plan.hpp"
#include "kfloc/scenario/kidnap.hpp"
#include "kfloc/scenario/mission.hpp"
#include "kfloc/scenario/route.hpp"
#include "kfloc/scenario/sensor_params.hpp"

namespace kfloc::scenario {

struct Beacon {
  int id = 0;                 // 1-based; its sensor is range<id>
  Eigen::Vector3d position;   // world NED, m
};

struct Scenario {
  std::string vehicle = "underwater";  // "underwater" or "indoor" (truth_t.vehicle)
  std::string name;
  std::string file;                // as given to load_scenario()
  std::uint64_t seed = 0;          // master seed: every random stream derives from it
  double duration = 600.0;         // s
  double truth_step = 0.01;        // s, simulator step
  double sound_speed = 1500.0;     // m/s
  MissionSpec mission;        // underwater
  std::vector<Beacon> beacons;     // underwater
  // By kind: the station a kind measures from (SensorKindRow::station, e.g. the USBL's
  // transceiver), where the scenario places one; a kind without it has no sensor.
  std::array<std::optional<Eigen::Vector3d>, kSensorKindCount> stations;
  FloorPlan world;            // indoor
  RouteSpec route;            // indoor
  RobotSpec robot;            // indoor
  KidnapSpec kidnap;          // indoor: the kidnapped-robot teleport (off unless `kidnap:`)
  std::string preset;              // name of the preset the sensors came from ("none")
  bool outliers = true;            // false: every outlier probability set to 0
  bool correlated = true;          // false: every correlated sigma set to 0
  std::vector<SensorParams> sensors;  // dvl, ahrs, depth, range<id> per beacon, usbl | odometry, lrf
  YAML::Node estimator;            // the estimator's section, kept verbatim
  // Every top-level section whose key starts with "estimator" (the default `estimator`
  // and experiment variants such as `estimator_ekf_fixed`), verbatim, in file order.
  std::vector<std::pair<std::string, YAML::Node>> estimator_sections;

  bool indoor() const { return vehicle == "indoor"; }

  // Throws std::invalid_argument listing the known sensors when `name` is not one.
  const SensorParams& sensor(const std::string& name) const;
  const Beacon& beacon(int id) const;
  // The fixed point a sensor measures from: a range's beacon, its kind's station (the USBL's
  // transceiver); zero for the other sensors.
  Eigen::Vector3d anchor_position(const SensorParams& sensor) const;
};

// Loads a scenario file; presets are looked up as <scenario dir>/presets/<name>.yaml.
// Throws ConfigError naming file, key and line.
Scenario load_scenario(const std::string& path);
// Parses scenario text; `origin` names it in errors, `preset_dir` holds the presets.
Scenario parse_scenario(const std::string& text, const std::string& origin,
                        const std::string& preset_dir);

// The scenario with the preset applied: every sensor complete (sensors.preset: none,
// sensors.resolved_from: <preset>), mission defaults filled in, estimator verbatim.
std::string resolved_yaml(const Scenario& scenario);

}  // namespace kfloc::scenario

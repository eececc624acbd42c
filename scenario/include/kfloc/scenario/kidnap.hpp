#pragma once
// The kidnapped robot: at simulated time `time` the indoor truth robot is picked
// up and put down elsewhere, its position moved by `offset` (world frame, m) and its heading
// turned by `rotation` (rad). The wheels do not see it (the odometry integrates the wheel
// speeds, which the teleport does not change), so only the LRF tells the estimator. After
// the teleport the robot drives on to its current waypoint from where it was put down.
//
//   kidnap: {enabled: false, time: 100.0, offset: [10.0, 0.0], rotation_deg: 90.0}
//
// The section is optional (absent: no kidnapping); when present every key is required.

#include <yaml-cpp/yaml.h>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/geometry2d.hpp"

namespace kfloc::scenario {

struct KidnapSpec {
  bool enabled = false;
  double time = 0.0;             // s of simulated time (truth utime), >= 0
  Vec2 offset = Vec2::Zero();    // m, world frame
  double rotation = 0.0;         // rad, added to the heading
};

KidnapSpec read_kidnap(const Config& kidnap);
YAML::Node kidnap_to_yaml(const KidnapSpec& kidnap);

}  // namespace kfloc::scenario

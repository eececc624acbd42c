#include "kfloc/scenario/make_truth_world.hpp"

#include "kfloc/scenario/diff_drive_robot.hpp"
#include "kfloc/scenario/underwater_vehicle.hpp"

namespace kfloc::scenario {

std::unique_ptr<TruthWorld> make_truth_world(const Scenario& s) {
  if (s.indoor()) return std::make_unique<DiffDriveRobot>(s.route, s.robot, s.truth_step, s.kidnap);
  return std::make_unique<UnderwaterVehicle>(s.mission, s.truth_step);
}

}  // namespace kfloc::scenario

#include "kfloc/sensors/make_truth_world.hpp"

#include "kfloc/sim/diff_drive_robot.hpp"
#include "kfloc/sim/underwater_vehicle.hpp"

namespace kfloc::sensors {

std::unique_ptr<sim::TruthWorld> make_truth_world(const Scenario& s) {
  if (s.indoor()) return std::make_unique<sim::DiffDriveRobot>(s.route, s.robot, s.truth_step);
  return std::make_unique<sim::UnderwaterVehicle>(s.mission, s.truth_step);
}

}  // namespace kfloc::sensors

#pragma once
// Indoor models: differential-drive motion with odometry as input, LRF range-bearing to known
// landmarks, nearest-neighbour association. See docs/models.md, "Indoor robot".
#include "kfloc/models/indoor_association.hpp"
#include "kfloc/models/indoor_landmark.hpp"
#include "kfloc/models/indoor_motion.hpp"

#pragma once
// Underwater models: process (position NED + body velocity, attitude as input), DVL, depth,
// range to a beacon, and trilateration for initialisation. See docs/models.md.
#include "kfloc/models/rotation.hpp"
#include "kfloc/models/trilateration.hpp"
#include "kfloc/models/underwater_measurements.hpp"
#include "kfloc/models/underwater_process.hpp"

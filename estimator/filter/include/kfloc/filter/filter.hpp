#pragma once
// Umbrella header of the filter core: Ekf, Ukf, models' concepts, noise policy, gating.
#include "kfloc/filter/angles.hpp"
#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/filter/model_base.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"
#include "kfloc/filter/ukf.hpp"
#include "kfloc/filter/unscented.hpp"

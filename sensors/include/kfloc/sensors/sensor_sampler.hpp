#pragma once
// One simulated sensor end to end, without any I/O: fed the truth stream in time order,
// it produces the sensor's measurements at its own jittered instants (SampleClock), each
// from the last truth sample propagated to the instant (TruthBuffer), through the sensor
// model and the NoiseChannel, with its latency. The live driver process and the batch
// generator both run this class, so a live run and a batch log carry the same values
// for the same seed (the instant i of a sensor does not depend on when a process joined).
// The value at an instant comes from the sensor's MeasurementSource.

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/measurement.hpp"
#include "kfloc/sensors/measurement_source.hpp"
#include "kfloc/sensors/sample_clock.hpp"
#include "kfloc/sensors/truth_buffer.hpp"

namespace kfloc::sensors {

struct SamplerCounters {
  std::int64_t instants = 0;     // sample instants passed
  std::int64_t produced = 0;     // measurements handed out
  std::int64_t dropped = 0;      // dropouts (not published)
  std::int64_t no_truth = 0;     // instants without a usable truth state (a gap in the
                                 // stream after the first truth)
  std::int64_t before_start = 0;  // instants before the first truth this process received:
                                  // a driver started (or restarted) late; not handed out
  std::int64_t truth_rejected = 0;  // truth samples not newer than the last, or non-finite
};

class SensorSampler {
 public:
  SensorSampler(const scenario::Scenario& scenario, const std::string& sensor_name);

  // Feeds one truth sample; appends one Measurement per sample instant now resolved
  // (instant <= truth.utime), each with its outcome: only Measured ones are published,
  // every one is annotated. Instants before the first truth are not this process's: they
  // advance the random streams (so that instant i is the same whenever the process joined)
  // but are not handed out, else a driver restarted an hour into a run would annotate
  // every instant of that hour in one burst. Non-finite or out-of-order truth is counted
  // and ignored.
  void push_truth(const scenario::TruthState& truth, std::vector<Measurement>& out);

  const scenario::SensorParams& params() const { return params_; }
  const SamplerCounters& counters() const { return counters_; }
  // Next sample instant not yet resolved, us.
  Utime next_instant() const { return next_instant_; }

 private:
  void advance_clock();

  scenario::SensorParams params_;
  double sound_speed_;
  SampleClock clock_;
  TruthBuffer truth_;
  std::unique_ptr<MeasurementSource> source_;
  double next_instant_s_ = 0.0;
  Utime next_instant_ = 0;
  Utime first_truth_ = -1;  // utime of the first accepted truth, -1: none yet
  SamplerCounters counters_;
};

}  // namespace kfloc::sensors

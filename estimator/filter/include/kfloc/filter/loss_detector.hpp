#pragma once
// Detects a lost track from the innovation statistics of whole scans (docs/models.md,
// "Loss of track and relocalisation"). A scan of a landmark sensor reports how many of its
// observations were candidates for an update (associated by id, or eligible for nearest-
// neighbour association) and how many of them the chi-square gate let through:
//
//   a scan with at least `min_observations` candidates is BAD when fewer than
//   `min_fused_fraction` of them were fused, GOOD otherwise; a scan with fewer candidates
//   says nothing (too little evidence either way: a corner with one landmark in view).
//   The track is LOST after `scans` bad scans in a row (neutral scans do not break the run,
//   a good one resets it).
//
// While the track is held, about 95 % of a scan's candidates pass a 0.999 gate (the misses
// are false detections and the gate's own 0.1 %), so a bad scan is rare and `scans` of them
// in a row rarer still (config/indoor.yaml: 3 candidates, half fused, 5 scans = 1 s at 5 Hz).
// After a kidnapping every candidate fails the gate and the rule fires after `scans` scans.
//
// Fixed size, no allocation, no I/O: a plain value that fuser snapshots copy.

namespace kfloc::filter {

struct LossDetectorParams {
  int min_observations = 3;         // candidates a scan needs to count
  double min_fused_fraction = 0.5;  // below it a counted scan is bad
  int scans = 5;                    // bad scans in a row: lost
};

class LossDetector {
 public:
  LossDetector() = default;
  explicit LossDetector(LossDetectorParams params) : params_(params) {}

  const LossDetectorParams& params() const { return params_; }

  enum class Verdict { Neutral, Good, Bad };

  // One finished scan: `candidates` observations that could update the filter, `fused` of
  // them did. Returns what the scan said; lost() tells whether the run is long enough.
  Verdict scan(int candidates, int fused) {
    if (candidates < params_.min_observations || candidates <= 0) return Verdict::Neutral;
    if (static_cast<double>(fused) < params_.min_fused_fraction * candidates) {
      if (bad_run_ < params_.scans) ++bad_run_;
      return Verdict::Bad;
    }
    bad_run_ = 0;
    return Verdict::Good;
  }

  bool lost() const { return bad_run_ >= params_.scans; }
  int bad_run() const { return bad_run_; }
  void reset() { bad_run_ = 0; }

 private:
  LossDetectorParams params_;
  int bad_run_ = 0;
};

}  // namespace kfloc::filter

#pragma once
// Whether an estimator holds its track (docs/models.md, "Loss of track and
// relocalisation"): TRACKING while its updates are accepted, LOST once the loss detector has
// fired (or at start-up without an initial pose) until a relocalisation is accepted,
// RELOCALISING from the re-initialisation at a relocalised pose until enough scans agree
// with it. Models without relocalisation are always TRACKING. STATUS_<name> reports it in
// `health` (HEALTH_LOST, HEALTH_RELOCALISING; TRACKING is INITIALIZING, OK or DEGRADED).

#include <cstdint>

namespace kfloc::estimator {

enum class TrackState : std::uint8_t { Tracking, Lost, Relocalising };

inline const char* to_string(TrackState s) {
  switch (s) {
    case TrackState::Tracking: return "tracking";
    case TrackState::Lost: return "lost";
    case TrackState::Relocalising: return "relocalising";
  }
  return "?";
}

}  // namespace kfloc::estimator

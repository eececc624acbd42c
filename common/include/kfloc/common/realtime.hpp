#pragma once
// Real-time options for a robot computer: SCHED_FIFO priority, CPU affinity, locked memory.
// Each is best effort: where the system does not permit it (no CAP_SYS_NICE, RLIMIT_MEMLOCK)
// the process warns clearly and goes on.

#include <string>
#include <vector>

namespace kfloc {

struct RealtimeOptions {
  int priority = 0;        // SCHED_FIFO priority 1..99; 0 leaves the scheduler alone
  std::vector<int> cpus;   // CPUs to pin to; empty leaves affinity alone
  bool lock_memory = false;
};

// Applies the options; returns the warnings (empty when everything was applied).
std::vector<std::string> apply_realtime(const RealtimeOptions& options);

}  // namespace kfloc

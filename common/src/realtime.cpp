#include "kfloc/common/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace kfloc {

std::vector<std::string> apply_realtime(const RealtimeOptions& options) {
  std::vector<std::string> warnings;
  if (options.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings.push_back(std::string("--mlock: mlockall failed (") + std::strerror(errno) +
                       "): raise RLIMIT_MEMLOCK (ulimit -l) or grant CAP_IPC_LOCK");
  }
  if (!options.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : options.cpus) CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) {
      warnings.push_back(std::string("--cpu: sched_setaffinity failed (") + std::strerror(errno) +
                         "): is the CPU online and allowed by the cgroup?");
    }
  }
  if (options.priority > 0) {
    sched_param param{};
    param.sched_priority = options.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      warnings.push_back(std::string("--rt-priority: SCHED_FIFO failed (") +
                         std::strerror(errno) +
                         "): needs CAP_SYS_NICE or an rtprio limit (/etc/security/limits.conf)");
    }
  }
  return warnings;
}

}  // namespace kfloc

// kfloc-logger: records every LCM channel into an lcm-log, as lcm-logger does, without
// lcm-logger's silent loss under load (kfloc/common/lcm_recorder.hpp, docs/launch.md).
#include <spdlog/spdlog.h>

#include <vector>

#include "kfloc/common/clock.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/common/lcm_recorder.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/realtime.hpp"
#include "kfloc/common/shutdown.hpp"

namespace {

void log_counts(const char* what, const kfloc::LcmRecorder& r) {
  const auto& c = r.counts();
  spdlog::info("{}: {} events, {:.1f} MB, queue high-water {} of {}", what, c.events,
               static_cast<double>(c.bytes) / 1e6, c.queue_high_water, r.options().queue_capacity);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kfloc-logger: records every LCM channel into an lcm-log"};
  kfloc::ProcessOptions common;
  kfloc::add_process_options(app, common);
  kfloc::RecorderOptions options;
  std::vector<std::string> skip;
  double summary_s = 10.0;
  kfloc::RealtimeOptions rt;
  app.add_option("file", options.path, "the lcm-log to write (overwritten)")->required();
  app.add_option("--channel", options.channels, "channels to record (regex)")->capture_default_str();
  app.add_option("--skip", skip, "a channel never recorded (repeatable; default LCM_SELF_TEST)");
  app.add_option("--queue-capacity", options.queue_capacity,
                 "messages LCM may queue while the file is written (<= 0: no bound)")
      ->capture_default_str();
  app.add_option("--flush-interval", options.flush_interval_s, "write to the file every S s")
      ->capture_default_str()->check(CLI::Range(0.0, 60.0));
  app.add_option("--summary-interval", summary_s, "log the counts every S s (0: at the end only)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", rt.priority, "SCHED_FIFO priority 1..99 (0: off)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", rt.cpus, "pin to these CPUs (repeatable)");

  return kfloc::run_process("kfloc-logger", app, common, argc, argv, [&] {
    if (!skip.empty()) options.skip = {skip.begin(), skip.end()};
    auto lcm = kfloc::open_lcm(common.lcm_url);
    kfloc::LcmRecorder recorder(*lcm, options);
    for (const auto& warning : kfloc::apply_realtime(rt)) spdlog::warn("{}", warning);
    spdlog::info("recording {} into {}", options.channels, options.path);
    kfloc::Utime last_summary = kfloc::monotonic_utime();
    bool warned_full = false;
    while (!kfloc::shutdown_requested()) {
      if (!kfloc::handle_for(*lcm, 50)) {
        if (kfloc::shutdown_requested()) break;
        spdlog::error("LCM receive failed");
        return kfloc::kExitFailure;
      }
      const kfloc::Utime now = kfloc::monotonic_utime();
      recorder.poll(now);
      if (recorder.queue_was_full() && !warned_full) {
        warned_full = true;
        spdlog::warn("LCM's receive queue reached its capacity ({} messages): messages may "
                     "have been dropped (raise --queue-capacity)", options.queue_capacity);
      }
      if (summary_s > 0 && now - last_summary >= static_cast<kfloc::Utime>(summary_s * 1e6)) {
        last_summary = now;
        log_counts("summary", recorder);
      }
    }
    // What LCM still holds was received before the stop: write it too.
    while (lcm->handleTimeout(0) > 0) {
    }
    recorder.close();
    log_counts("stopped", recorder);
    if (recorder.queue_was_full()) {
      spdlog::warn("the receive queue was full at least once: the log may lack messages");
    }
    return kfloc::kExitOk;
  });
}

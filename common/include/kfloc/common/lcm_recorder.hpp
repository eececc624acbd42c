#pragma once
// Records LCM traffic into an lcm-log (kfloc-logger). It exists because lcm-logger loses
// messages under load without saying so: liblcm queues at most 30 received messages per
// subscription (lcm.c, default_max_num_queued_messages) and its receive thread drops every
// message that finds the queue full (lcm_try_enqueue_message), before any counter or socket
// statistic sees it, and lcm-logger has no option to change that. The recorder subscribes
// with a queue of `queue_capacity` messages (liblcm's receive thread keeps draining the
// socket into its growing ring buffer while the file is written), writes through LogWriter
// (the bytes lcm-logger writes), and reports the queue's high-water mark so that a
// full queue, the one place where it could still lose, is seen (docs/launch.md, "Logging").

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <set>
#include <string>

#include "kfloc/common/log_writer.hpp"

namespace kfloc {

struct RecorderOptions {
  std::string path;                                // the lcm-log to create (truncated)
  std::string channels = ".*";                     // regex, as lcm_subscribe takes it
  std::set<std::string> skip = {"LCM_SELF_TEST"};  // channels never written
  // Messages liblcm may queue for the recorder (lcm-logger: LCM's default, 30); <= 0: no bound.
  int queue_capacity = 100000;
  double flush_interval_s = 0.1;  // written to the file at least this often (wall s)
};

struct RecorderCounts {
  std::int64_t events = 0;  // written
  std::int64_t bytes = 0;   // payload bytes written
  std::int64_t skipped = 0; // on a skipped channel
  int queue_high_water = 0; // most messages waiting in liblcm's queue behind one being written
};

class LcmRecorder {
 public:
  // Subscribes on `lcm` and creates the log; throws LogError (Io) when it cannot.
  LcmRecorder(lcm::LCM& lcm, RecorderOptions options);
  ~LcmRecorder();
  LcmRecorder(const LcmRecorder&) = delete;
  LcmRecorder& operator=(const LcmRecorder&) = delete;

  // Writes what is buffered when flush_interval_s has passed since the last write (call it
  // from the loop that handles LCM; `now` is a monotonic time in us).
  void poll(std::int64_t now);
  // Writes everything and closes the log; throws LogError (Io) when the log is incomplete.
  void close();

  const RecorderCounts& counts() const { return counts_; }
  // The queue reached its capacity: liblcm may have dropped messages (false when unbounded).
  bool queue_was_full() const;
  const RecorderOptions& options() const { return options_; }

 private:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& lcm_;
  RecorderOptions options_;
  LogWriter writer_;
  lcm::Subscription* subscription_ = nullptr;
  RecorderCounts counts_;
  std::int64_t last_flush_ = 0;
};

}  // namespace kfloc

#include "kfloc/common/shutdown.hpp"

#include <atomic>
#include <csignal>

namespace kfloc {
namespace {
std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal-safe flag needed");

extern "C" void on_shutdown_signal(int signo) {
  g_signal.store(signo);
  g_requested.store(true);
}
}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_shutdown_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR so loops notice
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_requested.load(); }
void request_shutdown() { g_requested.store(true); }
int shutdown_signal() { return g_signal.load(); }

}  // namespace kfloc

#pragma once
// SIGINT / SIGTERM handling: the handler only sets a flag; main loops poll it and
// leave cleanly (flush logs, close LCM) instead of dying mid-write.

namespace kfloc {

// Installs the handlers (idempotent).
void install_shutdown_handlers();
// True once SIGINT or SIGTERM has arrived (or request_shutdown() was called).
bool shutdown_requested();
void request_shutdown();
// The signal that asked for shutdown, 0 if none.
int shutdown_signal();

}  // namespace kfloc

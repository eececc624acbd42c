#pragma once
// spdlog set-up: every process logs to stderr under its own name.

#include <spdlog/spdlog.h>

#include <string>

namespace kfloc {

// Makes a colour stderr logger called `process_name` the default logger.
// `level` is one of trace, debug, info, warn, error, critical, off.
void setup_logging(const std::string& process_name, const std::string& level = "info");

}  // namespace kfloc

#pragma once
// The frame every kfloc executable shares: CLI11 options common to all processes
// (--lcm-url, --log-level), logging under the process' own name, shutdown handlers,
// and one place that turns exceptions into a logged error and a non-zero exit code.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace kfloc {

struct ProcessOptions {
  std::string lcm_url;  // empty: LCM's default (LCM_DEFAULT_URL or udpm://239.255.76.67:7667)
  std::string log_level = "info";
};

// Adds --lcm-url and --log-level to `app`.
void add_process_options(CLI::App& app, ProcessOptions& options);

// Parses the command line, sets up logging as `name` and the shutdown handlers, then
// runs `body`. Returns the process exit code: body's, 0 for --help, 1 on bad arguments
// and on any exception (after logging it), 130/143 style codes are not used: a clean
// shutdown on SIGINT/SIGTERM is a success.
int run_process(const std::string& name, CLI::App& app, ProcessOptions& options, int argc,
                char** argv, const std::function<int()>& body);

}  // namespace kfloc

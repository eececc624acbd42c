#pragma once
// The frame every kfloc executable shares: CLI11 options common to all processes
// (--lcm-url, --log-level), logging under the process' own name, shutdown handlers,
// and one place that turns exceptions into a logged error and a non-zero exit code.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace kfloc {

// One exit-code convention for every kfloc program (C++ and Python): 0 success (also a
// clean stop on SIGINT/SIGTERM), 1 a failure at run time, 2 bad usage or configuration
// (the launcher does not restart a process that exits 2 at start-up).
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

struct ProcessOptions {
  std::string lcm_url;  // empty: $LCM_DEFAULT_URL, else kDefaultLcmUrl (lcm_io.hpp)
  std::string log_level = "info";
};

// Adds --log-level to `app`, and --lcm-url to a process that talks LCM (`uses_lcm`; the
// log tools read and write files only, and offer no option they would ignore).
void add_process_options(CLI::App& app, ProcessOptions& options, bool uses_lcm = true);

// Parses the command line, sets up logging as `name` and the shutdown handlers, then
// runs `body`. Returns the process exit code: body's, 0 for --help, kExitUsage for bad
// arguments and a ConfigError, kExitFailure for any other exception (after logging it);
// 130/143 style codes are not used: a clean shutdown on SIGINT/SIGTERM is a success.
int run_process(const std::string& name, CLI::App& app, ProcessOptions& options, int argc,
                char** argv, const std::function<int()>& body);

}  // namespace kfloc

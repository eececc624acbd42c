#include "kfloc/common/process.hpp"

#include <exception>

#include "kfloc/common/config.hpp"
#include "kfloc/common/logging.hpp"
#include "kfloc/common/shutdown.hpp"

namespace kfloc {

void add_process_options(CLI::App& app, ProcessOptions& options, bool uses_lcm) {
  app.set_version_flag("--version", std::string("kfloc ") + KFLOC_VERSION);
  if (uses_lcm) {
    app.add_option("--lcm-url", options.lcm_url,
                   "LCM provider URL (default: $LCM_DEFAULT_URL, else LCM's udpm default with a "
                   "4 MiB receive buffer)");
  }
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

int run_process(const std::string& name, CLI::App& app, ProcessOptions& options, int argc,
                char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, or the error with a usage hint
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    setup_logging(name, options.log_level);
    install_shutdown_handlers();
    const int code = body();
    spdlog::default_logger()->flush();
    return code;
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    spdlog::default_logger()->flush();
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    spdlog::default_logger()->flush();
    return 1;
  }
}

}  // namespace kfloc

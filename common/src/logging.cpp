#include "kfloc/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>

namespace kfloc {

void setup_logging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::get(process_name);
  if (!logger) logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] %^%l%$ %v");
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level + "'");
  }
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

}  // namespace kfloc

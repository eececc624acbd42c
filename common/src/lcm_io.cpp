#include "kfloc/common/lcm_io.hpp"

#include <cstdlib>
#include <stdexcept>

namespace kfloc {

std::unique_ptr<lcm::LCM> open_lcm(const std::string& requested) {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  const std::string url =
      !requested.empty() ? requested : (env != nullptr && *env != '\0' ? env : kDefaultLcmUrl);
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (!lcm->good()) {
    throw std::runtime_error("cannot open LCM provider '" + (url.empty() ? "default" : url) +
                             "' (for udpm, is multicast routed? see README)");
  }
  return lcm;
}

lcm::Subscription* with_queue_capacity(lcm::Subscription* subscription, int capacity) {
  if (subscription != nullptr) subscription->setQueueCapacity(capacity);
  return subscription;
}

bool handle_for(lcm::LCM& lcm, int timeout_ms) { return lcm.handleTimeout(timeout_ms) >= 0; }

}  // namespace kfloc

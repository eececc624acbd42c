// The model registry: `estimator.model` in the scenario picks the vehicle model.
#include "kfloc/estimator/model_registry.hpp"

namespace kfloc::estimator {

std::unique_ptr<EstimatorCore> make_estimator(const Config& scenario, const std::string& algorithm,
                                              const std::string& section_name) {
  const Config section = scenario.child(section_name);
  const std::string model = section.get_choice("model", {"underwater", "indoor"});
  section.get<std::string>("tuned_for", "");  // read by choose_estimator_section (a known key)
  if (model == "underwater") return make_underwater_estimator(scenario, section, algorithm);
  if (model == "indoor") return make_indoor_estimator(scenario, section, algorithm);
  section.fail("model", "has no estimator");
}

}  // namespace kfloc::estimator

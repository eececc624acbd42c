// No heap allocation on the indoor estimator's path across a loss of track and its
// relocalisation: the scan bookkeeping, the loss rule, the relocaliser's search (its tables
// are allocated at construction) and the re-initialisation. The allocation counter
// (tests/support) replaces operator new and malloc in this binary.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "indoor_synthetic.hpp"
#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/filter/angles.hpp"

namespace kfloc::estimator {
namespace {

class RelocalisationAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(RelocalisationAllocation, KidnappedAndRelocalisedWithoutAllocating) {
  for (const bool known_ids : {true, false}) {
    testing::IndoorOptions opt;
    opt.known_ids = known_ids;
    opt.false_rate = 0.3;
    opt.kidnap_at = 20.0;
    opt.kidnap_dx = -5.0;
    opt.kidnap_dy = 3.0;
    opt.kidnap_dtheta = 0.5 * filter::kPi;
    const auto data = testing::make_indoor_dataset(40.0, 47, opt);
    auto core = make_estimator(
        Config::parse(testing::indoor_scenario_with_relocalisation(known_ids ? "id" : "nearest"),
                      "alloc-test"),
        GetParam());
    struct Null final : RecordSink {
      void on_record(const UpdateRecord&, const Estimate*) override {}
    } sink;
    const std::size_t warm = data.measurements.size() / 4;  // 10 s
    for (std::size_t i = 0; i < warm; ++i) core->push(data.measurements[i], sink);
    const long before = kfloc::testing::allocations();
    for (std::size_t i = warm; i < data.measurements.size(); ++i) {
      core->push(data.measurements[i], sink);
    }
    EXPECT_EQ(kfloc::testing::allocations() - before, 0) << GetParam() << " ids " << known_ids;
    EXPECT_EQ(core->relocalisations(), 1) << GetParam() << " ids " << known_ids;
  }
}

INSTANTIATE_TEST_SUITE_P(BothFilters, RelocalisationAllocation, ::testing::Values("ekf", "ukf"));

}  // namespace
}  // namespace kfloc::estimator

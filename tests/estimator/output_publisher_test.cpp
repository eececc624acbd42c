// Publishing: the channels carry the instance name, each stream numbers its own messages,
// and what is encoded is what was handed over (an innovation only its first nz entries).
#include <gtest/gtest.h>

#include "fake_core.hpp"
#include "kfloc/estimator/output_publisher.hpp"
#include "node_messages.hpp"

using namespace kfloc;
using namespace kfloc::estimator;
using kfloc::estimator::testing::FakeCore;
using kfloc::estimator::testing::RecordingPublisher;
using kfloc::estimator::testing::sensor_spec;

namespace {
template <typename T>
T decoded(const kfloc::estimator::testing::Message& m) {
  T msg;
  EXPECT_EQ(msg.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size())),
            static_cast<int>(m.bytes.size()));
  return msg;
}
}  // namespace

TEST(OutputPublisher, ChannelsCarryTheNameAndEachStreamCountsItsOwnMessages) {
  FakeCore core({sensor_spec("range1", SensorKind::Range, 1.0)});
  RecordingPublisher out;
  OutputPublisher publish(out, core, "ukf_fixed");
  Estimate e;
  e.utime = 10;
  publish.estimate(e, false);
  publish.estimate(e, true);
  estimator_status_t status{};
  publish.status(status);
  EXPECT_EQ(status.seq, 0);
  EXPECT_EQ(publish.next_status_seq(), 1);
  UpdateRecord r;
  r.sensor = 0;
  r.result = FuseResult::Fused;
  publish.innovation(r);
  ASSERT_EQ(out.messages.size(), 4u);
  EXPECT_EQ(out.messages[0].channel, "EST_UKF_FIXED");
  EXPECT_EQ(out.messages[2].channel, "STATUS_UKF_FIXED");
  EXPECT_EQ(out.messages[3].channel, "INNOV_UKF_FIXED");
  EXPECT_EQ(decoded<estimate_t>(out.messages[0]).seq, 0);
  EXPECT_EQ(decoded<estimate_t>(out.messages[1]).seq, 1);
  EXPECT_TRUE(decoded<estimate_t>(out.messages[1]).after_update);
  EXPECT_EQ(decoded<estimator_status_t>(out.messages[2]).seq, 0);
}

TEST(OutputPublisher, TheEstimateAndTheInnovationCarryWhatWasHandedOver) {
  FakeCore core({sensor_spec("dvl", SensorKind::Velocity, 1.0)});
  RecordingPublisher out;
  OutputPublisher publish(out, core, "ekf");
  Estimate e;
  e.utime = 123;
  e.n = 3;
  e.x.head<3>() << 1.0, 2.0, 3.0;
  e.P(0, 1) = e.P(1, 0) = 0.5;
  e.position << 1.0, 2.0, 3.0;
  e.position_covariance(2, 2) = 0.25;
  e.attitude << 0.1, 0.2, 0.3;
  e.attitude_covariance(0, 2) = 0.01;
  publish.estimate(e, true);
  const auto est = decoded<estimate_t>(out.messages[0]);
  EXPECT_EQ(est.utime, 123);
  EXPECT_EQ(est.filter, "ekf");
  EXPECT_EQ(est.frame, "ned");
  ASSERT_EQ(est.n, 3);
  EXPECT_EQ(est.state_names[2], "z");
  EXPECT_DOUBLE_EQ(est.state[1], 2.0);
  EXPECT_DOUBLE_EQ(est.covariance[1][0], 0.5);
  EXPECT_DOUBLE_EQ(est.position_covariance[2][2], 0.25);
  EXPECT_DOUBLE_EQ(est.attitude[2], 0.3);
  EXPECT_DOUBLE_EQ(est.attitude_covariance[0][2], 0.01);

  UpdateRecord r;
  r.sensor = 0;
  r.utime = 99;
  r.result = FuseResult::RejectedGate;
  r.nz = 2;
  r.innovation << 0.1, -0.2, 9, 9, 9, 9;  // entries past nz are not the message's
  r.measurement << 1.5, 2.5, 9, 9, 9, 9;
  r.innovation_covariance.topLeftCorner<2, 2>() << 0.04, 0.01, 0.01, 0.09;
  r.nis = 20.0;
  r.gate = 9.2;
  publish.innovation(r);
  const auto innov = decoded<innovation_t>(out.messages[1]);
  EXPECT_EQ(innov.utime, 99);
  EXPECT_EQ(innov.sensor, "dvl");
  ASSERT_EQ(innov.nz, 2);
  ASSERT_EQ(innov.innovation.size(), 2u);
  EXPECT_DOUBLE_EQ(innov.innovation[1], -0.2);
  EXPECT_DOUBLE_EQ(innov.measurement[0], 1.5);
  EXPECT_DOUBLE_EQ(innov.innovation_covariance[1][0], 0.01);
  EXPECT_FALSE(innov.fused);
  EXPECT_DOUBLE_EQ(innov.nis, 20.0);
}

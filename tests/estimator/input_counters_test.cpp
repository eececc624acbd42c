// Counting: every way a message can end is counted once under its own reason, for its sensor
// and in total; the per-sensor invalid count includes the invalid inputs that have a reason of
// their own (out of range, malformed) as STATUS_<name> documents (docs/estimator-inputs.md).
#include <gtest/gtest.h>

#include "kfloc/estimator/input_counters.hpp"

using namespace kfloc::estimator;

namespace {
UpdateRecord record(int sensor, FuseResult result) {
  UpdateRecord r;
  r.sensor = sensor;
  r.result = result;
  return r;
}
}  // namespace

TEST(InputCounters, EachEngineReasonForADropCountsForItsSensorAndInTotal) {
  InputCounters c(2);
  c.dropped(1, FuseResult::Late);
  c.dropped(1, FuseResult::Future);
  c.dropped(1, FuseResult::Future);
  c.dropped(1, FuseResult::Duplicate);
  c.dropped(1, FuseResult::RejectedInvalid);
  EXPECT_EQ(c.sensor(1).late, 1);
  EXPECT_EQ(c.sensor(1).future, 2);
  EXPECT_EQ(c.sensor(1).duplicate, 1);
  EXPECT_EQ(c.sensor(1).invalid, 1);
  EXPECT_EQ(c.totals().late, 1);
  EXPECT_EQ(c.totals().future, 2);
  EXPECT_EQ(c.totals().duplicate, 1);
  EXPECT_EQ(c.totals().invalid, 1);
  EXPECT_EQ(c.sensor(0).late + c.sensor(0).future + c.sensor(0).invalid, 0);
}

TEST(InputCounters, OutOfRangeAndMalformedAreInvalidForTheSensor) {
  InputCounters c(1);
  c.out_of_range(0);
  EXPECT_EQ(c.sensor(0).invalid, 1);
  EXPECT_EQ(c.sensor(0).out_of_range, 1);
  EXPECT_EQ(c.totals().invalid, 1);
  EXPECT_EQ(c.totals().out_of_range, 1);
  c.malformed(0);  // never received as a message of the sensor, so not in `received`
  EXPECT_EQ(c.sensor(0).invalid, 2);
  EXPECT_EQ(c.sensor(0).received, 0);
  EXPECT_EQ(c.totals().malformed, 1);
  EXPECT_EQ(c.totals().invalid, 1);
}

TEST(InputCounters, WhatTheFuserMadeOfAMeasurement) {
  InputCounters c(1);
  c.processed(record(0, FuseResult::Fused));
  c.processed(record(0, FuseResult::Fused));
  c.processed(record(0, FuseResult::RejectedGate));
  c.processed(record(0, FuseResult::RejectedInvalid));  // e.g. a kind the model does not take
  c.processed(record(0, FuseResult::RejectedUnknownId));
  c.processed(record(0, FuseResult::RejectedUnknownId));
  c.processed(record(0, FuseResult::RejectedNumeric));
  c.processed(record(0, FuseResult::Input));
  c.processed(record(0, FuseResult::Initialising));
  EXPECT_EQ(c.sensor(0).fused, 2);
  EXPECT_EQ(c.sensor(0).rejected_gate, 1);
  EXPECT_EQ(c.sensor(0).invalid, 1);
  EXPECT_EQ(c.sensor(0).unknown_id, 2);
  EXPECT_EQ(c.sensor(0).numeric, 1);
  EXPECT_EQ(c.totals().fused, 2);
  EXPECT_EQ(c.totals().rejected, 1);
  EXPECT_EQ(c.totals().invalid, 1);
  EXPECT_EQ(c.totals().unknown_id, 2);
  EXPECT_EQ(c.totals().numeric, 1);
  EXPECT_EQ(to_string(c.totals()),
            "received 0 fused 2 rejected 1 late 0 future 0 duplicate 0 invalid 1 "
            "(out of range 0, malformed 0) unknown id 2 numeric 1");
}

#include <gtest/gtest.h>

#include "kfloc/common/config.hpp"

namespace kfloc {
namespace {

// Expects `fn` to throw a ConfigError whose message contains every string of `parts`.
template <typename Fn>
void expect_error(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    FAIL() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
        << "message '" << e.what() << "' lacks '" << p << "'";
  }
}

const char* kDoc =
    "scenario:\n"          // line 1
    "  name: test\n"       // line 2
    "  seed: 7\n"          // line 3
    "sensor:\n"            // line 4
    "  sigma: -0.1\n"      // line 5
    "  period: abc\n"      // line 6
    "  cov: [[1, 2], [2, 1]]\n"        // line 7, indefinite
    "  asym: [[1, 0.1], [0.2, 1]]\n"   // line 8
    "  diag: [0.1, 0.2]\n"             // line 9
    "  full: [[4, 1], [1, 9]]\n"       // line 10
    "  kind: gaussian\n";              // line 11

TEST(Config, ReadsValuesAndDefaults) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  const auto scenario = cfg.child("scenario");
  EXPECT_EQ(scenario.get<std::string>("name"), "test");
  EXPECT_EQ(scenario.get<int>("seed"), 7);
  EXPECT_DOUBLE_EQ(scenario.get<double>("speed", 2.5), 2.5);
  const auto diag = cfg.child("sensor").get_covariance("diag", 2);
  EXPECT_DOUBLE_EQ(diag(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(diag(1, 1), 0.04);
  EXPECT_DOUBLE_EQ(diag(0, 1), 0.0);
  const auto full = cfg.child("sensor").get_covariance("full", 2);
  EXPECT_DOUBLE_EQ(full(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(full(1, 1), 9.0);
}

TEST(Config, MissingKeyNamesFileKeyAndLine) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  expect_error([&] { cfg.child("scenario").get<double>("duration"); },
               {"test.yaml:2:", "missing required key 'scenario.duration'"});
}

TEST(Config, WrongTypeNamesFileKeyAndLine) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  expect_error([&] { cfg.child("sensor").get<double>("period"); },
               {"test.yaml:6:", "'sensor.period'", "wrong type"});
}

TEST(Config, NegativeStandardDeviationIsAnError) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  expect_error([&] { cfg.child("sensor").get_nonnegative("sigma"); },
               {"test.yaml:5:", "'sensor.sigma'", ">= 0"});
}

TEST(Config, CovarianceMustBeSymmetricPositiveDefinite) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  expect_error([&] { cfg.child("sensor").get_covariance("cov", 2); },
               {"test.yaml:7:", "'sensor.cov'", "positive definite"});
  expect_error([&] { cfg.child("sensor").get_covariance("asym", 2); },
               {"test.yaml:8:", "'sensor.asym'", "not symmetric"});
  expect_error([&] { cfg.child("sensor").get_covariance("diag", 3); },
               {"test.yaml:9:", "'sensor.diag'"});
}

TEST(Config, UnknownKeysAreReportedWithLines) {
  const auto cfg = Config::parse("a: 1\nsub:\n  b: 2\n  typo: 3\nextra: 4\n", "u.yaml");
  cfg.get<int>("a");
  cfg.child("sub").get<int>("b");
  expect_error([&] { cfg.finish(); },
               {"u.yaml:4: unknown key 'sub.typo'", "u.yaml:5: unknown key 'extra'"});
  cfg.ignore("extra");
  cfg.child("sub").ignore("typo");
  EXPECT_NO_THROW(cfg.finish());
}

TEST(Config, ChoiceOutsideTheSetIsAnError) {
  const auto cfg = Config::parse(kDoc, "test.yaml");
  EXPECT_EQ(cfg.child("sensor").get_choice("kind", {"gaussian", "uniform"}), "gaussian");
  expect_error([&] { cfg.child("sensor").get_choice("kind", {"uniform", "laplace"}); },
               {"test.yaml:11:", "must be one of: uniform, laplace"});
}

TEST(Config, SyntaxErrorAndMissingFile) {
  expect_error([] { Config::parse("a: [1, 2\nb: 3\n", "bad.yaml"); }, {"bad.yaml:", "syntax"});
  expect_error([] { Config::load("/nonexistent/kfloc.yaml"); },
               {"/nonexistent/kfloc.yaml", "cannot open"});
}

TEST(Config, SequenceElementsAreCheckedForUnknownKeys) {
  const auto cfg = Config::parse("items:\n  - id: 1\n  - id: 2\n    idd: 3\n", "s.yaml");
  for (const auto& item : cfg.sequence("items")) item.get<int>("id");
  expect_error([&] { cfg.finish(); }, {"s.yaml:4: unknown key 'items[1].idd'"});
}

}  // namespace
}  // namespace kfloc

namespace kfloc {
namespace {

// yaml-cpp would answer with the first of two equal keys and ignore the second: an error
// naming both lines, at any depth, in mappings inside sequences too.
TEST(Config, DuplicateKeysNameBothLines) {
  expect_error([] { Config::parse("a: 1\nb: 2\na: 3\n", "dup.yaml"); },
               {"dup.yaml:3:", "key 'a'", "given twice", "first at line 1"});
  expect_error(
      [] { Config::parse("estimator:\n  output:\n    publish_rate: 10\n    publish_rate: 1e9\n",
                         "deep.yaml"); },
      {"deep.yaml:4:", "'estimator.output.publish_rate'", "first at line 3"});
  expect_error([] { Config::parse("beacons:\n  - {id: 1, id: 2}\n", "seq.yaml"); },
               {"seq.yaml:2:", "'beacons[0].id'"});
  EXPECT_NO_THROW(Config::parse("a: {x: 1}\nb: {x: 2}\n", "fine.yaml"));
}

}  // namespace
}  // namespace kfloc

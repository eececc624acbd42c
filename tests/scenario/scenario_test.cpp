// The scenario file, the presets, overrides, the resolved YAML and config errors.
#include <gtest/gtest.h>

#include <cstdlib>

#include "kfloc/scenario/scenario.hpp"

using namespace kfloc;
using namespace kfloc::scenario;

namespace {
std::string source_dir() {
  const char* dir = std::getenv("KFLOC_SOURCE_DIR");
  return dir != nullptr ? dir : KFLOC_TEST_SOURCE_DIR;
}
std::string presets() { return source_dir() + "/config/presets"; }

const char* kMinimal = R"(scenario: {name: t, seed: 3, duration: 10.0}
mission:
  type: waypoints
  start: {position: [0.0, 0.0, 1.0]}
  waypoints: [[50.0, 0.0, 5.0], [50.0, 50.0, 5.0]]
beacons:
  - {id: 1, position: [0.0, 60.0, 30.0]}
  - {id: 2, position: [60.0, 0.0, 30.0]}
sensors:
  preset: seed-table-3.6
)";

// Parses kMinimal plus `extra` lines; returns the ConfigError message ("" if none).
std::string error_of(const std::string& extra) {
  try {
    parse_scenario(std::string(kMinimal) + extra, "test.yaml", presets());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, TheShippedScenarioLoadsWithBothPresets) {
  const Scenario s = load_scenario(source_dir() + "/config/underwater.yaml");
  EXPECT_EQ(s.preset, "seed-table-3.6");
  ASSERT_EQ(s.sensors.size(), 8u);
  EXPECT_EQ(s.sensors[3].name, "range1");
  EXPECT_EQ(s.sensors[6].name, "range4");
  EXPECT_EQ(s.sensors[7].name, "usbl");
  EXPECT_EQ(s.beacons.size(), 4u);
  // Table 3.6 and Table 2.4.
  EXPECT_DOUBLE_EQ(s.sensor("dvl").noise_covariance(1, 1), 0.01);
  EXPECT_DOUBLE_EQ(s.sensor("dvl").noise_covariance(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(s.sensor("range3").noise_covariance(0, 0), 0.01);
  EXPECT_NEAR(s.sensor("depth").noise_covariance(0, 0), 0.04, 1e-15);
  EXPECT_DOUBLE_EQ(s.sensor("dvl").period, 0.2);
  EXPECT_DOUBLE_EQ(s.sensor("ahrs").period, 0.01);
  EXPECT_DOUBLE_EQ(s.sensor("range2").period, 0.1);
  EXPECT_DOUBLE_EQ(s.sensor("depth").period, 0.02);
  // With outliers and correlated noise (the thesis' uncertainties 2 and 3).
  EXPECT_GT(s.sensor("range1").outliers.probability, 0.0);
  EXPECT_TRUE(s.sensor("range1").correlated.shared);
  EXPECT_GT(s.sensor("depth").correlated.sigma[0], 0.0);
  EXPECT_THROW(s.sensor("lrf"), std::invalid_argument);

  std::string text = resolved_yaml(s);
  const auto pos = text.find("preset: none");
  ASSERT_NE(pos, std::string::npos);
  const Scenario d = parse_scenario(
      std::string(kMinimal).replace(std::string(kMinimal).find("seed-table-3.6"), 14, "datasheet"),
      "d.yaml", presets());
  // The DVL's long-term accuracy is a fleet's spread: each run draws its unit.
  EXPECT_DOUBLE_EQ(d.sensor("dvl").scale_factor, 0.0);
  EXPECT_DOUBLE_EQ(d.sensor("dvl").scale_factor_sigma, 0.003);
  EXPECT_EQ(d.sensor("dvl").bias.constant_sigma, Eigen::Vector3d::Constant(0.002));
  EXPECT_TRUE(d.sensor("dvl").bias.constant.isZero());
  EXPECT_NEAR(d.sensor("ahrs").resolution[0], 0.1 * M_PI / 180.0, 1e-7);
  EXPECT_DOUBLE_EQ(d.sensor("range1").relative_sigma, 0.001);
}

TEST(Scenario, ResolvedYamlIsCompleteAndLoadsToTheSameScenario) {
  const Scenario s = load_scenario(source_dir() + "/config/underwater.yaml");
  const std::string resolved = resolved_yaml(s);
  // No preset needed any more: it is "none" and every sensor is complete.
  const Scenario again = parse_scenario(resolved, "resolved.yaml", "/nonexistent");
  EXPECT_EQ(resolved_yaml(again), resolved);
  EXPECT_EQ(again.preset, "seed-table-3.6");
  const YAML::Node doc = YAML::Load(resolved);
  for (const char* key : {"period", "jitter_sigma", "latency", "time_of_flight", "noise",
                          "correlated", "outliers", "bias", "scale_factor", "resolution",
                          "dropout_probability"}) {
    EXPECT_TRUE(doc["sensors"]["range4"][key].IsDefined()) << key;
  }
  EXPECT_EQ(doc["sensors"]["dvl"]["noise"]["covariance"].size(), 3u);  // full matrix
  EXPECT_EQ(doc["sensors"]["dvl"]["noise"]["covariance"][0].size(), 3u);
}

// bias.constant_sigma and scale_factor_sigma: the spread of a fleet's units, drawn per run
// by the sensor simulation (kfloc/sensors/unit_errors.hpp); read, validated and written back
// like their neighbours.
TEST(Scenario, UnitDrawSigmasAreReadValidatedAndWrittenBack) {
  const Scenario none = parse_scenario(kMinimal, "t.yaml", presets());
  EXPECT_TRUE(none.sensor("dvl").bias.constant_sigma.isZero());
  EXPECT_EQ(none.sensor("dvl").bias.constant_sigma.size(), 3);
  EXPECT_EQ(none.sensor("dvl").scale_factor_sigma, 0.0);

  const Scenario s = parse_scenario(std::string(kMinimal) + R"(  dvl:
    bias: {constant: [0.0, 0.0, 0.001], constant_sigma: [0.002, 0.002, 0.0015]}
    scale_factor_sigma: 0.003
  depth: {bias: {constant_sigma: 0.01}}
)", "u.yaml", presets());
  const SensorParams& dvl = s.sensor("dvl");
  EXPECT_EQ(dvl.bias.constant_sigma, Eigen::Vector3d(0.002, 0.002, 0.0015));
  EXPECT_DOUBLE_EQ(dvl.bias.constant[2], 0.001);
  EXPECT_DOUBLE_EQ(dvl.scale_factor_sigma, 0.003);
  EXPECT_DOUBLE_EQ(dvl.scale_factor, 0.0);
  EXPECT_DOUBLE_EQ(s.sensor("depth").bias.constant_sigma[0], 0.01);  // a scalar: every channel

  const std::string resolved = resolved_yaml(s);
  const YAML::Node doc = YAML::Load(resolved);
  EXPECT_EQ(doc["sensors"]["dvl"]["bias"]["constant_sigma"].size(), 3u);
  EXPECT_DOUBLE_EQ(doc["sensors"]["dvl"]["bias"]["constant_sigma"][2].as<double>(), 0.0015);
  EXPECT_DOUBLE_EQ(doc["sensors"]["dvl"]["scale_factor_sigma"].as<double>(), 0.003);
  const Scenario again = parse_scenario(resolved, "r.yaml", "/nonexistent");
  EXPECT_EQ(again.sensor("dvl").bias.constant_sigma, dvl.bias.constant_sigma);
  EXPECT_EQ(again.sensor("dvl").scale_factor_sigma, dvl.scale_factor_sigma);

  // Errors name file, key and line, like the neighbouring keys'.
  EXPECT_NE(error_of("  dvl: {bias: {constant_sigma: [0.002, -0.002, 0.001]}}\n")
                .find("test.yaml:11: key 'sensors.dvl.bias.constant_sigma'"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {bias: {constant_sigma: [0.002, -0.002, 0.001]}}\n").find(">= 0"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {bias: {constant_sigma: [0.002, .nan, 0.001]}}\n").find("finite"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {bias: {constant_sigma: [0.002, 0.001]}}\n")
                .find("sensors.dvl.bias.constant_sigma"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {scale_factor_sigma: -0.001}\n")
                .find("test.yaml:11: key 'sensors.dvl.scale_factor_sigma'"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {scale_factor_sigma: .inf}\n").find("finite"), std::string::npos);
  EXPECT_NE(error_of("  dvl: {scale_factor_sigma: 0.2}\n").find("inside (-1, 1)"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {bias: {constant_sigmas: 0.1}}\n")
                .find("unknown key 'sensors.dvl.bias.constant_sigmas'"),
            std::string::npos);
}

TEST(Scenario, OverridesApplyPerKindAndPerBeacon) {
  const Scenario s = parse_scenario(std::string(kMinimal) + R"(  range: {noise: {sigma: 0.3}}
  range2: {dropout_probability: 0.1, noise: {covariance: [[0.25]]}}
  dvl:
    noise:
      covariance: [[0.01, 0.002, 0.0], [0.002, 0.01, 0.0], [0.0, 0.0, 0.02]]
)", "o.yaml", presets());
  EXPECT_NEAR(s.sensor("range1").noise_covariance(0, 0), 0.09, 1e-15);
  EXPECT_DOUBLE_EQ(s.sensor("range2").noise_covariance(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(s.sensor("range2").dropout_probability, 0.1);
  EXPECT_DOUBLE_EQ(s.sensor("range1").dropout_probability, 0.0);
  EXPECT_DOUBLE_EQ(s.sensor("dvl").noise_covariance(0, 1), 0.002);
  EXPECT_DOUBLE_EQ(s.sensor("range1").period, 0.1);  // the rest stays the preset's
}

// The USBL exists where the scenario has a ship with a transceiver (`usbl:`); its channels
// are slant range, azimuth and elevation, with the time of flight, and the resolved scenario
// keeps the transceiver.
TEST(Scenario, AUsblTransceiverAddsTheUsblSensor) {
  const Scenario without = parse_scenario(kMinimal, "t.yaml", presets());
  EXPECT_THROW(without.sensor("usbl"), std::invalid_argument);
  const Scenario s = parse_scenario(std::string(kMinimal) + "usbl: {transceiver: [10.0, -40.0, 3.0]}\n",
                                    "u.yaml", presets());
  const SensorParams& u = s.sensor("usbl");
  EXPECT_EQ(u.kind, SensorKind::usbl);
  EXPECT_EQ(channel_names(u.kind), (std::vector<std::string>{"range", "azimuth", "elevation"}));
  EXPECT_EQ(angle_channels(u.kind), (std::vector<bool>{false, true, true}));
  EXPECT_TRUE(u.time_of_flight);
  EXPECT_DOUBLE_EQ(u.period, 1.0);
  EXPECT_NEAR(u.noise_covariance(1, 1), 0.0087266 * 0.0087266, 1e-15);
  EXPECT_EQ(s.anchor_position(u), Eigen::Vector3d(10.0, -40.0, 3.0));
  EXPECT_EQ(s.anchor_position(s.sensor("range2")), s.beacon(2).position);
  const std::string resolved = resolved_yaml(s);
  EXPECT_EQ(resolved_yaml(parse_scenario(resolved, "r.yaml", "/nonexistent")), resolved);
  EXPECT_NE(resolved.find("transceiver"), std::string::npos);
  EXPECT_NE(error_of("usbl: {transceiver: [1.0, 2.0]}\n").find("usbl.transceiver"), std::string::npos);
  EXPECT_NE(error_of("usbl: {transceiver: [1.0, 2.0, 3.0], ship: 1}\n").find("usbl.ship"),
            std::string::npos);
}

TEST(Scenario, OneKeySwitchesOffOutliersAndCorrelatedNoise) {
  const Scenario s =
      parse_scenario(std::string(kMinimal) + "  outliers: false\n  correlated: false\n",
                     "clean.yaml", presets());
  for (const auto& p : s.sensors) {
    EXPECT_EQ(p.outliers.probability, 0.0) << p.name;
    EXPECT_TRUE(p.correlated.sigma.isZero()) << p.name;
  }
  EXPECT_NE(resolved_yaml(s).find("outliers: false"), std::string::npos);
}

TEST(Scenario, ConfigErrorsNameFileKeyAndLine) {
  EXPECT_EQ(error_of(""), "");
  // Unknown (misspelt) key, reported with its line.
  EXPECT_NE(error_of("  range1: {perod: 0.1}\n").find("test.yaml:11: unknown key "
                                                       "'sensors.range1.perod'"),
            std::string::npos);
  // A range for a beacon that does not exist is an unknown key too.
  EXPECT_NE(error_of("  range7: {period: 0.1}\n").find("'sensors.range7'"), std::string::npos);
  EXPECT_NE(error_of("  dvl: {jitter_sigma: 0.05}\n").find("period / 10"), std::string::npos);
  EXPECT_NE(error_of("  depth: {outliers: {distribution: cauchy}}\n")
                .find("test.yaml:11: key 'sensors.depth.outliers.distribution'"),
            std::string::npos);
  EXPECT_NE(error_of("  dvl: {noise: {covariance: [[0.01, 0.5, 0], [0.5, 0.01, 0], [0, 0, 1]]}}\n")
                .find("not positive semi-definite"),
            std::string::npos);
  EXPECT_NE(error_of("  ahrs: {dropout_probability: 1.5}\n").find("probability"),
            std::string::npos);
  EXPECT_NE(
      error_of("  depth: {time_of_flight: true}\n").find("acoustic sensors only (range, usbl)"),
      std::string::npos);
  EXPECT_NE(error_of("  range1: {correlated: {t_gap: 3.0}}\n").find("share the correlated group"),
            std::string::npos);
  // Missing preset file and missing required keys.
  std::string bad_preset = kMinimal;
  bad_preset.replace(bad_preset.find("seed-table-3.6"), 14, "nosuch");
  try {
    parse_scenario(bad_preset, "p.yaml", presets());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:10: key 'sensors.preset'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_scenario("scenario: {name: x}\n", "m.yaml", presets()), ConfigError);
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), ConfigError);
}

TEST(Scenario, TheEstimatorSectionIsKeptButNotValidated) {
  const Scenario s = parse_scenario(
      std::string(kMinimal) + "estimator:\n  filters: [{name: ekf, anything: 1}]\n", "e.yaml",
      presets());
  ASSERT_TRUE(s.estimator);
  EXPECT_EQ(s.estimator["filters"][0]["name"].as<std::string>(), "ekf");
  EXPECT_NE(resolved_yaml(s).find("anything: 1"), std::string::npos);
}

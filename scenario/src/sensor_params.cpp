#include "kfloc/scenario/sensor_params.hpp"

#include <cmath>
#include <stdexcept>

#include "kfloc/common/yaml_emit.hpp"
#include "kfloc/scenario/indoor_sensor_params.hpp"

namespace kfloc::scenario {

const std::vector<std::string>& OutlierParams::distributions() {
  static const std::vector<std::string> names{"gaussian", "laplace", "uniform", "multipath"};
  return names;
}

namespace {

// A per-channel quantity: a scalar (same for every channel) or a list of n numbers.
Eigen::VectorXd per_channel(const Config& c, const std::string& key, int n,
                            const Eigen::VectorXd& fallback, bool nonnegative) {
  if (!c.has(key)) {
    c.ignore(key);
    return fallback;
  }
  Eigen::VectorXd v;
  if (c.node()[key].IsScalar()) {
    v = Eigen::VectorXd::Constant(n, c.get<double>(key));
  } else {
    v = c.get_vector(key, n);
  }
  if (!v.allFinite()) c.fail(key, "must be finite");
  if (nonnegative && (v.array() < 0.0).any()) c.fail(key, "must be >= 0");
  return v;
}

double probability(const Config& c, const std::string& key, double fallback) {
  const double p = c.get<double>(key, fallback);
  if (!(p >= 0.0 && p <= 1.0)) c.fail(key, "must be a probability in [0, 1]");
  return p;
}

void read_noise(const Config& c, SensorParams& p) {
  const int n = p.channels();
  if (c.has("sigma") && c.has("covariance")) {
    c.fail("covariance", "give either sigma or covariance, not both");
  }
  if (c.has("sigma")) {
    const Eigen::VectorXd sigma =
        per_channel(c, "sigma", n, Eigen::VectorXd::Zero(n), /*nonnegative=*/true);
    p.noise_covariance = sigma.array().square().matrix().asDiagonal();
  } else if (c.has("covariance")) {
    p.noise_covariance = c.get_covariance("covariance", n, /*strict=*/false);
  } else {
    c.ignore("sigma");
    c.ignore("covariance");
  }
  p.relative_sigma = c.get_nonnegative("relative_sigma", p.relative_sigma);
}

void read_correlated(const Config& c, SensorParams& p) {
  auto& k = p.correlated;
  k.sigma = per_channel(c, "sigma", p.channels(), k.sigma, true);
  k.t_gap = c.get_positive("t_gap", k.t_gap);
  k.shared = c.get<bool>("shared", k.shared);
  k.group = c.get<std::string>("group", k.group);
  if (k.group.empty()) c.fail("group", "must not be empty");
}

void read_outliers(const Config& c, SensorParams& p) {
  auto& o = p.outliers;
  o.probability = probability(c, "probability", o.probability);
  o.distribution = c.get_choice("distribution", OutlierParams::distributions(), o.distribution);
  o.scale = c.get_nonnegative("scale", o.scale);
  o.low = c.get<double>("low", o.low);
  o.high = c.get<double>("high", o.high);
  if (!std::isfinite(o.low) || !std::isfinite(o.high)) c.fail("low", "must be finite");
  if (o.distribution == "uniform" && !(o.high > o.low)) {
    c.fail("high", "must be greater than low for the uniform outlier distribution");
  }
  if ((o.distribution == "gaussian" || o.distribution == "laplace" ||
       o.distribution == "multipath") && !(o.scale > 0.0)) {
    c.fail("scale", "must be > 0 for the " + o.distribution + " outlier distribution");
  }
  if (o.distribution == "multipath" && o.low < 0.0) {
    c.fail("low", "is the minimum excess path of a multipath outlier and must be >= 0");
  }
}

void read_bias(const Config& c, SensorParams& p) {
  auto& b = p.bias;
  b.constant = per_channel(c, "constant", p.channels(), b.constant, false);
  b.constant_sigma = per_channel(c, "constant_sigma", p.channels(), b.constant_sigma, true);
  b.gauss_markov_sigma = per_channel(c, "gauss_markov_sigma", p.channels(),
                                     b.gauss_markov_sigma, true);
  b.gauss_markov_tau = c.get_positive("gauss_markov_tau", b.gauss_markov_tau);
}

}  // namespace

std::string kind_name(SensorKind kind) { return std::string(kind_row(kind).name); }

bool is_indoor(SensorKind kind) { return kind_row(kind).indoor; }

SensorKind kind_of(const std::string& name) {
  std::string known;
  for (const SensorKindRow& row : kSensorKinds) {
    const std::string kind(row.name);
    if (!row.numbered && name == kind) return row.kind;
    // <kind><k>, k >= 1 without leading zeros
    if (row.numbered && name.size() > kind.size() && name.compare(0, kind.size(), kind) == 0 &&
        name.find_first_not_of("0123456789", kind.size()) == std::string::npos &&
        name[kind.size()] != '0') {
      return row.kind;
    }
    known += (known.empty() ? "" : ", ") + (row.numbered ? kind + "1, " + kind + "2, ..." : kind);
  }
  throw std::invalid_argument("unknown sensor '" + name + "' (sensors: " + known + ")");
}

int channel_count(SensorKind kind) { return kind_row(kind).channels; }

std::vector<std::string> channel_names(SensorKind kind) {
  const SensorKindRow& row = kind_row(kind);
  return std::vector<std::string>(row.channel_names.begin(),
                                  row.channel_names.begin() + row.channels);
}

std::vector<bool> angle_channels(SensorKind kind) {
  const SensorKindRow& row = kind_row(kind);
  return std::vector<bool>(row.angles.begin(), row.angles.begin() + row.channels);
}

SensorParams default_params(const std::string& sensor_name) {
  SensorParams p;
  p.name = sensor_name;
  p.kind = kind_of(sensor_name);
  const SensorKindRow& row = kind_row(p.kind);
  if (row.numbered) p.beacon_id = std::stoi(sensor_name.substr(row.name.size()));
  const int n = p.channels();
  p.noise_covariance = Eigen::MatrixXd::Zero(n, n);
  p.correlated.sigma = Eigen::VectorXd::Zero(n);
  p.correlated.group = kind_name(p.kind);
  p.bias.constant = Eigen::VectorXd::Zero(n);
  p.bias.constant_sigma = Eigen::VectorXd::Zero(n);
  p.bias.gauss_markov_sigma = Eigen::VectorXd::Zero(n);
  p.resolution = Eigen::VectorXd::Zero(n);
  p.time_of_flight = row.time_of_flight;
  return p;
}

SensorParams read_sensor_params(const Config& c, SensorParams p) {
  if (c.has("channels")) {
    const auto names = c.get<std::vector<std::string>>("channels");
    if (names != channel_names(p.kind)) c.fail("channels", "do not match the sensor kind");
  } else {
    c.ignore("channels");
  }
  if (c.has("period")) {
    p.period = c.get_positive("period");
  } else {
    c.ignore("period");
  }
  p.jitter_sigma = c.get_nonnegative("jitter_sigma", p.jitter_sigma);
  p.latency = c.get_nonnegative("latency", p.latency);
  p.time_of_flight = c.get<bool>("time_of_flight", p.time_of_flight);
  if (p.time_of_flight && !kind_row(p.kind).time_of_flight) {
    std::string acoustic;
    for (const SensorKindRow& row : kSensorKinds) {
      if (row.time_of_flight) acoustic += (acoustic.empty() ? "" : ", ") + std::string(row.name);
    }
    c.fail("time_of_flight", "applies to the acoustic sensors only (" + acoustic + ")");
  }
  if (is_indoor(p.kind)) {
    read_indoor_keys(c, p);
    p.dropout_probability = probability(c, "dropout_probability", p.dropout_probability);
    if (p.period > 0.0) validate(p, c.where("jitter_sigma"));
    return p;
  }
  if (auto n = c.optional_child("noise")) read_noise(*n, p);
  if (auto k = c.optional_child("correlated")) read_correlated(*k, p);
  if (auto o = c.optional_child("outliers")) read_outliers(*o, p);
  if (auto b = c.optional_child("bias")) read_bias(*b, p);
  p.scale_factor = c.get<double>("scale_factor", p.scale_factor);
  if (!(p.scale_factor > -1.0 && p.scale_factor < 1.0)) {
    c.fail("scale_factor", "must be in (-1, 1) (a fraction: 0.003 = 0.3 %)");
  }
  p.scale_factor_sigma = c.get_nonnegative("scale_factor_sigma", p.scale_factor_sigma);
  // A draw beyond (-1, 1) would flip or null the measurement: keep 6 sigma inside.
  if (!(std::abs(p.scale_factor) + 6.0 * p.scale_factor_sigma < 1.0)) {
    c.fail("scale_factor_sigma",
           "must be finite and keep scale_factor +- 6 scale_factor_sigma inside (-1, 1)");
  }
  p.resolution = per_channel(c, "resolution", p.channels(), p.resolution, true);
  p.dropout_probability = probability(c, "dropout_probability", p.dropout_probability);
  if (p.period > 0.0) validate(p, c.where("jitter_sigma"));
  return p;
}

void validate(const SensorParams& p, const std::string& where) {
  if (!(p.period > 0.0)) throw ConfigError(where + ": sensor '" + p.name + "' needs a period");
  if (p.jitter_sigma > 0.1 * p.period) {
    throw ConfigError(where + ": sensor '" + p.name +
                      "': jitter_sigma must be at most period / 10 (intervals stay positive)");
  }
}

YAML::Node to_yaml(const SensorParams& p) {
  YAML::Node n;
  YAML::Node channels(YAML::NodeType::Sequence);
  for (const auto& c : channel_names(p.kind)) channels.push_back(c);
  channels.SetStyle(YAML::EmitterStyle::Flow);
  n["channels"] = channels;
  n["period"] = yaml_number(p.period);
  n["jitter_sigma"] = yaml_number(p.jitter_sigma);
  n["latency"] = yaml_number(p.latency);
  if (is_indoor(p.kind)) {
    indoor_keys_to_yaml(p, n);
    n["dropout_probability"] = yaml_number(p.dropout_probability);
    return n;
  }
  n["time_of_flight"] = p.time_of_flight;
  n["noise"]["covariance"] = yaml_matrix(p.noise_covariance);
  n["noise"]["relative_sigma"] = yaml_number(p.relative_sigma);
  n["correlated"]["sigma"] = yaml_list(p.correlated.sigma);
  n["correlated"]["t_gap"] = yaml_number(p.correlated.t_gap);
  n["correlated"]["shared"] = p.correlated.shared;
  n["correlated"]["group"] = p.correlated.group;
  n["outliers"]["probability"] = yaml_number(p.outliers.probability);
  n["outliers"]["distribution"] = p.outliers.distribution;
  n["outliers"]["scale"] = yaml_number(p.outliers.scale);
  n["outliers"]["low"] = yaml_number(p.outliers.low);
  n["outliers"]["high"] = yaml_number(p.outliers.high);
  n["bias"]["constant"] = yaml_list(p.bias.constant);
  n["bias"]["constant_sigma"] = yaml_list(p.bias.constant_sigma);
  n["bias"]["gauss_markov_sigma"] = yaml_list(p.bias.gauss_markov_sigma);
  n["bias"]["gauss_markov_tau"] = yaml_number(p.bias.gauss_markov_tau);
  n["scale_factor"] = yaml_number(p.scale_factor);
  n["scale_factor_sigma"] = yaml_number(p.scale_factor_sigma);
  n["resolution"] = yaml_list(p.resolution);
  n["dropout_probability"] = yaml_number(p.dropout_probability);
  return n;
}

}  // namespace kfloc::scenario

#include "kfloc/common/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace kfloc {

namespace {

// yaml-cpp keeps both entries of a key given twice and answers lookups with the first:
// the second would be silently ignored, so it is an error naming both lines. Keys must be
// plain names (the readers take them as strings).
void check_duplicate_keys(const YAML::Node& node, const std::string& origin,
                          const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, int> lines;
    for (const auto& entry : node) {
      const int line = entry.first.Mark().line + 1;
      if (!entry.first.IsScalar()) {  // `? {a: 1}: x`: YAML allows it, a config has no use
        throw ConfigError(origin + ":" + std::to_string(line) + ": a key under '" + path +
                          "' is a mapping or a list, not a name");
      }
      const std::string key = entry.first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      const auto [it, inserted] = lines.emplace(key, line);
      if (!inserted) {
        throw ConfigError(origin + ":" + std::to_string(line) + ": key '" + full +
                          "' is given twice (first at line " + std::to_string(it->second) + ")");
      }
      check_duplicate_keys(entry.second, origin, full);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_duplicate_keys(node[i], origin, path + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

Config Config::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

Config Config::parse(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " +
                      e.msg);
  }
  if (!root.IsMap()) throw ConfigError(origin + ":1: the document must be a mapping of keys");
  check_duplicate_keys(root, origin, "");
  auto state = std::make_shared<State>();
  state->file = origin;
  return Config(state, root, "");
}

std::string Config::full(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool Config::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

int Config::line() const { return node_.Mark().line + 1; }

std::string Config::where(const std::string& key) const {
  int line_number = line();
  if (node_.IsMap() && node_[key].IsDefined()) line_number = node_[key].Mark().line + 1;
  return state_->file + ":" + std::to_string(line_number) + ": key '" + full(key) + "'";
}

void Config::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(where(key) + " " + what);
}

YAML::Node Config::require(const std::string& key) const {
  state_->used.insert(full(key));
  if (!has(key)) {
    throw ConfigError(state_->file + ":" + std::to_string(line()) + ": missing required key '" +
                      full(key) + "'");
  }
  return node_[key];
}

double Config::get_nonnegative(const std::string& key) const {
  const double v = get<double>(key);
  if (!std::isfinite(v) || v < 0.0) fail(key, "must be a finite number >= 0");
  return v;
}

double Config::get_nonnegative(const std::string& key, double fallback) const {
  if (!has(key)) return get<double>(key, fallback);
  return get_nonnegative(key);
}

double Config::get_positive(const std::string& key) const {
  const double v = get<double>(key);
  if (!std::isfinite(v) || v <= 0.0) fail(key, "must be a finite number > 0");
  return v;
}

double Config::get_positive(const std::string& key, double fallback) const {
  if (!has(key)) return get<double>(key, fallback);
  return get_positive(key);
}

Eigen::VectorXd Config::get_vector(const std::string& key, int n) const {
  const auto values = get<std::vector<double>>(key);
  if (static_cast<int>(values.size()) != n) {
    fail(key, "must be a list of " + std::to_string(n) + " numbers, has " +
                  std::to_string(values.size()));
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) fail(key, "must hold finite numbers");
    v[i] = values[i];
  }
  return v;
}

Eigen::MatrixXd Config::get_covariance(const std::string& key, int n, bool strict) const {
  const YAML::Node value = require(key);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  try {
    if (value.IsSequence() && value.size() == static_cast<size_t>(n) && n > 0 &&
        value[0].IsScalar()) {
      // A list of standard deviations: diagonal covariance.
      for (int i = 0; i < n; ++i) {
        const double sigma = value[i].as<double>();
        if (!std::isfinite(sigma) || sigma < 0.0) {
          fail(key, "standard deviations must be finite and >= 0");
        }
        cov(i, i) = sigma * sigma;
      }
    } else if (value.IsSequence() && value.size() == static_cast<size_t>(n)) {
      for (int i = 0; i < n; ++i) {
        if (!value[i].IsSequence() || value[i].size() != static_cast<size_t>(n)) {
          fail(key, "must be a list of " + std::to_string(n) + " standard deviations or a " +
                        std::to_string(n) + "x" + std::to_string(n) + " covariance matrix");
        }
        for (int j = 0; j < n; ++j) cov(i, j) = value[i][j].as<double>();
      }
    } else {
      fail(key, "must be a list of " + std::to_string(n) + " standard deviations or a " +
                    std::to_string(n) + "x" + std::to_string(n) + " covariance matrix");
    }
  } catch (const YAML::Exception&) {
    fail(key, "must hold numbers");
  }
  if (!cov.allFinite()) fail(key, "must hold finite numbers");
  const double scale = std::max(1.0, cov.cwiseAbs().maxCoeff());
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    fail(key, "is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const double min_eig = eig.eigenvalues().minCoeff();
  if (strict ? !(min_eig > 0.0) : (min_eig < -1e-12 * scale)) {
    fail(key, std::string("is not positive ") + (strict ? "definite" : "semi-definite") +
                  " (smallest eigenvalue " + std::to_string(min_eig) + ")");
  }
  return cov;
}

std::string Config::get_choice(const std::string& key,
                               const std::vector<std::string>& choices) const {
  const auto value = get<std::string>(key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(key, "is '" + value + "', must be one of: " + list);
  }
  return value;
}

std::string Config::get_choice(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  if (!has(key)) return get<std::string>(key, fallback);
  return get_choice(key, choices);
}

Config Config::child(const std::string& key) const {
  const YAML::Node value = require(key);
  if (!value.IsMap()) fail(key, "must be a mapping of keys");
  state_->finished.insert(full(key));
  return Config(state_, value, full(key));
}

std::optional<Config> Config::optional_child(const std::string& key) const {
  if (!has(key)) {
    state_->used.insert(full(key));
    return std::nullopt;
  }
  return child(key);
}

std::vector<Config> Config::sequence(const std::string& key) const {
  const YAML::Node value = require(key);
  if (!value.IsSequence()) fail(key, "must be a list");
  std::vector<Config> out;
  for (size_t i = 0; i < value.size(); ++i) {
    const std::string p = full(key) + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) {
      throw ConfigError(state_->file + ":" + std::to_string(value[i].Mark().line + 1) +
                        ": key '" + p + "' must be a mapping of keys");
    }
    state_->finished.insert(p);
    out.push_back(Config(state_, value[i], p));
  }
  return out;
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void Config::ignore(const std::string& key) const { state_->used.insert(full(key)); }

void Config::finish_node(const YAML::Node& node, const std::string& path,
                         std::vector<std::string>& unknown) const {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (state_->finished.count(p)) finish_node(node[i], p, unknown);
    }
    return;
  }
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string p = path.empty() ? key : path + "." + key;
    if (!state_->used.count(p)) {
      unknown.push_back(state_->file + ":" + std::to_string(kv.first.Mark().line + 1) +
                        ": unknown key '" + p + "'");
      continue;
    }
    if (state_->finished.count(p) || kv.second.IsSequence()) finish_node(kv.second, p, unknown);
  }
}

void Config::finish() const {
  std::vector<std::string> unknown;
  finish_node(node_, path_, unknown);
  if (unknown.empty()) return;
  std::string message;
  for (const auto& u : unknown) message += (message.empty() ? "" : "\n") + u;
  throw ConfigError(message);
}

}  // namespace kfloc

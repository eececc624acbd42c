#pragma once
// YAML configuration with validation: every error names the file, the key path and the
// line, and keys nobody read are reported as unknown (a typo must not be silently ignored).

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace kfloc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One mapping (or sequence element) of a YAML document, with its path in the document.
class Config {
 public:
  // Loads a YAML file; throws ConfigError when it cannot be read or parsed.
  static Config load(const std::string& path);
  // Parses YAML text; `origin` names it in errors (e.g. a file name).
  static Config parse(const std::string& text, const std::string& origin);

  const std::string& file() const { return state_->file; }
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  // Line (1-based) of this node in its file.
  int line() const;

  // Required and optional values. T: bool, int, double, std::string, std::vector<double>...
  template <typename T>
  T get(const std::string& key) const;
  template <typename T>
  T get(const std::string& key, const T& fallback) const;

  // A standard deviation (or any quantity that must be >= 0 and finite).
  double get_nonnegative(const std::string& key) const;
  double get_nonnegative(const std::string& key, double fallback) const;
  double get_positive(const std::string& key) const;
  double get_positive(const std::string& key, double fallback) const;
  // A fixed-length vector: a YAML list of n numbers.
  Eigen::VectorXd get_vector(const std::string& key, int n) const;
  // A covariance: either a list of n standard deviations (diagonal) or an n x n matrix
  // (list of n lists); must be symmetric positive semi-definite (definite if `strict`).
  Eigen::MatrixXd get_covariance(const std::string& key, int n, bool strict = true) const;
  // One value out of a closed set.
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices,
                         const std::string& fallback) const;

  Config child(const std::string& key) const;
  std::optional<Config> optional_child(const std::string& key) const;
  std::vector<Config> sequence(const std::string& key) const;
  // Keys of this mapping, in file order (marks none of them read).
  std::vector<std::string> keys() const;

  // Throws ConfigError naming every key of this node, and of the children taken from
  // it, that was never read: unknown or misspelt keys.
  void finish() const;
  // Marks a key as known without reading it (owned by another process).
  void ignore(const std::string& key) const;

  // "file:line: key 'a.b.c'" for error messages.
  std::string where(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const YAML::Node& node() const { return node_; }

 private:
  struct State {
    std::string file;
    std::set<std::string> used;       // full key paths that were read
    std::set<std::string> finished;   // child paths that must be checked in finish()
  };
  Config(std::shared_ptr<State> state, YAML::Node node, std::string path)
      : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}
  std::string full(const std::string& key) const;
  YAML::Node require(const std::string& key) const;
  void finish_node(const YAML::Node& node, const std::string& path,
                   std::vector<std::string>& unknown) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace kfloc

// ---- template implementation ----
namespace kfloc {

template <typename T>
T Config::get(const std::string& key) const {
  const YAML::Node value = require(key);
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, "has the wrong type (value '" + YAML::Dump(value) + "')");
  }
}

template <typename T>
T Config::get(const std::string& key, const T& fallback) const {
  if (!has(key)) {
    state_->used.insert(full(key));
    return fallback;
  }
  return get<T>(key);
}

}  // namespace kfloc

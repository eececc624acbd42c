#pragma once
// Building YAML documents that every reader parses the same way: numbers are written
// with 15 significant digits and always in a form that YAML 1.1 readers (PyYAML) take as
// a float ("1.0e-05", not "1e-05", which PyYAML reads as a string).

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace kfloc {

std::string yaml_number_text(double value);
YAML::Node yaml_number(double value);
YAML::Node yaml_list(const Eigen::VectorXd& values);               // flow-style list
YAML::Node yaml_list(const std::vector<double>& values);
YAML::Node yaml_matrix(const Eigen::MatrixXd& matrix);             // list of flow lists
// Emits a node as block-style YAML text ending in a newline.
std::string yaml_dump(const YAML::Node& node);

}  // namespace kfloc

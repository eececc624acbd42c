#include "kfloc/common/yaml_emit.hpp"

#include <cstdio>

namespace kfloc {

std::string yaml_number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  std::string text = buffer;
  const bool has_dot = text.find('.') != std::string::npos;
  const auto e = text.find('e');
  if (e != std::string::npos && !has_dot) text.insert(e, ".0");
  return text;
}

YAML::Node yaml_number(double value) { return YAML::Node(yaml_number_text(value)); }

YAML::Node yaml_list(const Eigen::VectorXd& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (Eigen::Index i = 0; i < values.size(); ++i) list.push_back(yaml_number(values[i]));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

YAML::Node yaml_list(const std::vector<double>& values) {
  return yaml_list(Eigen::Map<const Eigen::VectorXd>(values.data(),
                                                     static_cast<Eigen::Index>(values.size())));
}

YAML::Node yaml_matrix(const Eigen::MatrixXd& matrix) {
  YAML::Node rows(YAML::NodeType::Sequence);
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    rows.push_back(yaml_list(Eigen::VectorXd(matrix.row(i).transpose())));
  }
  return rows;
}

std::string yaml_dump(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace kfloc

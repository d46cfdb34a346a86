#include "gisym/correspondence.h"

namespace gisym {

Eigen::VectorXi symmetry_correspondence(const Eigen::MatrixXd& signature, const SignSequence& signs) {
  const NearestNeighbors tree{RowMatrix(signature)};
  Eigen::VectorXi map;
  Eigen::VectorXd d2;
  tree.nearest(apply_signs(signature, signs), map, d2);
  return map;
}

double fixed_share(const Eigen::VectorXi& map) {
  Eigen::Index fixed = 0;
  for (Eigen::Index i = 0; i < map.size(); ++i) fixed += map[i] == i;
  return map.size() ? static_cast<double>(fixed) / static_cast<double>(map.size()) : 0.0;
}

double involution_share(const Eigen::VectorXi& map) {
  Eigen::Index back = 0;
  for (Eigen::Index i = 0; i < map.size(); ++i) back += map[map[i]] == i;
  return map.size() ? static_cast<double>(back) / static_cast<double>(map.size()) : 0.0;
}

}  // namespace gisym

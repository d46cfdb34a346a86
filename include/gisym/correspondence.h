// Stage 6: the point-to-point map of a sign sequence (paper, 4.3).
#pragma once
#include <Eigen/Core>

#include "gisym/sign_sequence.h"

namespace gisym {

// T(q) = argmin_p ||S . s(q) - s(p)|| for every vertex q (exact kd-tree nearest neighbours).
Eigen::VectorXi symmetry_correspondence(const Eigen::MatrixXd& signature, const SignSequence& signs);

// The share of vertices the map fixes (T(v) == v), and the share it returns (T(T(v)) == v).
double fixed_share(const Eigen::VectorXi& map);
double involution_share(const Eigen::VectorXi& map);

}  // namespace gisym

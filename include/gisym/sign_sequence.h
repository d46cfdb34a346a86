// Sign sequences (paper, section 4) and their energy E(S).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "gisym/nearest_neighbors.h"

namespace gisym {

// S_i = +1 if the symmetry keeps eigenfunction i (positive), -1 if it negates it (negative).
using SignSequence = std::vector<int>;

// "+-++-..." : one character per signature coordinate.
std::string to_string(const SignSequence& signs);

// The coordinates of `signature` multiplied by `signs`: row q is S . s(q).
RowMatrix apply_signs(const Eigen::MatrixXd& signature, const SignSequence& signs);

// The same for the rows `queries` only: row r is S . s(queries[r]).
RowMatrix signed_queries(const Eigen::MatrixXd& signature, const std::vector<int>& queries, const SignSequence& signs);

// E(S) = sum_{q in queries} w_q min_p ||S . s(q) - s(p)||^2, p over every row of the signature
// (exact: all_pairs_nearest, faster than a kd-tree in d = 15 dimensions). w: per-vertex weights
// (the vertex areas).
double sign_sequence_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                            const std::vector<int>& queries, const SignSequence& signs);

// The cost of matching every point to itself, sum_q w_q ||S . s(q) - s(q)||^2
// = sum_q w_q sum_{i: S_i = -1} 4 s_i(q)^2. E(S) / this is 0 for an exact symmetry and about 1
// for a sequence no better than the identity: a score that means the same on every mesh.
double identity_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                       const std::vector<int>& queries, const SignSequence& signs);

}  // namespace gisym

// Stage 4: the restricted Global Point Signature (paper, equation 2).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace gisym {

// Indices of the non-constant eigenvalues that are not repeated (paper, section 5): consecutive
// eigenvalues whose relative gap (l[k+1] - l[k]) / l[k+1] is below `relative_tolerance` form a
// cluster, and every member of a cluster of two or more is dropped. evals ascending, evals[0] the
// constant eigenvector's (always skipped). Returns at most `count` indices in ascending order;
// `dropped` (optional) receives the indices dropped as repeated among those examined.
std::vector<int> non_repeated_eigenvalues(const Eigen::VectorXd& evals, double relative_tolerance, int count,
                                          std::vector<int>* dropped = nullptr);

// s(p) = (phi_k(p) / sqrt(lambda_k)) for k in `indices`: #V x indices.size().
Eigen::MatrixXd restricted_signature(const Eigen::VectorXd& evals, const Eigen::MatrixXd& evecs,
                                     const std::vector<int>& indices);

}  // namespace gisym

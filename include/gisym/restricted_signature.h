// Stage 4: the restricted Global Point Signature (paper, equation 2).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace gisym {

// How many of the leading eigenvalues (ascending) are numerically zero, at most 1e-8 times the
// largest: the constant eigenvector's, and one more per part of the mesh that the Laplacian does
// not connect (a Belkin-Sun-Wang kernel narrower than a seam of long edges). Their eigenvectors
// are constant per part: no signature coordinate can use them.
int null_eigenvalues(const Eigen::VectorXd& evals);

// Indices of the non-constant eigenvalues that are not repeated (paper, section 5): consecutive
// eigenvalues whose relative gap (l[k+1] - l[k]) / l[k+1] is below `relative_tolerance` form a
// cluster, and every member of a cluster of two or more is dropped. evals ascending, the first
// null_eigenvalues(evals) of them (the constant eigenvector's at least) always skipped. Returns at most `count` indices in ascending order;
// `dropped` (optional) receives the indices dropped as repeated among those examined.
std::vector<int> non_repeated_eigenvalues(const Eigen::VectorXd& evals, double relative_tolerance, int count,
                                          std::vector<int>* dropped = nullptr);

// s(p) = (phi_k(p) / sqrt(lambda_k)) for k in `indices`: #V x indices.size().
Eigen::MatrixXd restricted_signature(const Eigen::VectorXd& evals, const Eigen::MatrixXd& evecs,
                                     const std::vector<int>& indices);

}  // namespace gisym

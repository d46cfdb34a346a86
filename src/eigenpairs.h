// Shared by the eigensolvers (not installed): eigenpairs in ascending order, each sign fixed so
// that its entry of largest magnitude is positive, and their largest relative residual.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace gisym {

// K X for a symmetric K in compressed storage (column j read as row j) and a block X (#V x k):
// one pass over K for the whole block (K has up to ~1000 non-zeros a row for Belkin-Sun-Wang).
Eigen::MatrixXd symmetric_product(const Eigen::SparseMatrix<double>& K, const Eigen::MatrixXd& X);

// lambda (k), phi (#V x k, A-orthonormal columns) in any order -> evals, evecs ascending, signs fixed.
// Returns max_i ||K phi_i - lambda_i A phi_i|| / ((|lambda_i| + 1) ||A phi_i||).
double sorted_eigenpairs(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, const Eigen::VectorXd& lambda,
                         const Eigen::MatrixXd& phi, Eigen::VectorXd& evals, Eigen::MatrixXd& evecs);

}  // namespace gisym

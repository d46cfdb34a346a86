// Stage 3: the smallest eigenpairs of K phi = lambda diag(A) phi, with Spectra in shift-invert
// mode around a CHOLMOD Cholesky factorisation of K - shift * diag(A).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace gisym {

struct SpectrumInfo {
  int iterations = 0;          // Spectra's restarts
  int operations = 0;          // applications of the shift-inverted operator (linear solves)
  double max_residual = 0;     // max_i ||K phi_i - lambda_i A phi_i|| / ((|lambda_i| + 1) ||A phi_i||)
};

// Computes the `count` smallest eigenpairs (the constant one included) of K phi = lambda A phi.
// shift: the spectral shift, negative so that K - shift * A is positive definite (area-1 meshes:
// -1e-2 gives residuals near 1e-9). Outputs evals (count, ascending) and evecs (#V x count),
// A-orthonormal, each sign fixed so that its entry of largest magnitude (lowest index on ties)
// is positive, so that runs are reproducible. Throws gisym::Error (Computation) if the
// factorisation fails or Spectra does not converge.
void laplace_spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, int count, double shift,
                      Eigen::VectorXd& evals, Eigen::MatrixXd& evecs, SpectrumInfo* info = nullptr);

}  // namespace gisym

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
  double max_error_estimate = -1;  // refine_spectrum only: max_i ||T r_i||_A, T the preconditioner (-1: not used)
};

// Computes the `count` smallest eigenpairs (the constant one included) of K phi = lambda A phi.
// shift: the spectral shift, negative so that K - shift * A is positive definite (area-1 meshes:
// -1e-2 gives residuals near 1e-9). Outputs evals (count, ascending) and evecs (#V x count),
// A-orthonormal, each sign fixed so that its entry of largest magnitude (lowest index on ties)
// is positive, so that runs are reproducible. Throws gisym::Error (Computation) if the
// factorisation fails or Spectra does not converge.
void laplace_spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, int count, double shift,
                      Eigen::VectorXd& evals, Eigen::MatrixXd& evecs, SpectrumInfo* info = nullptr);

// Refines approximate eigenpairs of K phi = lambda A phi into accurate ones: LOBPCG (Knyazev 2001)
// from the block X0 (#V x m, m >= count: the extra columns speed up the last wanted ones),
// preconditioned by a Cholesky factorisation of P - shift * A, P symmetric PSD and spectrally
// close to K (for the Belkin-Sun-Wang K: the cotangent Laplacian on the same mesh, whose
// eigenvectors are also a good X0). Never factors K, which may have ~1000 non-zeros a row.
// Stops when the `count` smallest pairs have relative residual (as in SpectrumInfo) below
// `tolerance`. Outputs as laplace_spectrum(); info->iterations counts LOBPCG steps and
// info->operations products of K with a vector. Throws gisym::Error (Computation) if the
// factorisation fails or 200 steps do not reach the tolerance.
void refine_spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A,
                     const Eigen::SparseMatrix<double>& P, double shift, double mass_weight, const Eigen::MatrixXd& X0, int count,
                     double tolerance, Eigen::VectorXd& evals, Eigen::MatrixXd& evecs, SpectrumInfo* info = nullptr);

// The `count` smallest eigenpairs of the cotangent Laplacian of V, F (cotan_laplacian(), then
// laplace_spectrum()) and the Laplacian itself: the start and preconditioner of belkin_spectrum(),
// and the basis the maps are refined in (DetectOptions::refine_laplacian).
struct CotanSpectrum {
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A, values;
  Eigen::MatrixXd vectors;
};
CotanSpectrum cotan_spectrum(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int count, double shift);
// The same from a cotangent K and areas A already made (a point cloud's: point_cloud_laplacian()).
CotanSpectrum cotan_spectrum(Eigen::SparseMatrix<double> K, Eigen::VectorXd A, int count, double shift);

// The smallest eigenpairs of a Belkin-Sun-Wang K (from belkin_laplacian(V, F, hs, ...), areas A)
// without factoring it: refine_spectrum() from `count` + 5 cotangent eigenvectors, preconditioned
// by (K_cotan - shift A)^-1 + 0.75 t A^-1, t = h^2 / 4 its heat-kernel time (its eigenvalues
// saturate near 1/t where the cotangent ones keep growing), until the estimated eigenvector
// error is below 5e-4. Measured against laplace_spectrum() on K (tests/unit_tests.cpp checks it):
// eigenvalues within 1e-4 relative, eigenvectors of non-repeated eigenvalues within 1e-5 in
// 1 - |<phi, phi_direct>_A|. Outputs as laplace_spectrum(). `cotan`: cotan_spectrum(V, F, ...)
// when the caller has it (used if it holds at least count + 5 pairs; else computed here).
void belkin_spectrum(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::SparseMatrix<double>& K,
                     const Eigen::VectorXd& A, double hs, int count, double shift, Eigen::VectorXd& evals,
                     Eigen::MatrixXd& evecs, SpectrumInfo* info = nullptr, const CotanSpectrum* cotan = nullptr);

}  // namespace gisym

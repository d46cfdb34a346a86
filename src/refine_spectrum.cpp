#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "eigenpairs.h"
#include "gisym/error.h"
#include "gisym/laplace_spectrum.h"
#include "gisym/laplacian.h"
#include "gisym/parallel.h"

namespace gisym {
namespace {

using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A block Z with KZ = K Z carried along every linear combination (one product with K per new
// direction, as in Knyazev's LOBPCG).
struct Pair {
  Eigen::MatrixXd Z, KZ;
};

// Removes from Z its A-projection on the A-orthonormal X (and the same from KZ).
void project_out(const Eigen::MatrixXd& X, const Eigen::MatrixXd& KX, const Eigen::VectorXd& A, Pair& p) {
  const Eigen::MatrixXd S = X.transpose() * (A.asDiagonal() * p.Z);
  p.Z.noalias() -= X * S;
  p.KZ.noalias() -= KX * S;
}

// Makes the columns of Z A-orthonormal through the eigenvectors of its Gram matrix, dropping
// directions that are numerically dependent (their Gram eigenvalue below 1e-10 after scaling).
void orthonormalise(const Eigen::VectorXd& A, Pair& p) {
  const Eigen::MatrixXd gram = p.Z.transpose() * (A.asDiagonal() * p.Z);
  const Eigen::VectorXd scale = gram.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd G = scale.asDiagonal() * gram * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < G.rows(); ++k)
    if (eig.eigenvalues()[k] > 1e-10) keep.push_back(k);
  Eigen::MatrixXd T(G.rows(), static_cast<Eigen::Index>(keep.size()));
  for (size_t c = 0; c < keep.size(); ++c)
    T.col(static_cast<Eigen::Index>(c)) = scale.asDiagonal() * eig.eigenvectors().col(keep[c]) / std::sqrt(eig.eigenvalues()[keep[c]]);
  p.Z = p.Z * T;
  p.KZ = p.KZ * T;
}

}  // namespace

Eigen::MatrixXd symmetric_product(const Eigen::SparseMatrix<double>& K, const Eigen::MatrixXd& X) {
  const Eigen::Index m = X.cols();
  const RowBlock Xr = X;
  RowBlock Y = RowBlock::Zero(X.rows(), m);
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const double* value = K.valuePtr();
  // Rows of Y shared among the threads (each row's sum in the same order on any thread).
  parallel_for(K.outerSize(), 1024, [&](long begin, long end_row) {
    for (Eigen::Index i = begin; i < end_row; ++i) {
      Eigen::Map<Eigen::RowVectorXd> y(Y.data() + i * m, m);
      const int end = K.isCompressed() ? outer[i + 1] : outer[i] + K.innerNonZeroPtr()[i];
      for (int k = outer[i]; k < end; ++k)
        y.noalias() += value[k] * Eigen::Map<const Eigen::RowVectorXd>(Xr.data() + static_cast<Eigen::Index>(inner[k]) * m, m);
    }
  });
  return Y;
}

void refine_spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A,
                     const Eigen::SparseMatrix<double>& P, double shift, double mass_weight, const Eigen::MatrixXd& X0, int count,
                     double tolerance, Eigen::VectorXd& evals, Eigen::MatrixXd& evecs, SpectrumInfo* info) {
  const Eigen::Index m = X0.cols();
  if (count < 1 || count > m) throw computation_error("eigensolve", "refine_spectrum needs at least count start vectors");
  Eigen::SparseMatrix<double> shifted = P;
  for (Eigen::Index i = 0; i < A.size(); ++i) shifted.coeffRef(i, i) -= shift * A[i];
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> preconditioner(shifted);  // as laplace_spectrum's
  if (preconditioner.info() != Eigen::Success)
    throw computation_error("eigensolve", "the Cholesky factorisation of the preconditioner failed");

  // Rayleigh-Ritz on span(X0).
  Pair start{X0, symmetric_product(K, X0)};
  orthonormalise(A, start);
  Eigen::MatrixXd X = start.Z, KX = start.KZ;
  Eigen::VectorXd theta;
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(X.transpose() * KX);
    theta = eig.eigenvalues().head(m);
    X = X * eig.eigenvectors().leftCols(m);
    KX = KX * eig.eigenvectors().leftCols(m);
  }
  Pair previous;  // P: the last step's search directions (none at first)
  int iteration = 0, products = static_cast<int>(m);
  double worst = 0;
  const int max_iterations = 200;
  for (;; ++iteration) {
    const Eigen::MatrixXd MX = A.asDiagonal() * X;
    const Eigen::MatrixXd R = KX - MX * theta.asDiagonal();
    // The preconditioned residual T r estimates the eigenvector's error (its A-norm); the plain
    // residual r is dominated by tiny high-frequency components that the signature never sees.
    Eigen::MatrixXd TR = preconditioner.solve(R);
    if (mass_weight > 0) TR.noalias() += mass_weight * (A.cwiseInverse().asDiagonal() * R);
    std::vector<Eigen::Index> active;
    worst = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const double error = std::sqrt(TR.col(k).dot(A.cwiseProduct(TR.col(k))));
      if (k < count) worst = std::max(worst, error);
      if (error >= tolerance) active.push_back(k);
    }
    if (worst < tolerance || iteration == max_iterations) break;
    Pair W;
    W.Z.resize(R.rows(), static_cast<Eigen::Index>(active.size()));
    for (size_t c = 0; c < active.size(); ++c) W.Z.col(static_cast<Eigen::Index>(c)) = TR.col(active[c]);
    W.KZ = symmetric_product(K, W.Z);
    products += static_cast<int>(W.Z.cols());
    // S = [W, P], P restricted to the active columns (converged ones no longer steer the search).
    const Eigen::Index a = W.Z.cols(), p = previous.Z.cols() ? a : 0;
    Pair S{Eigen::MatrixXd(X.rows(), a + p), Eigen::MatrixXd(X.rows(), a + p)};
    S.Z.leftCols(a) = W.Z;
    S.KZ.leftCols(a) = W.KZ;
    for (Eigen::Index c = 0; c < p; ++c) {
      S.Z.col(a + c) = previous.Z.col(active[static_cast<size_t>(c)]);
      S.KZ.col(a + c) = previous.KZ.col(active[static_cast<size_t>(c)]);
    }
    project_out(X, KX, A, S);  // one pass: a second changed neither the iterations nor the accuracy measured
    orthonormalise(A, S);
    // Rayleigh-Ritz on span(X, S).
    const Eigen::Index s = S.Z.cols();
    Eigen::MatrixXd H(m + s, m + s);
    H.topLeftCorner(m, m) = X.transpose() * KX;
    H.topRightCorner(m, s) = X.transpose() * S.KZ;
    H.bottomRightCorner(s, s) = S.Z.transpose() * S.KZ;
    H.bottomLeftCorner(s, m) = H.topRightCorner(m, s).transpose();
    H = 0.5 * (H + H.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    const Eigen::MatrixXd Cx = eig.eigenvectors().topLeftCorner(m, m), Cs = eig.eigenvectors().bottomLeftCorner(s, m);
    theta = eig.eigenvalues().head(m);
    previous.Z = S.Z * Cs;
    previous.KZ = S.KZ * Cs;
    X = X * Cx + previous.Z;
    KX = KX * Cx + previous.KZ;
  }
  if (worst >= tolerance)
    throw computation_error("eigensolve", "the preconditioned eigensolver did not converge in " +
                                              std::to_string(max_iterations) + " iterations (relative residual " +
                                              std::to_string(worst) + "); try --belkin-eigensolver direct");
  const double max_residual = sorted_eigenpairs(K, A, theta.head(count), X.leftCols(count), evals, evecs);
  if (info) {
    info->iterations = iteration;
    info->operations = products;
    info->max_residual = max_residual;
    info->max_error_estimate = worst;
  }
}

CotanSpectrum cotan_spectrum(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int count, double shift) {
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  cotan_laplacian(V, F, K, A);
  return cotan_spectrum(std::move(K), std::move(A), count, shift);
}

CotanSpectrum cotan_spectrum(Eigen::SparseMatrix<double> K, Eigen::VectorXd A, int count, double shift) {
  CotanSpectrum c;
  c.K = std::move(K);
  c.A = std::move(A);
  laplace_spectrum(c.K, c.A, count, shift, c.values, c.vectors);
  return c;
}

void belkin_spectrum(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::SparseMatrix<double>& K,
                     const Eigen::VectorXd& A, double hs, int count, double shift, Eigen::VectorXd& evals,
                     Eigen::MatrixXd& evecs, SpectrumInfo* info, const CotanSpectrum* cotan) {
  constexpr int guard = 5;  // extra block vectors: the last wanted pairs converge faster
  constexpr double mass_weight = 0.75, tolerance = 5e-4;  // fewest iterations measured near 0.75
  const int starts = std::min<int>(count + guard, static_cast<int>(K.rows()) - 1);
  CotanSpectrum own;
  if (!cotan || cotan->vectors.cols() < starts) {
    own = cotan_spectrum(V, F, starts, shift);
    cotan = &own;
  }
  const double h = belkin_kernel_width(V, F, hs);
  refine_spectrum(K, A, cotan->K, shift, mass_weight * h * h / 4, cotan->vectors.leftCols(starts), count, tolerance,
                  evals, evecs, info);
}

}  // namespace gisym

#include "gisym/laplace_spectrum.h"

#include <Eigen/CholmodSupport>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <numeric>

#include "gisym/error.h"
#include "gisym/parallel.h"
#include "eigenpairs.h"

namespace gisym {
namespace {

// The shift-inverted operator of the generalised problem, made symmetric with M^(1/2):
//   y = M^(1/2) (K - shift M)^(-1) M^(1/2) x,
// whose largest eigenvalues nu give the eigenvalues of K phi = lambda M phi nearest the shift,
// lambda = shift + 1 / nu, with phi = M^(-1/2) y. One Cholesky factorisation serves every solve.
class ShiftInvertOperator {
 public:
  using Scalar = double;
  ShiftInvertOperator(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, double shift)
      : sqrt_mass_(A.cwiseSqrt()) {
    Eigen::SparseMatrix<double> shifted = K;
    for (Eigen::Index i = 0; i < A.size(); ++i) shifted.coeffRef(i, i) -= shift * A[i];
    solver_.compute(shifted);
  }
  bool ok() const { return solver_.info() == Eigen::Success; }
  Eigen::Index rows() const { return sqrt_mass_.size(); }
  Eigen::Index cols() const { return sqrt_mass_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    stop_point();
    y = sqrt_mass_.cwiseProduct(solver_.solve(sqrt_mass_.cwiseProduct(x)));
  }

 private:
  Eigen::VectorXd sqrt_mass_;
  // Simplicial: CHOLMOD's supernodal factorisation runs on the BLAS, whose kernels (OpenBLAS
  // picks them per CPU) sum in other orders on other CPUs (docs/development.md, "Reproducibility").
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver_;
};

}  // namespace

double sorted_eigenpairs(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, const Eigen::VectorXd& lambda,
                         const Eigen::MatrixXd& phi, Eigen::VectorXd& evals, Eigen::MatrixXd& evecs) {
  const Eigen::Index count = lambda.size();
  std::vector<int> order(static_cast<size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return lambda[a] < lambda[b]; });
  evals.resize(count);
  evecs.resize(phi.rows(), count);
  for (Eigen::Index k = 0; k < count; ++k) {
    evals[k] = lambda[order[static_cast<size_t>(k)]];
    Eigen::VectorXd v = phi.col(order[static_cast<size_t>(k)]);
    Eigen::Index arg;
    v.cwiseAbs().maxCoeff(&arg);  // first index of the largest magnitude
    if (v[arg] < 0) v = -v;
    evecs.col(k) = v;
  }
  // The residuals in blocks of columns, so that K phi's temporaries stay a few vectors wide.
  constexpr Eigen::Index block = 16;
  double max_residual = 0;
  for (Eigen::Index first = 0; first < count; first += block) {
    const Eigen::Index width = std::min(block, count - first);
    const Eigen::MatrixXd Kphi = symmetric_product(K, evecs.middleCols(first, width));
    for (Eigen::Index c = 0; c < width; ++c) {
      const Eigen::Index k = first + c;
      const Eigen::VectorXd Mv = A.cwiseProduct(evecs.col(k));
      const double residual = (Kphi.col(c) - evals[k] * Mv).norm() / ((std::abs(evals[k]) + 1.0) * Mv.norm());
      max_residual = std::max(max_residual, residual);
    }
  }
  return max_residual;
}

void laplace_spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A, int count, double shift,
                      Eigen::VectorXd& evals, Eigen::MatrixXd& evecs, SpectrumInfo* info) {
  const Eigen::Index n = K.rows();
  if (count < 1 || count >= n) throw computation_error("eigensolve", "cannot compute " + std::to_string(count) +
                                                          " eigenpairs of a " + std::to_string(n) + "-vertex mesh");
  if ((A.array() <= 0).any()) throw computation_error("eigensolve", "a vertex has no area");
  if (shift >= 0) throw computation_error("eigensolve", "the shift must be negative");
  ShiftInvertOperator op(K, A, shift);
  if (!op.ok()) throw computation_error("eigensolve", "the Cholesky factorisation of K - shift*M failed");

  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * count + 1, count + 20));
  Spectra::SymEigsSolver<ShiftInvertOperator> eigs(op, count, ncv);
  eigs.init();  // Spectra's fixed-seed start vector: runs are reproducible
  eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-10);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw computation_error("eigensolve", "Spectra did not converge for " + std::to_string(count) + " eigenpairs");

  const Eigen::VectorXd lambda = (1.0 / eigs.eigenvalues().array()).matrix() + Eigen::VectorXd::Constant(count, shift);
  const double max_residual =
      sorted_eigenpairs(K, A, lambda, A.cwiseSqrt().cwiseInverse().asDiagonal() * eigs.eigenvectors(), evals, evecs);
  if (info) {
    info->iterations = static_cast<int>(eigs.num_iterations());
    info->operations = static_cast<int>(eigs.num_operations());
    info->max_residual = max_residual;
  }
  if (!(max_residual < 1e-4))
    throw computation_error("eigensolve", "eigenpairs inaccurate (relative residual " + std::to_string(max_residual) + ")");
}

}  // namespace gisym

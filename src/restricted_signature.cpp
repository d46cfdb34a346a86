#include "gisym/restricted_signature.h"

#include <cmath>

namespace gisym {

int null_eigenvalues(const Eigen::VectorXd& evals) {
  if (evals.size() == 0) return 0;
  const double tiny = 1e-8 * evals.cwiseAbs().maxCoeff();
  int null = 1;
  while (null < evals.size() && std::abs(evals[null]) <= tiny) ++null;
  return null;
}

std::vector<int> non_repeated_eigenvalues(const Eigen::VectorXd& evals, double relative_tolerance, int count,
                                          std::vector<int>* dropped) {
  std::vector<int> kept;
  if (dropped) dropped->clear();
  const Eigen::Index n = evals.size();
  auto close = [&](Eigen::Index a, Eigen::Index b) {  // a < b
    return (evals[b] - evals[a]) <= relative_tolerance * std::abs(evals[b]);
  };
  // The last computed eigenvalue is never used: whether it repeats depends on the next one.
  const Eigen::Index first = null_eigenvalues(evals);
  for (Eigen::Index k = first; k + 1 < n && static_cast<int>(kept.size()) < count; ++k) {
    const bool repeated = (k > first && close(k - 1, k)) || close(k, k + 1);
    if (repeated) {
      if (dropped) dropped->push_back(static_cast<int>(k));
    } else {
      kept.push_back(static_cast<int>(k));
    }
  }
  return kept;
}

Eigen::MatrixXd restricted_signature(const Eigen::VectorXd& evals, const Eigen::MatrixXd& evecs,
                                     const std::vector<int>& indices) {
  Eigen::MatrixXd s(evecs.rows(), static_cast<Eigen::Index>(indices.size()));
  for (size_t c = 0; c < indices.size(); ++c)
    s.col(static_cast<Eigen::Index>(c)) = evecs.col(indices[c]) / std::sqrt(evals[indices[c]]);
  return s;
}

}  // namespace gisym

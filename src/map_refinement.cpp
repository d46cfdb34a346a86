#include "gisym/map_refinement.h"

#include <Eigen/SVD>
#include <algorithm>

#include "gisym/nearest_neighbors.h"
#include "gisym/symmetry_detection.h"

namespace gisym {
namespace {

// C = Phi_k^T A (Phi_k o T) over `on` (weights rescaled to the whole area), made orthogonal
// (U V^T of its SVD).
Eigen::MatrixXd functional_map(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const std::vector<int>& on,
                               const Eigen::VectorXi& image, int k) {
  Eigen::MatrixXd P(static_cast<Eigen::Index>(on.size()), k), Q(static_cast<Eigen::Index>(on.size()), k);
  double total = 0;
  for (const int v : on) total += A[v];
  for (size_t r = 0; r < on.size(); ++r) {
    const Eigen::Index i = static_cast<Eigen::Index>(r);
    P.row(i) = (A[on[r]] / total) * basis.row(on[r]).head(k);
    Q.row(i) = basis.row(image[i]).head(k);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(P.transpose() * Q, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// For each vertex of `from`, the vertex of `to` whose first k basis values are nearest to its
// own times C.
Eigen::VectorXi pointwise_map(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const std::vector<int>& from,
                              const std::vector<int>& to, int k, int checks) {
  RowMatrix targets(static_cast<Eigen::Index>(to.size()), k), queries(static_cast<Eigen::Index>(from.size()), k);
  for (size_t r = 0; r < to.size(); ++r) targets.row(static_cast<Eigen::Index>(r)) = basis.row(to[r]).head(k);
  for (size_t r = 0; r < from.size(); ++r)
    queries.row(static_cast<Eigen::Index>(r)) = basis.row(from[r]).head(k) * C;
  const NearestNeighbors tree(targets, checks);
  Eigen::VectorXi nearest;
  Eigen::VectorXd d2;
  tree.nearest(queries, nearest, d2);
  for (Eigen::Index r = 0; r < nearest.size(); ++r) nearest[r] = to[static_cast<size_t>(nearest[r])];
  return nearest;
}

std::vector<int> every_vertex(int n) {
  std::vector<int> all(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) all[static_cast<size_t>(v)] = v;
  return all;
}

}  // namespace

RefinedMap refine_map_on(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const std::vector<int>& on,
                         const Eigen::VectorXi& image, const MapRefinementOptions& options) {
  const int K = static_cast<int>(basis.cols());
  RefinedMap refined{image, {}};
  for (int k = std::min(std::max(options.first, 1), K);; k = std::min(k + std::max(options.step, 1), K)) {
    refined.C = functional_map(basis, A, on, refined.image, k);
    if (k == K) return refined;
    refined.image = pointwise_map(basis, refined.C, on, on, k, 0);
  }
}

Eigen::VectorXi map_from_functional_map(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, int checks) {
  const std::vector<int> all = every_vertex(static_cast<int>(basis.rows()));
  return pointwise_map(basis, C, all, all, static_cast<int>(basis.cols()), checks);
}

Eigen::VectorXi refine_symmetry_map(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const Eigen::VectorXi& map,
                                    const MapRefinementOptions& options) {
  const std::vector<int> on = sample_vertices(static_cast<int>(basis.rows()), options.samples);
  Eigen::VectorXi image(static_cast<Eigen::Index>(on.size()));
  for (size_t r = 0; r < on.size(); ++r) image[static_cast<Eigen::Index>(r)] = map[on[r]];
  return map_from_functional_map(basis, refine_map_on(basis, A, on, image, options).C, options.checks);
}

}  // namespace gisym

#include "gisym/map_refinement.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <memory>
#include <numeric>

#include "gisym/nearest_neighbors.h"
#include "gisym/parallel.h"
#include "gisym/symmetry_detection.h"

namespace gisym {
namespace {

// The orthogonal matrix nearest to M (k x k): U V^T of its SVD, computed as M (M^T M)^(-1/2)
// from the eigenvectors of M^T M, 4x faster than an SVD at k = 60; by the SVD when M is nearly
// singular (condition number over 1e4), where that inverse square root loses precision.
Eigen::MatrixXd nearest_orthogonal(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M.transpose() * M);
  const Eigen::VectorXd& s2 = eigen.eigenvalues();  // ascending: the squared singular values
  if (eigen.info() == Eigen::Success && s2.size() > 0 && s2[0] > 1e-8 * s2[s2.size() - 1])
    return M * (eigen.eigenvectors() * s2.cwiseSqrt().cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose());
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// The symmetric orthogonal matrix nearest to M (k x k): Q sign(L) Q^T, where (M + M^T) / 2 = Q L Q^T
// (tr(C M) = tr(C (M + M^T) / 2) for a symmetric C, largest with C's eigenvectors Q).
Eigen::MatrixXd nearest_involution(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen((M + M.transpose()) / 2);
  const Eigen::VectorXd signs = eigen.eigenvalues().unaryExpr([](double x) { return x < 0 ? -1.0 : 1.0; });
  return eigen.eigenvectors() * signs.asDiagonal() * eigen.eigenvectors().transpose();
}

// C = Phi_k^T A (Phi_k o T) over `on` (weights rescaled to the whole area), projected.
Eigen::MatrixXd functional_map(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const std::vector<int>& on,
                               const Eigen::VectorXi& image, int k, MapProjection projection) {
  const Eigen::VectorXd weights = A(on) / A(on).sum();
  const auto head = Eigen::seqN(0, k);
  const Eigen::MatrixXd M = basis(on, head).transpose() * weights.asDiagonal() * basis(image, head);
  return projection == MapProjection::Involution ? nearest_involution(M) : nearest_orthogonal(M);
}

// Rows of the first k basis functions at `vertices`, times C when given; then, when the
// orientation term is active, the orientation features (times their transform under C).
RowMatrix basis_rows(const Eigen::MatrixXd& basis, const std::vector<int>& vertices, int k,
                     const Eigen::MatrixXd* C = nullptr, const Orientation& orientation = {}) {
  const bool oriented = orientation.active(k);
  const Eigen::Index extra = oriented ? orientation.features->values.cols() : 0;
  RowMatrix rows(static_cast<Eigen::Index>(vertices.size()), k + extra);
  Eigen::MatrixXd G;
  if (oriented && C) G = orientation_transform(*C, orientation.features->functions, orientation.sign);
  for (size_t r = 0; r < vertices.size(); ++r) {
    const Eigen::Index i = static_cast<Eigen::Index>(r);
    rows.row(i).head(k) = basis.row(vertices[r]).head(k);
    if (oriented) rows.row(i).tail(extra) = orientation.features->values.row(vertices[r]);
  }
  // One product per part, not one per row (a row times C is a slow matrix-vector product).
  if (C) rows.leftCols(k) = rows.leftCols(k) * *C;
  if (C && oriented) rows.rightCols(extra) = rows.rightCols(extra) * G;
  return rows;
}

// map_among with the first k basis functions (all_pairs_nearest).
Eigen::VectorXi sample_map(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const std::vector<int>& on, int k,
                           const Orientation& orientation) {
  Eigen::VectorXi nearest, image(static_cast<Eigen::Index>(on.size()));
  Eigen::VectorXd squared_distance;
  all_pairs_nearest(basis_rows(basis, on, k, &C, orientation), basis_rows(basis, on, k, nullptr, orientation), nearest,
                    squared_distance);
  for (Eigen::Index r = 0; r < image.size(); ++r) image[r] = on[static_cast<size_t>(nearest[r])];
  return image;
}

}  // namespace

RefinedMap refine_map_on(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const std::vector<int>& on,
                         const Eigen::VectorXi& image, const MapRefinementOptions& options, const Orientation& orientation) {
  const int K = static_cast<int>(basis.cols());
  RefinedMap refined{image, {}};
  auto fixed_share = [&](const Eigen::VectorXi& map) {
    Eigen::Index fixed = 0;
    for (Eigen::Index r = 0; r < map.size(); ++r) fixed += map[r] == on[static_cast<size_t>(r)];
    return static_cast<double>(fixed) / static_cast<double>(std::max<Eigen::Index>(map.size(), 1));
  };
  for (int k = std::min(std::max(options.first, 1), K);; k = std::min(k + std::max(options.step, 1), K)) {
    refined.C = functional_map(basis, A, on, refined.image, k, options.projection);
    if (k == K) return refined;
    Eigen::VectorXi next = sample_map(basis, refined.C, on, k, orientation);
    if (options.collapse_stop > 0 && fixed_share(next) > options.collapse_stop &&
        fixed_share(refined.image) <= options.collapse_stop) {
      refined.C = functional_map(basis, A, on, refined.image, K, options.projection);
      return refined;
    }
    if (options.identity_stop > 0 && fixed_share(next) > options.identity_stop) {
      refined.image = Eigen::Map<const Eigen::VectorXi>(on.data(), static_cast<Eigen::Index>(on.size()));
      refined.C = Eigen::MatrixXd::Identity(K, K);
      refined.collapsed = true;
      return refined;
    }
    refined.image = std::move(next);
  }
}

Eigen::VectorXi map_among(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const std::vector<int>& on,
                          const Orientation& orientation) {
  return sample_map(basis, C, on, static_cast<int>(C.cols()), orientation);
}

Eigen::VectorXi map_from_functional_map(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const EdgeGraph& graph,
                                        const std::vector<int>& starts, double epsilon, const Orientation& orientation,
                                        const Eigen::VectorXi* initial) {
  const Eigen::Index n = basis.rows();
  const int K = static_cast<int>(basis.cols());
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  const RowMatrix rows = basis_rows(basis, all, K, nullptr, orientation);
  std::unique_ptr<NearestNeighbors> tree;
  RowMatrix start_rows;
  if (!initial) tree = std::make_unique<NearestNeighbors>(basis_rows(basis, starts, K, nullptr, orientation));
  else if (!starts.empty()) start_rows = basis_rows(basis, starts, K, nullptr, orientation);
  Eigen::VectorXi image(n);
  constexpr Eigen::Index block = 1 << 16;  // queries at a time, so that they are never all held
  // Descents from this many of the nearest starts, the best kept (docs/method.md, "Defaults").
  constexpr int descents = 4;
  for (Eigen::Index first = 0; first < n; first += block) {
    const Eigen::Index count = std::min(block, n - first);
    std::vector<int> block_vertices(static_cast<size_t>(count));
    std::iota(block_vertices.begin(), block_vertices.end(), static_cast<int>(first));
    const RowMatrix queries = basis_rows(basis, block_vertices, K, &C, orientation);
    Eigen::VectorXi nearest_start;  // with `initial` and `starts`: the start nearest to each query
    if (start_rows.rows() > 0) {
      Eigen::VectorXd squared_distance;
      all_pairs_nearest(queries, start_rows, nearest_start, squared_distance);
    }
    // The queries' descents, shared among the threads: each reads the tree and the graph only.
    parallel_for(count, 2048, [&](long begin, long end) {
      Eigen::MatrixXi from;  // the vertices each query descends from
      if (initial) {
        from.resize(end - begin, nearest_start.size() > 0 ? 2 : 1);
        from.col(0) = initial->segment(first + begin, end - begin);
        if (nearest_start.size() > 0)
          from.col(1) = nearest_start.segment(begin, end - begin).unaryExpr([&](int k) { return starts[static_cast<size_t>(k)]; });
      } else {
        tree->nearest(queries.middleRows(begin, end - begin), descents, from, epsilon);
        from = from.unaryExpr([&](int k) { return starts[static_cast<size_t>(k)]; });
      }
      for (Eigen::Index r = begin; r < end; ++r) {
        int image_r = -1;
        double image_d = 0;
        for (Eigen::Index c = 0; c < from.cols(); ++c) {
          int u = from(r - begin, c);
          double best = (rows.row(u) - queries.row(r)).squaredNorm();
          int next = u;
          bool moved = true;
          const auto consider = [&](int x) {
            const double d = (rows.row(x) - queries.row(r)).squaredNorm();
            if (d < best) best = d, next = x, moved = true;
          };
          // Downhill to the nearest of the one ring, then of the two ring (the embedding's
          // distance ripples at the scale of an edge).
          while (moved) {
            moved = false;
            const auto [begin1, end1] = graph.neighbours(u);
            for (const int* w = begin1; w != end1; ++w) consider(*w);
            if (!moved)
              for (const int* w = begin1; w != end1; ++w) {
                const auto [begin2, end2] = graph.neighbours(*w);
                for (const int* x = begin2; x != end2; ++x) consider(*x);
              }
            u = next;
          }
          if (image_r < 0 || best < image_d) image_r = u, image_d = best;
        }
        image[first + r] = image_r;
      }
    });
  }
  return image;
}

Eigen::VectorXi refine_symmetry_map(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const EdgeGraph& graph,
                                    const Eigen::VectorXi& map, const MapRefinementOptions& options,
                                    const Orientation& orientation) {
  const std::vector<int> on = sample_vertices(static_cast<int>(basis.rows()), options.samples);
  Eigen::VectorXi image(static_cast<Eigen::Index>(on.size()));
  for (size_t r = 0; r < on.size(); ++r) image[static_cast<Eigen::Index>(r)] = map[on[r]];
  // A C stopped before the map collapses (options.collapse_stop) is trusted only near that map.
  return map_from_functional_map(basis, refine_map_on(basis, A, on, image, options, orientation).C, graph,
                                 options.collapse_stop > 0 ? std::vector<int>{} : on, 0, orientation, &map);
}

}  // namespace gisym

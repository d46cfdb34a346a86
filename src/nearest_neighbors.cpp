#include "gisym/nearest_neighbors.h"

#include <flann/flann.hpp>

#include <algorithm>
#include <limits>
#include <vector>

#include "gisym/parallel.h"

namespace gisym {

struct NearestNeighbors::Impl {
  RowMatrix points;
  flann::Matrix<double> data;
  flann::Index<flann::L2<double>> index;
  explicit Impl(const RowMatrix& p)
      : points(p),
        data(points.data(), static_cast<size_t>(points.rows()), static_cast<size_t>(points.cols())),
        index(data, flann::KDTreeSingleIndexParams(32, /*reorder=*/true)) {
    index.buildIndex();
  }
};

NearestNeighbors::NearestNeighbors(const RowMatrix& points) : impl_(std::make_unique<Impl>(points)) {}
NearestNeighbors::~NearestNeighbors() = default;

namespace {

// FLANN's k nearest points of every query: idx and dist (squared), k per query, nearest first;
// in blocks of queries, with a stop_point() between them (each query's search is its own).
void search(flann::Index<flann::L2<double>>& index, const RowMatrix& queries, size_t k, double epsilon,
            std::vector<size_t>& idx, std::vector<double>& dist) {
  const size_t m = static_cast<size_t>(queries.rows());
  idx.resize(m * k);
  dist.resize(m * k);
  if (m == 0) return;
  const size_t cols = static_cast<size_t>(queries.cols()), block = size_t{1} << 12;
  const flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, static_cast<float>(epsilon), true);
  for (size_t first = 0; first < m; first += block) {
    stop_point();
    const size_t rows = std::min(block, m - first);
    flann::Matrix<double> q(const_cast<double*>(queries.data()) + first * cols, rows, cols);
    flann::Matrix<size_t> idx_m(idx.data() + first * k, rows, k);
    flann::Matrix<double> dist_m(dist.data() + first * k, rows, k);
    index.knnSearch(q, idx_m, dist_m, k, params);
  }
}

}  // namespace

void NearestNeighbors::nearest(const RowMatrix& queries, Eigen::VectorXi& index,
                               Eigen::VectorXd& squared_distance, double epsilon) const {
  std::vector<size_t> idx;
  std::vector<double> dist;
  search(impl_->index, queries, 1, epsilon, idx, dist);
  index.resize(queries.rows());
  squared_distance.resize(queries.rows());
  for (Eigen::Index r = 0; r < queries.rows(); ++r) {
    index[r] = static_cast<int>(idx[static_cast<size_t>(r)]);
    squared_distance[r] = dist[static_cast<size_t>(r)];
  }
}

void NearestNeighbors::nearest(const RowMatrix& queries, int k, Eigen::MatrixXi& index, double epsilon) const {
  const size_t kk = static_cast<size_t>(std::min<Eigen::Index>(k, impl_->points.rows()));
  std::vector<size_t> idx;
  std::vector<double> dist;
  search(impl_->index, queries, kk, epsilon, idx, dist);
  index.resize(queries.rows(), static_cast<Eigen::Index>(kk));
  for (Eigen::Index r = 0; r < queries.rows(); ++r)
    for (size_t c = 0; c < kk; ++c) index(r, static_cast<Eigen::Index>(c)) = static_cast<int>(idx[static_cast<size_t>(r) * kk + c]);
}

void NearestNeighbors::within(const RowMatrix& queries, double radius,
                              std::vector<std::vector<int>>& neighbours) const {
  const size_t m = static_cast<size_t>(queries.rows());
  std::vector<std::vector<size_t>> idx;
  std::vector<std::vector<double>> dist;
  flann::Matrix<double> q(const_cast<double*>(queries.data()), m, static_cast<size_t>(queries.cols()));
  flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true);
  impl_->index.radiusSearch(q, idx, dist, static_cast<float>(radius * radius), params);  // L2 is squared
  neighbours.assign(m, {});
  for (size_t r = 0; r < m; ++r) neighbours[r].assign(idx[r].begin(), idx[r].end());
}

void all_pairs_nearest(const RowMatrix& queries_in, const RowMatrix& points_in, Eigen::VectorXi& index,
                       Eigen::VectorXd& squared_distance) {
  using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMatrixF queries = queries_in.cast<float>(), points = points_in.cast<float>();
  const Eigen::VectorXf point_norms = points.rowwise().squaredNorm();
  const Eigen::Index m = queries.rows(), n = points.rows();
  // Blocks of 128 queries by 512 points: their products (256 KiB) stay in the cache between the
  // product and the minimum (1.5x faster than whole rows of 5000 points). The query blocks are
  // shared among the threads.
  const Eigen::Index query_block = 128, point_block = 512;
  index.setZero(m);
  squared_distance.resize(m);
  const auto search_blocks = [&](long begin, long end) {
    Eigen::MatrixXf dot(std::min(query_block, m), std::min(point_block, n));  // column j: point j's products
    Eigen::VectorXf nearest(dot.rows());
    for (Eigen::Index start = begin * query_block; start < std::min(m, end * query_block); start += query_block) {
      const Eigen::Index rows = std::min(query_block, m - start);
      nearest.head(rows).setConstant(std::numeric_limits<float>::infinity());
      int* best = index.data() + start;
      for (Eigen::Index first = 0; first < n; first += point_block) {
        const Eigen::Index cols = std::min(point_block, n - first);
        dot.topLeftCorner(rows, cols).noalias() =
            queries.middleRows(start, rows) * points.middleRows(first, cols).transpose();
        // Squared distances less each query's own |a|^2, which does not change its nearest point;
        // the running minimum over the points runs across the queries, a loop the compiler
        // vectorises (a minimum down each column would not be). The first nearest point is kept.
        for (Eigen::Index j = 0; j < cols; ++j) {
          const float* column = dot.col(j).data();
          const float norm = point_norms[first + j];
          const int point = static_cast<int>(first + j);
          for (Eigen::Index r = 0; r < rows; ++r) {
            const float distance = norm - 2.0f * column[r];
            const bool nearer = distance < nearest[r];
            nearest[r] = nearer ? distance : nearest[r];
            best[r] = nearer ? point : best[r];
          }
        }
      }
      for (Eigen::Index r = 0; r < rows; ++r)
        squared_distance[start + r] = (queries_in.row(start + r) - points_in.row(best[r])).squaredNorm();
    }
  };
  // A thread per at least 2^22 multiplications (about a millisecond; starting a thread costs tens
  // of microseconds): 3 blocks of queries among 1000 points in 15 dimensions.
  const long per_block = static_cast<long>(query_block * std::max<Eigen::Index>(n * queries.cols(), 1));
  parallel_for((m + query_block - 1) / query_block, ((1L << 22) + per_block - 1) / per_block, search_blocks);
}

}  // namespace gisym

#include "gisym/nearest_neighbors.h"

#include <flann/flann.hpp>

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

void NearestNeighbors::nearest(const RowMatrix& queries, Eigen::VectorXi& index,
                               Eigen::VectorXd& squared_distance, double epsilon) const {
  const size_t m = static_cast<size_t>(queries.rows());
  index.resize(queries.rows());
  squared_distance.resize(queries.rows());
  if (m == 0) return;
  const size_t k = 1;
  std::vector<size_t> idx(m * k);
  std::vector<double> dist(m * k);
  flann::Matrix<double> q(const_cast<double*>(queries.data()), m, static_cast<size_t>(queries.cols()));
  flann::Matrix<size_t> idx_m(idx.data(), m, k);
  flann::Matrix<double> dist_m(dist.data(), m, k);
  flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, static_cast<float>(epsilon), true);
  impl_->index.knnSearch(q, idx_m, dist_m, k, params);
  for (size_t r = 0; r < m; ++r) {
    index[static_cast<Eigen::Index>(r)] = static_cast<int>(idx[r * k]);
    squared_distance[static_cast<Eigen::Index>(r)] = dist[r * k];
  }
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

}  // namespace gisym

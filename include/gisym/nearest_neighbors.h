// Nearest neighbours in a signature space: a small wrapper around FLANN's single kd-tree, and
// the all-pairs search for small point sets.
#pragma once
#include <Eigen/Core>
#include <memory>

namespace gisym {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class NearestNeighbors {
 public:
  // Builds an exact kd-tree over the rows of `points` (n x dim). The points are copied.
  explicit NearestNeighbors(const RowMatrix& points);
  ~NearestNeighbors();
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  // For each row of `queries` (m x dim): the index of the nearest point and its squared distance.
  // The tree is built deterministically, so equal inputs give equal answers, ties included.
  // epsilon > 0 allows an answer up to (1 + epsilon) times farther than the nearest, which makes
  // queries far from every point (those of wrong sign sequences) much cheaper.
  void nearest(const RowMatrix& queries, Eigen::VectorXi& index, Eigen::VectorXd& squared_distance,
               double epsilon = 0) const;

  // For each row r of `queries`: the indices of its k nearest points, nearest first, in
  // index.row(r) (fewer columns if there are fewer points).
  void nearest(const RowMatrix& queries, int k, Eigen::MatrixXi& index, double epsilon = 0) const;

  // All points within `radius` (Euclidean) of row q of `queries`, for every q: neighbours[q].
  void within(const RowMatrix& queries, double radius, std::vector<std::vector<int>>& neighbours) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Nearest neighbours by comparing every query with every point: for each row of `queries`
// (m x dim), the index of the nearest row of `points` (n x dim; the first on ties) and its exact
// squared distance. |b|^2 - 2 a.b as one matrix product per block of queries, in single
// precision (twice the products per instruction): of two points whose squared distances differ by
// less than about 1e-7 (|a|^2 + |b|^2) either may be returned. Faster than a kd-tree among a few
// thousand points in dozens of dimensions, or in few dimensions for queries far from every point
// (those of wrong sign sequences).
void all_pairs_nearest(const RowMatrix& queries, const RowMatrix& points, Eigen::VectorXi& index,
                       Eigen::VectorXd& squared_distance);

}  // namespace gisym

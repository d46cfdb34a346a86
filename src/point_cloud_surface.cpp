#include "gisym/point_cloud_surface.h"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "gisym/error.h"
#include "gisym/nearest_neighbors.h"

namespace gisym {
namespace {

// Points far from the others relative to how far their own neighbours are from theirs (a local
// density test, so that a sparsely sampled region is not taken for outliers).
std::vector<char> inlier_points(const Eigen::MatrixXd& P, const PointCloudSurfaceOptions& options) {
  const Eigen::Index n = P.rows();
  std::vector<char> inlier(static_cast<size_t>(n), 1);
  const int k = options.outlier_neighbors;
  if (options.outlier_ratio <= 0 || k < 1 || n <= k + 1) return inlier;
  const RowMatrix points(P);
  const NearestNeighbors tree(points);
  Eigen::MatrixXi nearest;
  tree.nearest(points, k + 1, nearest);  // the point itself first
  Eigen::VectorXd isolation(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double sum = 0;
    for (int j = 1; j <= k; ++j) sum += (P.row(nearest(i, j)) - P.row(i)).norm();
    isolation[i] = sum / k;
  }
  std::vector<double> around(static_cast<size_t>(k));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int j = 1; j <= k; ++j) around[static_cast<size_t>(j - 1)] = isolation[nearest(i, j)];
    std::nth_element(around.begin(), around.begin() + k / 2, around.end());
    inlier[static_cast<size_t>(i)] = isolation[i] <= options.outlier_ratio * around[static_cast<size_t>(k / 2)];
  }
  return inlier;
}

// Whether the points span all three dimensions (the advancing front needs a 3D Delaunay
// triangulation: no flat or collinear sets).
bool spans_3d(const Eigen::MatrixXd& X) {
  if (X.rows() < 4) return false;
  const Eigen::MatrixXd centred = X.rowwise() - X.colwise().mean();
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred.transpose() * centred).eigenvalues();
  return spread[0] > 1e-18 * spread[2];  // ascending: the thinnest direction's variance against the widest's
}

}  // namespace

void point_cloud_surface(const std::string& file, const Eigen::MatrixXd& P, const PointCloudSurfaceOptions& options,
                         Eigen::MatrixXi& F) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const std::vector<char> inlier = inlier_points(P, options);
  std::vector<int> kept;
  std::vector<Kernel::Point_3> points;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (inlier[static_cast<size_t>(i)]) {
      kept.push_back(static_cast<int>(i));
      points.emplace_back(P(i, 0), P(i, 1), P(i, 2));
    }
  std::vector<std::array<std::size_t, 3>> facets;
  if (spans_3d(P(kept, Eigen::all))) CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(), std::back_inserter(facets));
  if (facets.empty()) throw input_error(file, "its " + std::to_string(P.rows()) + " points span no surface");
  F.resize(static_cast<Eigen::Index>(facets.size()), 3);
  for (size_t f = 0; f < facets.size(); ++f)
    for (int c = 0; c < 3; ++c) F(static_cast<Eigen::Index>(f), c) = kept[facets[f][static_cast<size_t>(c)]];
}

std::vector<int> grid_subsample(const Eigen::MatrixXd& P, int count) {
  const Eigen::Index n = P.rows();
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  if (n <= count || count < 1) return all;
  const Eigen::RowVector3d low = P.colwise().minCoeff();
  const double extent = (P.colwise().maxCoeff() - low).maxCoeff();
  // The cell of each point at cell size c, and the point kept in each occupied cell.
  const auto cells = [&](double c, std::unordered_map<std::uint64_t, int>* kept) {
    std::unordered_map<std::uint64_t, int> occupied;
    occupied.reserve(static_cast<size_t>(count) * 2);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::RowVector3d at = (P.row(i) - low) / c;
      const Eigen::Array<double, 1, 3> cell = at.array().floor();
      const std::uint64_t key = (static_cast<std::uint64_t>(cell[0]) << 42) | (static_cast<std::uint64_t>(cell[1]) << 21) |
                                static_cast<std::uint64_t>(cell[2]);
      const auto [slot, fresh] = occupied.emplace(key, static_cast<int>(i));
      if (kept && !fresh) {
        const double mine = (at.array() - cell - 0.5).matrix().squaredNorm();
        const Eigen::RowVector3d other = (P.row(slot->second) - low) / c;
        if (mine < (other.array() - cell - 0.5).matrix().squaredNorm()) slot->second = static_cast<int>(i);
      }
    }
    const size_t size = occupied.size();
    if (kept) *kept = std::move(occupied);
    return size;
  };
  // Bisection on the cell size between one cell (1 occupied) and cells 2^20 to a side (2^21 per
  // axis fits the key).
  double coarse = extent, fine = extent / (1 << 20);
  for (int step = 0; step < 40 && coarse / fine > 1 + 1e-6; ++step) {
    const double middle = std::sqrt(coarse * fine);
    (cells(middle, nullptr) <= static_cast<size_t>(count) ? coarse : fine) = middle;
  }
  std::unordered_map<std::uint64_t, int> kept;
  cells(coarse, &kept);
  std::vector<int> out;
  for (const auto& [key, i] : kept) out.push_back(i);
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::VectorXi nearest_kept_points(const VertexView& P, const std::vector<char>& kept) {
  std::vector<int> inside, outside;
  for (Eigen::Index i = 0; i < P.rows(); ++i) (kept[static_cast<size_t>(i)] ? inside : outside).push_back(static_cast<int>(i));
  Eigen::VectorXi proxy = Eigen::VectorXi::LinSpaced(P.rows(), 0, static_cast<int>(P.rows()) - 1);
  if (outside.empty()) return proxy;
  const NearestNeighbors tree(RowMatrix(P(inside, Eigen::all)));
  Eigen::VectorXi nearest;
  Eigen::VectorXd squared_distance;
  tree.nearest(RowMatrix(P(outside, Eigen::all)), nearest, squared_distance);
  for (size_t k = 0; k < outside.size(); ++k) proxy[outside[k]] = inside[static_cast<size_t>(nearest[static_cast<Eigen::Index>(k)])];
  return proxy;
}

}  // namespace gisym

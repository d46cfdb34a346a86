#include "gisym/laplacian.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numeric>
#include <vector>

#include "gisym/edge_graph.h"
#include "gisym/nearest_neighbors.h"

namespace gisym {

Eigen::VectorXd vertex_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd A = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d u = V.row(F(f, 1)) - V.row(F(f, 0)), w = V.row(F(f, 2)) - V.row(F(f, 0));
    const double third = u.cross(w).norm() / 6.0;
    for (int c = 0; c < 3; ++c) A[F(f, c)] += third;
  }
  return A;
}

double belkin_kernel_width(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs) {
  double edge_sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) edge_sum += (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm();
  return hs * edge_sum / (3.0 * static_cast<double>(F.rows()));
}

std::vector<std::vector<std::pair<int, double>>> belkin_neighbours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                                   double radius, bool geodesic,
                                                                   const std::vector<int>& rows) {
  std::vector<std::vector<std::pair<int, double>>> neighbours(rows.size());
  if (geodesic) {
    // Neighbours reached along the surface; the kernel still uses their Euclidean distance,
    // which within a few h is the geodesic one (edge paths zig-zag: they exceed it by up to
    // about 15%, hence the slack in the search radius).
    const EdgeGraph graph(V, F);
    std::vector<std::pair<int, double>> reached;
    for (size_t k = 0; k < rows.size(); ++k) {
      graph.within(rows[k], 1.25 * radius, reached);
      for (const auto& [j, path] : reached) {
        const double d = (V.row(rows[k]) - V.row(j)).norm();
        if (d < radius) neighbours[k].emplace_back(j, d);
      }
    }
  } else {
    const RowMatrix points = V;
    RowMatrix queries(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t k = 0; k < rows.size(); ++k) queries.row(static_cast<Eigen::Index>(k)) = V.row(rows[k]);
    std::vector<std::vector<int>> close;
    NearestNeighbors(points).within(queries, radius, close);
    for (size_t k = 0; k < rows.size(); ++k)
      for (const int j : close[k]) neighbours[k].emplace_back(j, (V.row(rows[k]) - V.row(j)).norm());
  }
  return neighbours;
}

void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs, double rho, bool geodesic,
                      Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
  A = vertex_areas(V, F);
  const double h = belkin_kernel_width(V, F, hs);
  const double scale = 4.0 / (M_PI * h * h * h * h);
  std::vector<int> all(static_cast<size_t>(V.rows()));
  std::iota(all.begin(), all.end(), 0);
  const auto neighbours = belkin_neighbours(V, F, rho * h, geodesic, all);

  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (A[i] == 0) continue;  // an unreferenced vertex has no area and no interaction
    for (const auto& [j, d] : neighbours[static_cast<size_t>(i)]) {
      if (j <= i || A[j] == 0) continue;
      const double d2 = d * d;
      const double w = std::exp(-d2 / (h * h)) * scale * A[i] * A[j];
      triplets.emplace_back(static_cast<int>(i), j, -w);
      triplets.emplace_back(j, static_cast<int>(i), -w);
      diagonal[i] += w;
      diagonal[j] += w;
    }
  }
  for (Eigen::Index i = 0; i < V.rows(); ++i) triplets.emplace_back(static_cast<int>(i), static_cast<int>(i), diagonal[i]);
  K.resize(V.rows(), V.rows());
  K.setFromTriplets(triplets.begin(), triplets.end());
}

void cotan_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::SparseMatrix<double>& K,
                     Eigen::VectorXd& A) {
  A = vertex_areas(V, F);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(F.rows()) * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c faces the edge (c+1, c+2).
      const int o = F(f, c), a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      const Eigen::Vector3d u = V.row(a) - V.row(o), w = V.row(b) - V.row(o);
      const double half_cot = 0.5 * u.dot(w) / u.cross(w).norm();
      triplets.emplace_back(a, b, -half_cot);
      triplets.emplace_back(b, a, -half_cot);
      triplets.emplace_back(a, a, half_cot);
      triplets.emplace_back(b, b, half_cot);
    }
  K.resize(V.rows(), V.rows());
  K.setFromTriplets(triplets.begin(), triplets.end());
}

}  // namespace gisym

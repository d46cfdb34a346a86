#include "gisym/laplacian.h"

#include <Eigen/Geometry>

#include <cmath>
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

void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs, double rho, bool geodesic,
                      Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
  A = vertex_areas(V, F);
  double edge_sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) edge_sum += (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm();
  const double h = hs * edge_sum / (3.0 * static_cast<double>(F.rows()));
  const double scale = 4.0 / (M_PI * h * h * h * h);

  // neighbours[i]: (j, d_ij) for every j within rho * h.
  std::vector<std::vector<std::pair<int, double>>> neighbours(static_cast<size_t>(V.rows()));
  if (geodesic) {
    // Neighbours reached along the surface; the kernel still uses their Euclidean distance,
    // which within a few h is the geodesic one (edge paths zig-zag: they exceed it by up to
    // about 15%, hence the slack in the search radius).
    const EdgeGraph graph(V, F);
    std::vector<std::pair<int, double>> reached;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      graph.within(static_cast<int>(i), 1.25 * rho * h, reached);
      for (const auto& [j, path] : reached) {
        const double d = (V.row(i) - V.row(j)).norm();
        if (d < rho * h) neighbours[static_cast<size_t>(i)].emplace_back(j, d);
      }
    }
  } else {
    const RowMatrix points = V;
    std::vector<std::vector<int>> close;
    NearestNeighbors(points).within(points, rho * h, close);
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (const int j : close[static_cast<size_t>(i)])
        neighbours[static_cast<size_t>(i)].emplace_back(j, (V.row(i) - V.row(j)).norm());
  }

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

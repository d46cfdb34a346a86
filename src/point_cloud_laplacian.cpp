#include "gisym/point_cloud_laplacian.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <Eigen/Eigenvalues>

#include <vector>

#include "gisym/nearest_neighbors.h"
#include "gisym/parallel.h"

namespace gisym {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase>>;

// One fan triangle: its corners (point indices) and their 2D coordinates in the fan's plane.
struct FanTriangle {
  int corner[3];
  Eigen::Vector2d x[3];
};

// The fan of point `nearest(0)` (itself first, then its neighbours), in its neighbourhood's plane.
std::vector<FanTriangle> fan(const Eigen::MatrixXd& P, const Eigen::RowVectorXi& nearest) {
  const Eigen::Index k = nearest.size();
  Eigen::MatrixXd X = P(nearest, Eigen::all);
  const Eigen::RowVector3d centre = X.colwise().mean();
  X.rowwise() -= centre;
  // The plane: the two widest directions (eigenvalues ascending).
  const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(X.transpose() * X).eigenvectors();
  std::vector<std::pair<Kernel::Point_2, int>> points;
  for (Eigen::Index r = 0; r < k; ++r) points.emplace_back(Kernel::Point_2(X.row(r).dot(axes.col(2)), X.row(r).dot(axes.col(1))), static_cast<int>(r));
  const Delaunay dt(points.begin(), points.end());
  std::vector<FanTriangle> out;
  Delaunay::Vertex_handle at;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() == 0) at = v;
  if (at == Delaunay::Vertex_handle()) return out;  // a duplicate of a neighbour
  const auto first = dt.incident_faces(at);
  auto face = first;
  do {
    if (!dt.is_infinite(face)) {
      FanTriangle t;
      for (int c = 0; c < 3; ++c) {
        const auto& p = face->vertex(c)->point();
        t.corner[c] = nearest[face->vertex(c)->info()];
        t.x[c] = Eigen::Vector2d(p.x(), p.y());
      }
      out.push_back(t);
    }
  } while (++face != first);
  return out;
}

}  // namespace

void point_cloud_laplacian(const Eigen::MatrixXd& P, int neighbors, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A,
                           double& mean_edge, Eigen::MatrixXi* fans_out) {
  const Eigen::Index n = P.rows();
  const RowMatrix points(P);
  Eigen::MatrixXi nearest;
  NearestNeighbors(points).nearest(points, neighbors + 1, nearest);  // the point itself first
  std::vector<std::vector<FanTriangle>> fans(static_cast<size_t>(n));
  parallel_for(n, 256, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      Eigen::RowVectorXi row = nearest.row(i);
      if (row[0] != i)  // a duplicate point found first: put the point itself first
        for (Eigen::Index c = 1; c < row.size(); ++c)
          if (row[c] == i) std::swap(row[0], row[c]);
      fans[static_cast<size_t>(i)] = fan(P, row);
    }
  });
  // Assembled in point order, so the sums do not depend on the threads.
  std::vector<Eigen::Triplet<double>> triplets;
  A = Eigen::VectorXd::Zero(n);
  double edge_sum = 0;
  long edges = 0;
  for (const auto& triangles : fans)
    for (const FanTriangle& t : triangles) {
      const double area = std::abs((t.x[1] - t.x[0]).x() * (t.x[2] - t.x[0]).y() -
                                   (t.x[1] - t.x[0]).y() * (t.x[2] - t.x[0]).x()) / 2;
      if (!(area > 0)) continue;
      for (int c = 0; c < 3; ++c) {
        // The angle at corner c faces the edge (a, b); a third of its half cotangent.
        const int o = c, a = (c + 1) % 3, b = (c + 2) % 3;
        const Eigen::Vector2d u = t.x[a] - t.x[o], w = t.x[b] - t.x[o];
        const double w_ab = u.dot(w) / (2 * area) / 6;  // cot = u.w / |u x w|, |u x w| = 2 area
        const int i = t.corner[a], j = t.corner[b];
        triplets.emplace_back(i, j, -w_ab);
        triplets.emplace_back(j, i, -w_ab);
        triplets.emplace_back(i, i, w_ab);
        triplets.emplace_back(j, j, w_ab);
        A[t.corner[c]] += area / 9;
        edge_sum += (t.x[a] - t.x[b]).norm();
        ++edges;
      }
    }
  K.resize(n, n);
  K.setFromTriplets(triplets.begin(), triplets.end());
  mean_edge = edges > 0 ? edge_sum / static_cast<double>(edges) : 0;
  if (fans_out) {
    long count = 0;
    for (const auto& triangles : fans) count += static_cast<long>(triangles.size());
    fans_out->resize(count, 3);
    Eigen::Index row = 0;
    for (const auto& triangles : fans)
      for (const FanTriangle& t : triangles) {
        for (int c = 0; c < 3; ++c) (*fans_out)(row, c) = t.corner[c];
        ++row;
      }
  }
}

}  // namespace gisym

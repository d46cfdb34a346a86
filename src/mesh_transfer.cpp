#include "gisym/mesh_transfer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <vector>

#include "gisym/nearest_neighbors.h"
#include "gisym/parallel.h"
#include "vertex_faces.h"

namespace gisym {
namespace {

// The point of triangle (a, b, c) nearest to p, as barycentric coordinates (Ericson, Real-Time
// Collision Detection, 5.1.5: by the Voronoi regions of its corners and edges).
Eigen::Vector3d nearest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return {1 - v - w, v, w};
}

}  // namespace

MeshTransfer mesh_transfer(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Vc, const Eigen::MatrixXi& Fc) {
  const Eigen::Index n = V.rows(), nc = Vc.rows();
  const VertexFaces around = vertex_faces(Fc, nc);  // the triangles around each coarse vertex

  MeshTransfer out;
  out.coarse.resize(n);
  Eigen::VectorXi nearest;
  Eigen::VectorXd d2;
  NearestNeighbors(RowMatrix(Vc)).nearest(RowMatrix(V), nearest, d2);
  std::vector<Eigen::Triplet<double>> weights;
  weights.reserve(static_cast<size_t>(3 * n));
  for (Eigen::Index v = 0; v < n; ++v) {
    if (v % 4096 == 0) stop_point();
    const Eigen::Vector3d p = V.row(v).transpose();
    const int c = nearest[v];
    double best = std::numeric_limits<double>::infinity();
    int best_face = -1;
    Eigen::Vector3d best_weights(1, 0, 0);
    for (int k = around.offsets[static_cast<size_t>(c)]; k < around.offsets[static_cast<size_t>(c) + 1]; ++k) {
      const int f = around.faces[static_cast<size_t>(k)];
      const Eigen::Vector3d a = Vc.row(Fc(f, 0)).transpose(), b = Vc.row(Fc(f, 1)).transpose(),
                            e = Vc.row(Fc(f, 2)).transpose();
      const Eigen::Vector3d w = nearest_on_triangle(p, a, b, e);
      const double d = (w[0] * a + w[1] * b + w[2] * e - p).squaredNorm();
      if (d < best) best = d, best_face = f, best_weights = w;
    }
    if (best_face < 0) {  // a vertex of Vc that no triangle uses: its value
      weights.emplace_back(static_cast<int>(v), c, 1.0);
      out.coarse[v] = c;
      continue;
    }
    Eigen::Index largest;
    best_weights.maxCoeff(&largest);
    out.coarse[v] = Fc(best_face, largest);
    for (int k = 0; k < 3; ++k)
      if (best_weights[k] != 0) weights.emplace_back(static_cast<int>(v), Fc(best_face, k), best_weights[k]);
  }
  out.interpolation.resize(n, nc);
  out.interpolation.setFromTriplets(weights.begin(), weights.end());
  NearestNeighbors(RowMatrix(V)).nearest(RowMatrix(Vc), out.fine, d2);
  return out;
}

Eigen::VectorXi transferred_map(const MeshTransfer& transfer, const Eigen::VectorXi& Tc) {
  Eigen::VectorXi map(transfer.coarse.size());
  for (Eigen::Index v = 0; v < map.size(); ++v) map[v] = transfer.fine[Tc[transfer.coarse[v]]];
  return map;
}

}  // namespace gisym

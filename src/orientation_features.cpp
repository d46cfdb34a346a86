#include "gisym/orientation_features.h"

#include <Eigen/Geometry>

#include "gisym/laplacian.h"

namespace gisym {

OrientationFeatures orientation_features(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         const Eigen::MatrixXd& basis, int functions) {
  OrientationFeatures out;
  out.functions = std::min<int>(functions, static_cast<int>(basis.cols()));
  const int m = out.functions, pairs = m * (m - 1) / 2;
  out.values = Eigen::MatrixXd::Zero(V.rows(), pairs);
  if (pairs == 0) return out;
  const Eigen::VectorXd A = vertex_areas(V, F);
  Eigen::MatrixXd gradient(3, m);
  Eigen::VectorXd g(pairs);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
    const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
    const double twice_area = cross.norm();
    if (!(twice_area > 0)) continue;
    const Eigen::Vector3d n = cross / twice_area;
    // grad f = sum_c f_c (n x e_c) / (2 area), e_c the edge opposite corner c, counter-clockwise.
    const Eigen::Vector3d r0 = n.cross(p2 - p1), r1 = n.cross(p0 - p2), r2 = n.cross(p1 - p0);
    for (int i = 0; i < m; ++i)
      gradient.col(i) = (basis(F(f, 0), i) * r0 + basis(F(f, 1), i) * r1 + basis(F(f, 2), i) * r2) / twice_area;
    int k = 0;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) g[k++] = n.dot(Eigen::Vector3d(gradient.col(i)).cross(Eigen::Vector3d(gradient.col(j))));
    const double third = twice_area / 6.0;  // each corner's share of the triangle's area
    for (int c = 0; c < 3; ++c) out.values.row(F(f, c)) += third * g.transpose();
  }
  double energy = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (A[v] > 0) {
      out.values.row(v) /= A[v];
      energy += A[v] * out.values.row(v).squaredNorm();
    }
  if (energy > 0) out.values *= std::sqrt(static_cast<double>(m) / energy);
  return out;
}

Eigen::MatrixXd orientation_transform(const Eigen::MatrixXd& C, int functions, int sign) {
  const int m = functions, pairs = m * (m - 1) / 2;
  Eigen::MatrixXd G(pairs, pairs);
  int p = 0;
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j, ++p) {
      int q = 0;
      for (int a = 0; a < m; ++a)
        for (int b = a + 1; b < m; ++b, ++q) G(q, p) = sign * (C(a, i) * C(b, j) - C(b, i) * C(a, j));
    }
  return G;
}

}  // namespace gisym

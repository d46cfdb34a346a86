// Stage 2: discrete Laplace-Beltrami operators. Both give the generalised eigenproblem
//   K phi = lambda M phi,  K symmetric positive semidefinite (the stiffness, minus the paper's M),
//   M = diag(A) the lumped mass (A_i = a third of the area of the faces around vertex i).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <utility>
#include <vector>

namespace gisym {

// The lumped (barycentric) vertex areas A (#V): a third of the area of the incident faces.
Eigen::VectorXd vertex_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Belkin-Sun-Wang mesh Laplacian (SoCG 2008) with its authors' constants: kernel width
// h = hs * mean edge length, pairs of vertices closer than rho * h interact with
//   W_ij = exp(-d_ij^2 / h^2) * 4 / (pi h^4) * A_i * A_j,   K = diag(sum_j W_ij) - W.
// d_ij is the Euclidean distance. With `geodesic`, only pairs connected along the surface within
// about rho * h interact (edge paths; close to its authors' geodesic variant), so that parts that
// touch only in space (an arm resting near the torso) are not bridged; without, every pair
// closer than rho * h in space does (the paper's).
// Inputs: V (#V x 3), F (#F x 3). Outputs: K (#V x #V, symmetric PSD), A (#V).
// Units: eigenvalues in 1 / length^2 (scale the mesh to area 1 first for scale-free values).
void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs, double rho, bool geodesic,
                      Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A);

// The same with the areas A (#V) and the kernel width h given (a point cloud's: point_cloud_laplacian()).
void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& A, double h, double rho,
                      bool geodesic, Eigen::SparseMatrix<double>& K);

// The kernel width h of belkin_laplacian(): hs times the mean edge length of F on V.
double belkin_kernel_width(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs);

// The vertices that interact with each vertex of `rows` in belkin_laplacian(): for rows[k],
// result[k] holds every (j, d_ij) with Euclidean distance d_ij < radius (j = rows[k] included),
// restricted with `geodesic` to vertices reached along the surface.
std::vector<std::vector<std::pair<int, double>>> belkin_neighbours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                                   double radius, bool geodesic,
                                                                   const std::vector<int>& rows);

// Cotangent Laplacian (Pinkall-Polthier): K_ij = -(cot a_ij + cot b_ij) / 2, K_ii = -sum_j K_ij.
// Outputs K (#V x #V, symmetric PSD on Delaunay-like meshes) and the lumped areas A (#V).
void cotan_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::SparseMatrix<double>& K,
                     Eigen::VectorXd& A);

}  // namespace gisym

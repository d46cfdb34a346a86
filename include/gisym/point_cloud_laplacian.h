// Stage 2 for a point cloud: a cotangent Laplacian and vertex areas built from the points
// themselves, not from the surface reconstructed over them, whose triangles a noisy cloud
// makes jagged (their area grows by half at a noise of 0.7 point spacings).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace gisym {

// Each point's fan: the triangles at it of the 2D Delaunay triangulation of it and its
// `neighbors` nearest points, projected onto their best-fit plane (Belkin, Sun & Wang 2009's
// local meshing). The fans' union, each triangle weighted 1/3 (it is in up to three fans; Sharp &
// Crane 2020's tufted cover), in its plane's coordinates, gives the cotangent weights and
// barycentric areas.
// Inputs: P (#P x 3), neighbors >= 3. Outputs: K (#P x #P, symmetric, row sums 0, off-diagonal
// entries <= 0 up to rounding), A (#P, a point's share of the fans' area), mean_edge (the mean
// length of the fans' edges in their planes: the point spacing, for belkin_kernel_width), and
// `fans` when given: every fan's triangles (#fans x 3, point indices; each triangle once a fan it
// is in), whose edges join each point to its local Delaunay neighbours.
void point_cloud_laplacian(const Eigen::MatrixXd& P, int neighbors, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A,
                           double& mean_edge, Eigen::MatrixXi* fans = nullptr);

}  // namespace gisym

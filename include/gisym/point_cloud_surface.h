// Stage 1a': a triangle surface over a point cloud, so that a cloud goes through the mesh
// pipeline unchanged (Laplacian, geodesics, orientation features, maps) and keeps its points.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "gisym/validate_mesh.h"  // VertexView

namespace gisym {

// How the surface is made (defaults measured in benchmarks/points.md, docs/method.md "Point clouds").
struct PointCloudSurfaceOptions {
  int outlier_neighbors = 8;      // a point's isolation: its mean distance to this many nearest points ...
  double outlier_ratio = 2.5;     // ... left out when above this many times its neighbours' median isolation (0: never)
};

// Triangles over the points P (#P x 3): outliers left out, then CGAL's advancing-front surface
// reconstruction (Cohen-Steiner & Da, 2004) of the others, which interpolates: every corner of F
// (#F x 3, 0-based) is a point of P, in P's order. Points it leaves out (outliers, duplicates,
// some in thin or noisy parts) are used by no triangle. Throws gisym::Error (Input) naming `file`
// when the points span no surface (fewer than 4 of them, or all in a plane or on a line).
void point_cloud_surface(const std::string& file, const Eigen::MatrixXd& P, const PointCloudSurfaceOptions& options,
                         Eigen::MatrixXi& F);

// An even subsample of at most `count` points of P (#P x 3): one point a cell of the coarsest
// cubic grid found, by bisection of its cell size, to hold no more than `count` occupied cells
// (the point nearest its cell's centre, the lower index on ties), in ascending order. All of P's
// points when it has no more than `count`, or `count` < 1.
std::vector<int> grid_subsample(const Eigen::MatrixXd& P, int count);

// For each point i of P (#P x 3): i itself when kept[i], else the nearest point that is kept
// (exact, by a kd-tree; ties to the lower index). The stand-in of the points off a surface, for
// their maps and their geodesics. At least one point must be kept.
Eigen::VectorXi nearest_kept_points(const VertexView& P, const std::vector<char>& kept);

}  // namespace gisym

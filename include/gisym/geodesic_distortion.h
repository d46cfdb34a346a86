// Stage 7a: how far a map is from an isometry, from geodesic distances on the mesh's edge graph.
#pragma once
#include <Eigen/Core>
#include <map>
#include <vector>

namespace gisym {

// Shortest-path distances along the edges of F from `source` to every vertex (Dijkstra), in the
// units of V. On a fine mesh they exceed the true geodesic distance by a few per cent, alike for
// every pair, which is harmless when comparing distances with each other.
Eigen::VectorXd edge_distances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int source);

// Geodesic distortion of a map T: the mean over p in `sources` and q in `targets` of
// |g(p, q) - g(T(p), T(q))|, divided by sqrt(total area). 0 for an isometry. Distance fields are
// cached per source vertex, so evaluating many maps on one mesh is cheap.
class GeodesicDistortion {
 public:
  GeodesicDistortion(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::vector<int> sources,
                     std::vector<int> targets);
  double operator()(const Eigen::VectorXi& map);

 private:
  const Eigen::VectorXd& field(int source);
  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  std::vector<int> sources_, targets_;
  double scale_;
  std::map<int, Eigen::VectorXd> fields_;
};

}  // namespace gisym

// Shortest paths along a mesh's edges (Dijkstra): the geodesic neighbourhoods of the
// Belkin-Sun-Wang Laplacian's geodesic variant and the distances of the distortion check.
#pragma once
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace gisym {

class EdgeGraph {
 public:
  // The edges of the triangles F on V (#V x 3); each edge weighs its Euclidean length.
  EdgeGraph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

  // Every vertex whose edge-path distance from `source` is below `radius`, with that distance,
  // in the order Dijkstra settles them (source first). On a fine mesh edge paths exceed true
  // geodesics by a few per cent.
  void within(int source, double radius, std::vector<std::pair<int, double>>& reached) const;

  // Edge-path distances from `source` to every vertex (infinity where unreachable).
  Eigen::VectorXd distances(int source) const;

  // Edge-path distances from several sources at once: min over u of start[u] + path(u, v), for
  // every vertex v (start: one entry a vertex, infinity for those that are not sources).
  Eigen::VectorXd distances(const Eigen::VectorXd& start) const;

  // The vertices joined to v by an edge: [first, second).
  std::pair<const int*, const int*> neighbours(int v) const {
    return {neighbours_.data() + offsets_[static_cast<size_t>(v)], neighbours_.data() + offsets_[static_cast<size_t>(v) + 1]};
  }

 private:
  std::vector<int> offsets_, neighbours_;  // compressed adjacency
  std::vector<double> lengths_;
  mutable std::vector<double> scratch_;  // tentative distances of within(), kept at infinity between calls
  mutable std::vector<std::pair<double, int>> heap_;  // within()'s heap storage, reused
};

}  // namespace gisym

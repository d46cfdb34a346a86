// Stage 7a: how far a map is from an isometry, from geodesic distances on the mesh's edge graph.
#pragma once
#include <Eigen/Core>
#include <map>
#include <mutex>
#include <vector>

#include "gisym/edge_graph.h"

namespace gisym {

// Geodesic distortion of a map T: the mean over p in `sources` and q in `targets` of
// |g(p, q) - g(T(p), T(q))|, divided by sqrt(total area), g the edge-path distance (EdgeGraph;
// a few per cent above the true geodesic, alike for both terms). 0 for an isometry. Fields are
// cached per source vertex, so evaluating many maps on one mesh is cheap; maps may be evaluated
// from several threads at once.
class GeodesicDistortion {
 public:
  GeodesicDistortion(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::vector<int> sources,
                     std::vector<int> targets);
  double operator()(const Eigen::VectorXi& map);
  // The mesh's edge graph the distances run on.
  const EdgeGraph& graph() const { return graph_; }

 private:
  const Eigen::VectorXd& field(int source);
  EdgeGraph graph_;
  std::vector<int> sources_, targets_;
  double scale_;
  std::map<int, Eigen::VectorXd> fields_;
  std::mutex fields_mutex_;  // guards fields_ (not the fields: a field, once in, never changes)
};

}  // namespace gisym

// Stage 7b: how much of a shape a map leaves in place as a region, from the mesh's edge graph.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "gisym/edge_graph.h"

namespace gisym {

// The share of the sample vertices (area-weighted) in a region that a map T leaves in place:
// sample v counts when every sample within `radius` of v (edge-path distance), v included, has
// its image within `radius` of itself. An isometry other than the identity fixes no region: a
// reflection moves the points at distance x from its plane by 2x, so the samples it keeps near
// themselves form a band that holds no ball of the radius; a mixture of a symmetry with the
// identity on an arm holds the arm. Unlike the share of exactly fixed samples, it does not count
// the samples on (or, on a subsample, next to) the plane of a correct reflection.
class FixedRegion {
 public:
  // graph: the mesh's edges; samples: vertex indices; weights: their areas; radius: in the mesh's
  // units; wide: whether agreement() will be asked within twice the radius (balls of 4x the area).
  FixedRegion(const EdgeGraph& graph, const std::vector<int>& samples, const Eigen::VectorXd& weights, double radius,
              bool wide = true);
  // image[r] = T(samples[r]), a vertex index.
  double operator()(const Eigen::VectorXi& image) const;
  // The share of the samples (area-weighted) where two maps agree: b[r] within the radius (with
  // `wide`, twice the radius) of a[r], which must be a sample to agree. a = the samples
  // themselves: the share a map b moves by less than that. With `stride` > 1, on every
  // stride-th sample only (a quick test). `wide` needs a FixedRegion built wide.
  double agreement(const Eigen::VectorXi& a, const Eigen::VectorXi& b, int stride = 1, bool wide = false) const;

 private:
  bool near(int r, int v, bool wide) const;  // vertex v within the radius (or twice it) of sample r

  std::vector<std::vector<int>> near_vertices_;  // per sample, the vertices within the radius, sorted
  std::vector<std::vector<int>> wide_vertices_;  // ... and the others within twice the radius
  std::vector<std::vector<int>> near_samples_;   // ... and the samples within the radius (positions)
  Eigen::VectorXd weights_;
  bool wide_;
  std::vector<int> position_;  // per vertex, its position among the samples (-1: not one)
};

}  // namespace gisym

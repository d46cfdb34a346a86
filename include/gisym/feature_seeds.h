// Stage 5a: start maps for a shape's symmetries from correspondences of its feature points, for
// the symmetry group (symmetry_group.h). A sign sequence describes only a symmetry that keeps or
// negates each eigenfunction; a rotation by 2 pi / n acts inside repeated eigenspaces, and only
// where its points go tells it apart. The features are the maxima of the heat kernel signature
// (Sun, Ovsjanikov & Guibas 2009); every way of mapping three of them onto three others that
// keeps their signatures and geodesic distances gives a start map, refined as any other.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "gisym/edge_graph.h"

namespace gisym {

// Every field is an option of `gisym detect`; its default is defined here and nowhere else.
struct FeatureSeedOptions {
  // At most this many features, the largest maxima of the heat kernel signature first (0: no
  // feature seeds, no group search beyond compositions) ...
  int features = 16;
  // ... each the largest within this edge-path distance (the mesh has area 1) ...
  double radius = 0.1;
  // ... of the signature at time t = this / lambda_1 (lambda_1 the first non-zero eigenvalue).
  double heat_time = 1.0;
  // Features correspond when their signatures differ by at most this share of the larger ...
  double signature_tolerance = 0.15;
  // ... and their edge-path distances to corresponding features by at most this (both wide
  // enough for the mirror of a scanned or posed shape: docs/method.md, "The symmetry group").
  double distance_tolerance = 0.06;
  // At most this many start maps (the most consistent correspondences first).
  int max_seeds = 96;
};

struct FeatureSeeds {
  std::vector<int> features;          // vertices, the largest signature first
  std::vector<Eigen::VectorXi> maps;  // per start map: the image of each of `on`, as a position in `on`
};

// graph: the mesh's edges (area 1); basis: #V x K eigenfunctions (A-orthonormal, non-constant,
// ascending eigenvalues `eigenvalues`); on: the vertices the start maps are given on. Anchors
// are each feature and its two nearest; each correspondence of three anchors that keeps the
// signatures and the distances (within the tolerances) is extended to every feature it fits,
// and maps a vertex of `on` to the vertex of `on` whose distances to the corresponding features
// are nearest to its own. The identity's correspondence is left out.
FeatureSeeds feature_seeds(const EdgeGraph& graph, const Eigen::MatrixXd& basis, const Eigen::VectorXd& eigenvalues,
                           const std::vector<int>& on, const FeatureSeedOptions& options = {});

}  // namespace gisym

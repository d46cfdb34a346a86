// Stage 1c: an order of the vertices that does not depend on how the input numbers them, for
// every subsample the detection and the final maps take (docs/development.md, "Reproducibility").
#pragma once
#include <Eigen/Core>
#include <vector>

namespace gisym {

// V (#V x 3), F (#F x 3): a mesh scaled to unit area. Returns a permutation of 0..#V-1 sorted by
// a hash of each vertex's one-ring area and one-ring sum of squared edge lengths, both rounded to
// 20 significant bits (rounding noise of 1e-15 flips a vertex's hash about once in 1e9). So the
// order moves with the vertices under a renumbering and a rigid motion or scale; along it any
// stride is a spatially random sample. Vertices equal in both (the mirror twins of an exactly
// symmetric mesh) keep their input order among themselves.
std::vector<int> intrinsic_vertex_order(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// The first `count` of `items` (all of them when count >= its size): the subsample every stage
// takes of a list in intrinsic_vertex_order(), or of a leading part of one. Such a prefix is a
// spatially random sample, each smaller one lies inside the larger, and a renumbering changes it
// by at most one twin (where a group of twins straddles its end).
std::vector<int> leading(const std::vector<int>& items, int count);

// Positions 0..min(n, count)-1: leading() for positions in such a list of n entries.
std::vector<int> leading_positions(int n, int count);

}  // namespace gisym

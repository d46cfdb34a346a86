// Per-vertex colours of a symmetry map, for looking at it (the paper's Figure 4).
#pragma once
#include <Eigen/Core>

namespace gisym {

// Colours (#V x 3, 0..255 RGB) under which every vertex v and its image map[v] share a colour:
// the colour is constant on each orbit of the map (the connected sets of the edges v - map[v]).
// It is a smooth function of two geodesic (edge-path) distances that a symmetry preserves: from
// two far-apart vertices the map fixes (or moves least), hue from the first, brightness from the
// second, each by rank so that the colours spread evenly. A correct map thus paints the two
// sides of the shape alike and smoothly; a wrong one paints unrelated parts alike or in patches.
// V: #V x 3, F: #F x 3 (the faces connect the distances; vertices no face reaches get the
// colour of the farthest rank), map: #V.
Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> symmetry_colors(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                                const Eigen::VectorXi& map);

}  // namespace gisym

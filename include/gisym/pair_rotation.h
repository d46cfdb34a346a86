// Stage 4b: signature coordinates whose eigenfunctions mix, unmixed by rotating their pair.
//
// Two eigenfunctions with close eigenvalues mix on a shape that is only nearly symmetric: the
// symmetry then acts on their span as a reflection across a line at some angle, not as a sign
// on each function, and no sign sequence of the two describes it (neither coordinate of the
// pair passes the E_i test; docs/method.md, "Defaults"). Rotating the
// pair's coordinates by that angle makes one of them negative and the other positive. A
// rotation within a pair keeps every distance between signatures, so the identity match and
// every nearest-neighbour search keep their meaning.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace gisym {

// Every field is an option of `gisym detect`; its default is defined here and nowhere else.
struct PairRotationOptions {
  // Consecutive signature coordinates whose eigenvalues' relative gap (l_b - l_a) / l_b is
  // below this are tried (0: none). Mixing needs a gap small against the asymmetry, and the
  // rotation is made only where it clearly helps (min_gain), so the gap may be generous.
  double max_gap = 0.3;
  // A pair neither of whose coordinates is potentially negative (normalised E_i above the
  // detection's negative threshold) is rotated when a rotation makes its first coordinate
  // potentially negative, with an E_i at most this times the lower of the two unrotated ones.
  double min_gain = 0.5;
  // Angles tried, evenly spaced in [0, pi) (the second coordinate's angle is the first's + pi/2),
  // then the two halfway on either side of the best one.
  int angles = 12;
};

// The rotation of coordinates (a, a + 1) by `angle`: new_a = cos * s_a + sin * s_{a+1},
// new_{a+1} = -sin * s_a + cos * s_{a+1}.
struct PairRotation {
  int coordinate = 0;     // a
  double angle = 0;       // radians, in (0, pi)
  double energy = 0;      // normalised E_i of the new coordinate a
  double unrotated = 0;   // the lower normalised E_i of the two coordinates before
};

// The rotations that unmix `signature`'s pairs, found in coordinate order (each pair after the
// previous rotations). eigenvalues: of the signature's coordinates (ascending); weights: per
// row; queries: the rows the test runs among (the E_i's nearest neighbours are searched among
// the queries, and its sums run over 500 of them, evenly strided: a cheap, scale-free test).
std::vector<PairRotation> mixed_pair_rotations(const Eigen::MatrixXd& signature, const Eigen::VectorXd& eigenvalues,
                                               const Eigen::VectorXd& weights, const std::vector<int>& queries,
                                               double negative_threshold, const PairRotationOptions& options);

// Applies `rotations`, in order, to the columns of `signature` (any rows).
void rotate_pairs(Eigen::MatrixXd& signature, const std::vector<PairRotation>& rotations);

}  // namespace gisym

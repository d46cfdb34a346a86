// Stage 6a: orientation features, which let the map refinement tell a reflection from a rotation.
#pragma once
#include <Eigen/Core>

namespace gisym {

// g_ij = n . (grad phi_i x grad phi_j) at each vertex, for the pairs i < j of the first
// `functions` basis functions: scalar fields that an isometry T carries with the sign of its
// orientation, g_ij o T = sign(T) * sum_{a<b} (C_ai C_bj - C_bi C_aj) g_ab for its functional map C
// (Phi o T ~ Phi C). The eigenfunctions alone cannot tell a reflection from a rotation that acts
// on them alike (a body's left-right mirror from a half-turn of its torso); these can.
struct OrientationFeatures {
  Eigen::MatrixXd values;  // #V x functions (functions - 1) / 2, the pairs (0,1), (0,2), ..., (1,2), ...
  int functions = 0;
};

// V: #V x 3 vertex positions; F: #F x 3 triangles (consistently oriented); basis: #V x K
// A-orthonormal functions (K >= functions), A the lumped vertex areas of (V, F). The gradients
// are per triangle, averaged to the vertices by area; the values are scaled so that their
// A-weighted energy equals that of the first `functions` basis functions (`functions`), which
// weighs them against the basis in the refinement's nearest-neighbour searches.
OrientationFeatures orientation_features(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         const Eigen::MatrixXd& basis, int functions);

// G (P x P, P = functions (functions - 1) / 2) with g o T ~ g G for a map of functional map C
// (at least functions x functions) and orientation `sign` (-1: reverses it, +1: preserves it).
Eigen::MatrixXd orientation_transform(const Eigen::MatrixXd& C, int functions, int sign);

}  // namespace gisym

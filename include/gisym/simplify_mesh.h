// Stage 1b: a coarser copy of a large mesh, on which the spectrum, the signature and the
// detection run (DetectOptions::solve_vertices); the maps found there are carried back to every
// input vertex (mesh_transfer.h).
#pragma once
#include <Eigen/Core>

namespace gisym {

// Simplifies the triangle mesh V (#V x 3), F (#F x 3; validated, one connected component) to
// about `target` vertices by CGAL's edge collapse, shortest edge first, each edge collapsed to
// its midpoint: the triangles come out nearly equilateral, which the Laplacians want, and the
// topology is kept (CGAL collapses no edge that would change it). Midpoints smooth the surface a
// little (docs/method.md, "Defaults"). Outputs Vc (#Vc x 3, units of V) and Fc (#Fc x 3).
// Returns false, and leaves Vc, Fc empty, when the mesh cannot be simplified as it is: when
// making it an oriented halfedge mesh would cut it (a non-orientable or pinched surface) or when
// it has no more than `target` vertices.
bool simplify_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target, Eigen::MatrixXd& Vc,
                   Eigen::MatrixXi& Fc);

}  // namespace gisym

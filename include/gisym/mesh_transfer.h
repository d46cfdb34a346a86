// Stage 6b: functions and maps found on a simplified mesh (simplify_mesh.h), carried back to
// every vertex of the input mesh.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace gisym {

// How the input mesh's vertices V (#V x 3) sit on the simplified mesh Vc (#Vc x 3), Fc (#Fc x 3),
// in the same units.
struct MeshTransfer {
  // #V x #Vc, three non-zeros a row: the barycentric coordinates of the point of Fc's triangles
  // nearest to V's vertex (among the triangles around its nearest vertex of Vc). Times a function
  // on Vc's vertices: that function, linearly interpolated, at V's vertices.
  Eigen::SparseMatrix<double, Eigen::RowMajor> interpolation;
  Eigen::VectorXi coarse;  // #V: the vertex of Vc of largest weight in V's row
  Eigen::VectorXi fine;    // #Vc: the vertex of V nearest to each vertex of Vc
};

MeshTransfer mesh_transfer(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Vc, const Eigen::MatrixXi& Fc);

// A map Tc of the simplified mesh (#Vc; Tc[c] its image of c) as a map of V's vertices: v goes
// to the vertex of V nearest to the image of its coarse vertex (a start within an edge of the
// simplified mesh, which the descent of map_from_functional_map() then refines).
Eigen::VectorXi transferred_map(const MeshTransfer& transfer, const Eigen::VectorXi& Tc);

}  // namespace gisym

// Geodesic distances by the heat method, for evaluating maps (not used by detect).
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace gisym {

// Geodesic distances on a triangle mesh by the heat method (Crane, Weischedel & Wardetzky 2013):
// CGAL's Heat_method_3 on an intrinsic Delaunay triangulation of each connected component, which
// keeps the cotangent weights of obtuse and sliver triangles positive. V (#V x 3) and F (#F x 3,
// validated: no degenerate faces, see validate_mesh) in any units. Each component is factored
// once, on its first source. Singular (pinched) vertices, non-manifold edges and non-orientable
// components are cut open by duplicating vertices, which lengthens paths across the cut. Where
// the cut splits a component into parts, the heat flows in the part of the source's copies that
// has the most vertices, and the other parts get edge-path (Dijkstra) distances from it.
class HeatGeodesics {
 public:
  HeatGeodesics(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
  ~HeatGeodesics();
  HeatGeodesics(const HeatGeodesics&) = delete;
  HeatGeodesics& operator=(const HeatGeodesics&) = delete;

  // Distance (units of V) from vertex `source` to every vertex of V; infinity for vertices of
  // other components and for vertices no face uses. Throws gisym::Error (Computation, stage
  // "heat method") when CGAL fails.
  Eigen::VectorXd distances(int source);

  // Where the heat underflows far from a source (CGAL's time step is the mean edge squared; a mesh
  // some 700 edges across is too fine), a component is solved on its simplification (simplify_mesh,
  // half the vertices at a time until every distance is finite) and the distances interpolated
  // back: accurate to about an edge of the simplification. The most vertices such a
  // simplification has; 0 while every component is solved as it is.
  int simplified_vertices() const { return simplified_vertices_; }

 private:
  struct Component;
  Eigen::MatrixXd V_;
  Eigen::MatrixXi F_;
  Eigen::VectorXi labels_;  // connected_components() labels
  Eigen::VectorXi local_;   // index of each vertex within its component's mesh (once built)
  std::vector<std::unique_ptr<Component>> components_;
  int simplified_vertices_ = 0;
};

}  // namespace gisym

// Internal to the CGAL translation units (heat_geodesics.cpp, simplify_mesh.cpp): a triangle
// mesh as CGAL's halfedge Surface_mesh.
#pragma once
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Core>

#include <array>
#include <vector>

namespace gisym {

using CgalKernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

// V (#V x 3), F (#F x 3) as `mesh`, its triangles oriented consistently and its singular
// (pinched) vertices duplicated, the copies appended after the others, so that a halfedge mesh
// exists: mesh vertex k is V's row k. Returns whether that needed no duplicated vertex (false
// also for a non-orientable surface, which is cut open).
inline bool to_surface_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, SurfaceMesh& mesh) {
  std::vector<CgalKernel::Point_3> points;
  points.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index k = 0; k < V.rows(); ++k) points.emplace_back(V(k, 0), V(k, 1), V(k, 2));
  std::vector<std::array<size_t, 3>> triangles;
  triangles.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) triangles.push_back({size_t(F(f, 0)), size_t(F(f, 1)), size_t(F(f, 2))});
  const bool oriented = CGAL::Polygon_mesh_processing::orient_polygon_soup(points, triangles);
  mesh = SurfaceMesh();
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  return oriented && points.size() == static_cast<size_t>(V.rows());
}

// The faces of `mesh` (#F x 3 vertex indices), in its face order; after collect_garbage() (or on
// a mesh nothing was removed from), row f is face f.
inline Eigen::MatrixXi surface_mesh_faces(const SurfaceMesh& mesh) {
  Eigen::MatrixXi F(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  Eigen::Index f = 0;
  for (const auto face : mesh.faces()) {
    int c = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) F(f, c++) = static_cast<int>(v.idx());
    ++f;
  }
  return F;
}

}  // namespace gisym

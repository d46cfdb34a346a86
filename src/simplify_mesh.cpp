// The project's only Surface_mesh_simplification translation unit.
#include "gisym/simplify_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <array>
#include <vector>

#include "gisym/error.h"

namespace gisym {

bool simplify_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target, Eigen::MatrixXd& Vc,
                   Eigen::MatrixXi& Fc) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  namespace SMS = CGAL::Surface_mesh_simplification;
  Vc.resize(0, 3);
  Fc.resize(0, 3);
  if (V.rows() <= target) return false;
  std::vector<Kernel::Point_3> points;
  points.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index k = 0; k < V.rows(); ++k) points.emplace_back(V(k, 0), V(k, 1), V(k, 2));
  std::vector<std::array<size_t, 3>> triangles;
  triangles.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) triangles.push_back({size_t(F(f, 0)), size_t(F(f, 1)), size_t(F(f, 2))});
  Mesh mesh;
  try {
    // A surface that only orients with duplicated (cut) vertices would be simplified as another
    // surface: it is solved as it is.
    if (!CGAL::Polygon_mesh_processing::orient_polygon_soup(points, triangles) ||
        points.size() != static_cast<size_t>(V.rows()))
      return false;
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, mesh);
    // About 3 edges a vertex on a closed surface (Euler).
    const SMS::Count_stop_predicate<Mesh> stop(3 * static_cast<Mesh::size_type>(target));
    SMS::edge_collapse(mesh, stop,
                       CGAL::parameters::get_cost(SMS::Edge_length_cost<Mesh>()).get_placement(SMS::Midpoint_placement<Mesh>()));
  } catch (const CGAL::Failure_exception& e) {
    throw computation_error("simplify", e.what());
  }
  mesh.collect_garbage();
  Vc.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    Vc.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  Fc.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  for (const auto f : mesh.faces()) {
    int c = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      Fc(static_cast<Eigen::Index>(f.idx()), c++) = static_cast<int>(v.idx());
  }
  return true;
}

}  // namespace gisym

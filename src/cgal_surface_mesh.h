// Internal to the CGAL translation units (heat_geodesics.cpp, simplify_mesh.cpp): a triangle
// mesh as CGAL's halfedge Surface_mesh.
#pragma once
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "gisym/parallel.h"
#include "vertex_faces.h"

namespace gisym {

using CgalKernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

// Whether the triangles F of n vertices already form a consistently oriented surface without
// non-manifold edges or pinched vertices: then orient_polygon_soup() would change nothing, and it
// is skipped (its own check takes seconds at a million triangles; this one sorts the edges).
inline bool is_oriented_manifold(const Eigen::MatrixXi& F, Eigen::Index n) {
  const Eigen::Index m = F.rows();
  const auto key = [n](int a, int b) { return static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(b); };
  std::vector<std::uint64_t> directed;  // each directed edge at most once: manifold and oriented edges
  directed.reserve(static_cast<size_t>(3 * m));
  for (Eigen::Index f = 0; f < m; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || c == a) return false;
    directed.insert(directed.end(), {key(a, b), key(b, c), key(c, a)});
  }
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  stop_point();
  // Each vertex's link (the edges opposite it, b -> c for its face (v, b, c)) one path or cycle.
  const VertexFaces around = vertex_faces(F, n);
  std::vector<std::array<int, 2>> link;
  for (size_t v = 0; v < static_cast<size_t>(n); ++v) {
    link.clear();
    for (int k = around.offsets[v]; k < around.offsets[v + 1]; ++k) {
      const int f = around.faces[static_cast<size_t>(k)], at = static_cast<int>(v);
      const int corner = F(f, 0) == at ? 0 : F(f, 1) == at ? 1 : 2;
      link.push_back({F(f, (corner + 1) % 3), F(f, (corner + 2) % 3)});
    }
    const auto begin = link.begin(), end = link.end();
    if (begin == end) continue;
    // Walk forward from a link edge, then backward: a single path or cycle visits every edge.
    const auto after = [&](int c) { return std::find_if(begin, end, [c](const std::array<int, 2>& e) { return e[0] == c; }); };
    const auto before = [&](int b) { return std::find_if(begin, end, [b](const std::array<int, 2>& e) { return e[1] == b; }); };
    long visited = 1;
    bool cycle = false;
    for (auto e = after((*begin)[1]); e != end; e = after((*e)[1])) {
      if (e == begin) { cycle = true; break; }
      ++visited;
    }
    if (!cycle)
      for (auto e = before((*begin)[0]); e != end; e = before((*e)[0])) ++visited;
    if (visited != end - begin) return false;
  }
  return true;
}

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
  const bool oriented =
      is_oriented_manifold(F, V.rows()) || CGAL::Polygon_mesh_processing::orient_polygon_soup(points, triangles);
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

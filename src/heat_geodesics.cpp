// The project's only Heat_method_3 translation unit.
#include "gisym/heat_geodesics.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <limits>

#include "gisym/error.h"
#include "gisym/validate_mesh.h"

namespace gisym {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using HeatSolver =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

SurfaceMesh::Vertex_index vertex(Eigen::Index k) { return SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(k)); }
}  // namespace

// One connected component as a CGAL mesh with its factored heat solver.
struct HeatGeodesics::Component {
  Eigen::VectorXi to_input;  // input index of mesh vertex k, for the component's own vertices
  SurfaceMesh mesh;          // then duplicates of singular vertices, if any
  std::unique_ptr<HeatSolver> solver;
  SurfaceMesh::Property_map<SurfaceMesh::Vertex_index, double> distance;
};

HeatGeodesics::HeatGeodesics(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F)
    : V_(V), F_(F), local_(Eigen::VectorXi::Constant(V.rows(), -1)) {
  components_.resize(static_cast<size_t>(connected_components(static_cast<int>(V.rows()), F, labels_)));
}

HeatGeodesics::~HeatGeodesics() = default;

Eigen::VectorXd HeatGeodesics::distances(int source) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(V_.rows(), std::numeric_limits<double>::infinity());
  const int label = labels_[source];
  if (label < 0) {
    out[source] = 0;
    return out;
  }
  auto& c = components_[static_cast<size_t>(label)];
  try {
    if (!c) {
      auto built = std::make_unique<Component>();
      Eigen::MatrixXd Vc;
      Eigen::MatrixXi Fc;
      extract_component(V_, F_, labels_, label, Vc, Fc, built->to_input);
      std::vector<Kernel::Point_3> points;
      for (Eigen::Index k = 0; k < Vc.rows(); ++k) points.emplace_back(Vc(k, 0), Vc(k, 1), Vc(k, 2));
      std::vector<std::array<size_t, 3>> triangles;
      for (Eigen::Index f = 0; f < Fc.rows(); ++f)
        triangles.push_back({size_t(Fc(f, 0)), size_t(Fc(f, 1)), size_t(Fc(f, 2))});
      // Orients the triangles and duplicates singular vertices (appended after the others), so
      // that a halfedge mesh exists; mesh vertex k is point k.
      CGAL::Polygon_mesh_processing::orient_polygon_soup(points, triangles);
      CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, built->mesh);
      built->distance = built->mesh.add_property_map<SurfaceMesh::Vertex_index, double>("v:distance", 0).first;
      built->solver = std::make_unique<HeatSolver>(built->mesh);
      for (Eigen::Index k = 0; k < built->to_input.size(); ++k) local_[built->to_input[k]] = static_cast<int>(k);
      c = std::move(built);
    }
    c->solver->clear_sources();
    c->solver->add_source(vertex(local_[source]));
    c->solver->estimate_geodesic_distances(c->distance);
  } catch (const CGAL::Failure_exception& e) {
    throw computation_error("heat method", e.what());
  }
  for (Eigen::Index k = 0; k < c->to_input.size(); ++k) out[c->to_input[k]] = c->distance[vertex(k)];
  return out;
}

}  // namespace gisym

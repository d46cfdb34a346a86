// The project's only Surface_mesh_simplification translation unit.
#include "gisym/simplify_mesh.h"

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "cgal_surface_mesh.h"
#include "gisym/error.h"
#include "gisym/parallel.h"

namespace gisym {
namespace {

namespace SMS = CGAL::Surface_mesh_simplification;

// The edge-length cost, asking for a stop (stop_point()) at every edge it prices: the collapse
// prices all of them before the first collapse.
struct StoppableEdgeLengthCost {
  template <typename Profile, typename Placement>
  auto operator()(const Profile& profile, const Placement& placement) const {
    stop_point();
    return SMS::Edge_length_cost<SurfaceMesh>()(profile, placement);
  }
};

}  // namespace

bool simplify_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target, Eigen::MatrixXd& Vc,
                   Eigen::MatrixXi& Fc) {
  Vc.resize(0, 3);
  Fc.resize(0, 3);
  if (V.rows() <= target) return false;
  SurfaceMesh mesh;
  try {
    // A surface that only orients with duplicated (cut) vertices would be simplified as another
    // surface: it is solved as it is.
    if (!to_surface_mesh(V, F, mesh)) return false;
    stop_point();
    // About 3 edges a vertex on a closed surface (Euler).
    const SMS::Count_stop_predicate<SurfaceMesh> count(3 * static_cast<SurfaceMesh::size_type>(target));
    const auto stop = [&](const auto&... step) {
      stop_point();  // asked before every collapse: a run on a large mesh stops within it
      return count(step...);
    };
    SMS::edge_collapse(mesh, stop,
                       CGAL::parameters::get_cost(StoppableEdgeLengthCost()).get_placement(SMS::Midpoint_placement<SurfaceMesh>()));
  } catch (const CGAL::Failure_exception& e) {
    throw computation_error("simplify", e.what());
  }
  mesh.collect_garbage();
  Vc.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    Vc.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  Fc = surface_mesh_faces(mesh);
  return true;
}

}  // namespace gisym

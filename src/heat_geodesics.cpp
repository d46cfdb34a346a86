// The project's only Heat_method_3 translation unit.
#include "gisym/heat_geodesics.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>

#include <algorithm>
#include <array>
#include <limits>
#include <map>

#include "cgal_surface_mesh.h"
#include "gisym/edge_graph.h"
#include "gisym/error.h"
#include "gisym/mesh_transfer.h"
#include "gisym/simplify_mesh.h"
#include "gisym/validate_mesh.h"

namespace gisym {
namespace {
using HeatSolver =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

SurfaceMesh::Vertex_index vertex(Eigen::Index k) { return SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(k)); }
}  // namespace

// One connected component as a CGAL mesh with its factored heat solver: of the component
// itself, or of its simplification (`transfer` then maps the component's vertices onto it).
struct HeatGeodesics::Component {
  Eigen::VectorXi to_input;  // input index of component vertex k
  Eigen::MatrixXd V;         // the component ...
  Eigen::MatrixXi F;
  std::unique_ptr<MeshTransfer> transfer;  // ... and, when solved on a simplification, how it sits on it
  SurfaceMesh mesh;          // the mesh solved on; then duplicates of singular vertices, if any
  std::unique_ptr<HeatSolver> solver;
  SurfaceMesh::Property_map<SurfaceMesh::Vertex_index, double> distance;
  // Cutting a non-manifold edge or vertex open (to_surface_mesh) appends copies of its vertices
  // and can split the mesh into parts (a fin on an edge becomes a triangle of its own), which the
  // heat from a source in another part never reaches. The part of each mesh vertex (copies
  // included), the vertex each copy duplicates, and, when there are several parts, the edges of
  // the mesh solved on, whose paths join them.
  Eigen::VectorXi part, original;
  std::vector<int> part_size;
  std::unique_ptr<EdgeGraph> paths;

  // Builds the solver on (Vs, Fs): the component, or its simplification.
  void build(const Eigen::MatrixXd& Vs, const Eigen::MatrixXi& Fs) {
    solver.reset();
    to_surface_mesh(Vs, Fs, mesh);  // duplicated singular vertices lengthen paths across them
    distance = mesh.add_property_map<SurfaceMesh::Vertex_index, double>("v:distance", 0).first;
    solver = std::make_unique<HeatSolver>(mesh);
    const Eigen::Index count = static_cast<Eigen::Index>(mesh.number_of_vertices());
    part_size.assign(static_cast<size_t>(connected_components(static_cast<int>(count), surface_mesh_faces(mesh), part)), 0);
    for (Eigen::Index k = 0; k < count; ++k)
      if (part[k] >= 0) ++part_size[static_cast<size_t>(part[k])];
    // A copy sits exactly where the vertex it duplicates does.
    original = Eigen::VectorXi::LinSpaced(count, 0, static_cast<int>(count) - 1);
    if (count > Vs.rows()) {
      std::map<std::array<double, 3>, int> at;
      for (Eigen::Index k = Vs.rows() - 1; k >= 0; --k) at[{Vs(k, 0), Vs(k, 1), Vs(k, 2)}] = static_cast<int>(k);
      for (Eigen::Index k = Vs.rows(); k < count; ++k) {
        const auto& p = mesh.point(vertex(k));
        original[k] = at.at({p.x(), p.y(), p.z()});
      }
    }
    paths = part_size.size() > 1 ? std::make_unique<EdgeGraph>(Vs, Fs) : nullptr;
  }
  // Vertices of the mesh solved on, duplicates left out.
  Eigen::Index solved_vertices() const { return transfer ? transfer->interpolation.cols() : V.rows(); }
  // Distances from component vertex `source` to every component vertex (false: some are not
  // finite). The heat flows from the copy of the source in the largest part; a vertex takes the
  // smallest distance of its copies, and one with no copy in that part the shortest edge path
  // from those that have one.
  bool solve(int source, Eigen::VectorXd& out) {
    const int from = transfer ? transfer->coarse[source] : source;
    const auto size = [&](int k) { return part[k] < 0 ? 0 : part_size[static_cast<size_t>(part[k])]; };
    int heat_source = from;
    for (Eigen::Index k = solved_vertices(); k < part.size(); ++k)
      if (original[k] == from && size(static_cast<int>(k)) > size(heat_source)) heat_source = static_cast<int>(k);
    solver->clear_sources();
    solver->add_source(vertex(heat_source));
    solver->estimate_geodesic_distances(distance);
    constexpr double unreached = std::numeric_limits<double>::infinity();
    Eigen::VectorXd d = Eigen::VectorXd::Constant(solved_vertices(), unreached);
    for (Eigen::Index k = 0; k < part.size(); ++k) {
      if (part[k] != part[heat_source]) continue;
      const double value = distance[vertex(k)];
      // CGAL writes the largest double where its distance is not a number.
      if (!(value < std::numeric_limits<double>::max())) return false;
      d[original[k]] = std::min(d[original[k]], value);
    }
    if (paths) {  // the heat's own distances kept where it reached (0 at the source's copy)
      const Eigen::VectorXd along_edges = paths->distances(d);
      d = (d.array() < unreached).select(d, along_edges);
    }
    out = transfer ? Eigen::VectorXd(transfer->interpolation * d) : d;
    return true;
  }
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
  Eigen::VectorXd d;
  try {
    if (!c) {
      c = std::make_unique<Component>();
      extract_component(V_, F_, labels_, label, c->V, c->F, c->to_input);
      for (Eigen::Index k = 0; k < c->to_input.size(); ++k) local_[c->to_input[k]] = static_cast<int>(k);
      c->build(c->V, c->F);
    }
    // CGAL's heat step is the mean edge squared, and the heat falls off about as exp(-d / edge):
    // on a mesh some 700 edges across it underflows to zero far from the source, whose gradients
    // then normalise to NaN (docs/formats.md, "Measuring a map"). The component is then
    // solved on simplifications of half as many vertices until every distance is finite.
    while (!c->solve(local_[source], d)) {
      const Eigen::Index solved = c->solved_vertices();
      Eigen::MatrixXd Vs;
      Eigen::MatrixXi Fs;
      if (solved < 2000 || !simplify_mesh(c->V, c->F, static_cast<int>(solved / 2), Vs, Fs))
        throw computation_error("heat method", "distances from vertex " + std::to_string(source) +
                                                   " are not finite, and the mesh cannot be simplified further");
      c->transfer = std::make_unique<MeshTransfer>(mesh_transfer(c->V, Vs, Fs));
      c->build(Vs, Fs);
      simplified_vertices_ = std::max(simplified_vertices_, static_cast<int>(Vs.rows()));
    }
  } catch (const CGAL::Failure_exception& e) {
    throw computation_error("heat method", e.what());
  }
  for (Eigen::Index k = 0; k < c->to_input.size(); ++k) out[c->to_input[k]] = d[k];
  return out;
}

}  // namespace gisym

// Internal: the triangles around each vertex, as compressed rows (mesh_transfer.cpp,
// cgal_surface_mesh.h).
#pragma once
#include <Eigen/Core>

#include <vector>

namespace gisym {

// The faces of F (#F x 3) around each of its n vertices: those of vertex v are
// faces[offsets[v]] .. faces[offsets[v + 1] - 1], in face order.
struct VertexFaces {
  std::vector<int> offsets, faces;
};

inline VertexFaces vertex_faces(const Eigen::MatrixXi& F, Eigen::Index n) {
  VertexFaces around;
  around.offsets.assign(static_cast<size_t>(n) + 1, 0);
  around.faces.resize(static_cast<size_t>(F.size()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++around.offsets[static_cast<size_t>(F(f, k)) + 1];
  for (size_t v = 0; v < static_cast<size_t>(n); ++v) around.offsets[v + 1] += around.offsets[v];
  std::vector<int> next(around.offsets.begin(), around.offsets.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) around.faces[static_cast<size_t>(next[static_cast<size_t>(F(f, k))]++)] = static_cast<int>(f);
  return around;
}

}  // namespace gisym

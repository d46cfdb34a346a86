// Stage 1a: read a triangle mesh from OFF, PLY (ASCII or binary), OBJ or STL with OpenMesh, or a
// point cloud: a PLY of vertices only, or .xyz / .pts text (x y z per line, extra columns ignored).
#pragma once
#include <Eigen/Core>
#include <string>

namespace gisym {

// What the reader saw besides the triangles, for the report and for validation.
struct ReadInfo {
  int polygon_faces = 0;    // faces with more than 3 corners, fan-triangulated
  int rejected_faces = 0;   // faces the reader could not keep (non-manifold or degenerate topology)
};

// Reads `path` into V (#V x 3, the file's own vertex order, double precision) and F (#F x 3,
// 0-based, polygons fan-triangulated; empty for a point cloud). Throws gisym::Error (ErrorKind::Input) naming the file
// when it is missing, not a regular file, of an unknown format, or unreadable.
void read_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F, ReadInfo* info = nullptr);

}  // namespace gisym

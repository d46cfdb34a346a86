// Stage 1b: validate a mesh and prepare it for the spectral stages.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace gisym {

// V (#V x 3) or F (#F x 3), read-only, in any memory layout (a NumPy array's, row-major, say):
// such an argument is taken without a copy, and an Eigen matrix binds to it as it is.
using VertexView = Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using FaceView = Eigen::Ref<const Eigen::MatrixXi, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

// Facts about a mesh, for the report.
struct MeshInfo {
  int vertices = 0;                // #V of the input
  int faces = 0;                   // #F of the input, before dropping degenerate faces
  int degenerate_faces = 0;        // faces dropped: zero area or repeated corners
  int unreferenced_vertices = 0;   // vertices that no face uses (they map to themselves)
  int duplicate_vertices = 0;      // vertices at exactly the position of an earlier one (kept as they are)
  int components = 0;              // connected components among the referenced vertices
  double area = 0;                 // total surface area, in the input's units squared
};

// Per-vertex connected-component labels over the faces F (edges shared by faces connect
// vertices); unreferenced vertices get label -1. Labels are 0.., ordered by first vertex.
// Returns the number of components.
int connected_components(int num_vertices, const Eigen::MatrixXi& F, Eigen::VectorXi& labels);

// Checks V, F for: finite coordinates, face indices in range, at least one non-degenerate face,
// a surface area within double precision (measured on exactly_rescaled(V): any scale works).
// Drops degenerate faces from F (zero area relative to the mesh scale, or a repeated corner).
// Throws gisym::Error (Input) naming `file` and the problem. Fills `info`, and `labels` (optional)
// with the connected_components() labels of the kept faces.
void validate_mesh(const std::string& file, const VertexView& V, Eigen::MatrixXi& F, MeshInfo& info,
                   Eigen::VectorXi* labels = nullptr);

// Keeps the component `label` of `labels`: Vc, Fc are the sub-mesh and `to_input[k]` is the
// input index of sub-mesh vertex k.
void extract_component(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXi& labels,
                       int label, Eigen::MatrixXd& Vc, Eigen::MatrixXi& Fc, Eigen::VectorXi& to_input);

// The label of the component with the largest area, and (optional) the share of the total area
// it holds.
int largest_component(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXi& labels,
                      int num_components, double* share = nullptr);

// V times the power of two 2^-e that brings its largest coordinate magnitude into [0.5, 1)
// (e = 0 when V is empty, zero or not finite), and e in `exponent`: exact (the mesh's shape to the
// last bit), and areas computed on it neither overflow nor underflow, at any scale.
Eigen::MatrixXd exactly_rescaled(const VertexView& V, int* exponent = nullptr);

// Total area of the triangles F on V.
double surface_area(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace gisym

#include "gisym/validate_mesh.h"

#include <algorithm>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <utility>

#include "gisym/error.h"

namespace gisym {
namespace {

double triangle_area(const Eigen::MatrixXd& V, int a, int b, int c) {
  const Eigen::Vector3d u = V.row(b) - V.row(a), w = V.row(c) - V.row(a);
  return 0.5 * u.cross(w).norm();
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Vertices whose coordinates equal an earlier vertex's exactly.
int count_duplicates(const VertexView& V) {
  std::vector<Eigen::Index> order(static_cast<size_t>(V.rows()));
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](Eigen::Index a, Eigen::Index b) {  // lexicographic; coordinates are finite here
    for (int c = 0; c < 3; ++c)
      if (V(a, c) != V(b, c)) return V(a, c) < V(b, c);
    return false;
  };
  std::sort(order.begin(), order.end(), less);
  int duplicates = 0;
  for (size_t k = 1; k < order.size(); ++k) duplicates += V.row(order[k]) == V.row(order[k - 1]);
  return duplicates;
}

}  // namespace

Eigen::MatrixXd exactly_rescaled(const VertexView& V, int* exponent) {
  const double largest = V.size() > 0 ? V.cwiseAbs().maxCoeff() : 0.0;
  int e = 0;
  if (largest > 0 && std::isfinite(largest)) std::frexp(largest, &e);  // largest = m 2^e, m in [0.5, 1)
  if (exponent) *exponent = e;
  if (e == 0) return V;
  return V.unaryExpr([e](double x) { return std::ldexp(x, -e); });
}

double surface_area(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) area += triangle_area(V, F(f, 0), F(f, 1), F(f, 2));
  return area;
}

int connected_components(int num_vertices, const Eigen::MatrixXi& F, Eigen::VectorXi& labels) {
  std::vector<int> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(num_vertices, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      used[F(f, c)] = 1;
      const int a = find_root(parent, F(f, c)), b = find_root(parent, F(f, (c + 1) % 3));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  labels = Eigen::VectorXi::Constant(num_vertices, -1);
  std::vector<int> label_of_root(num_vertices, -1);
  int count = 0;
  for (int v = 0; v < num_vertices; ++v) {
    if (!used[v]) continue;
    const int r = find_root(parent, v);
    if (label_of_root[r] < 0) label_of_root[r] = count++;
    labels[v] = label_of_root[r];
  }
  return count;
}

void validate_mesh(const std::string& file, const VertexView& V, Eigen::MatrixXi& F, MeshInfo& info,
                   Eigen::VectorXi* component_labels) {
  info = MeshInfo();
  info.vertices = static_cast<int>(V.rows());
  info.faces = static_cast<int>(F.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (!V.row(v).allFinite())
      throw input_error(file, "vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= V.rows())
        throw input_error(file, "face " + std::to_string(f) + " refers to vertex " + std::to_string(F(f, c)) +
                                    ", which does not exist");
  if (F.rows() == 0) throw input_error(file, "no faces");

  // Areas are measured on V scaled by a power of two (exact), which neither overflow nor underflow.
  int exponent = 0;
  const Eigen::MatrixXd U = exactly_rescaled(V, &exponent);
  // A face is degenerate when it repeats a corner or its area is negligible at the mesh's scale.
  const double diagonal = (U.colwise().maxCoeff() - U.colwise().minCoeff()).norm();
  const double tiny_area = 1e-14 * diagonal * diagonal;
  Eigen::MatrixXi kept(F.rows(), 3);
  int k = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c || triangle_area(U, a, b, c) <= tiny_area) continue;
    kept.row(k++) = F.row(f);
  }
  info.degenerate_faces = static_cast<int>(F.rows()) - k;
  if (k == 0) throw input_error(file, "all " + std::to_string(F.rows()) + " faces are degenerate (zero area)");
  F = kept.topRows(k);

  Eigen::VectorXi labels;
  info.components = connected_components(info.vertices, F, labels);
  info.unreferenced_vertices = static_cast<int>((labels.array() < 0).count());
  info.area = std::ldexp(surface_area(U, F), 2 * exponent);
  if (!std::isfinite(info.area)) {
    char largest[32];
    std::snprintf(largest, sizeof largest, "%.3g", V.cwiseAbs().maxCoeff());
    throw input_error(file, std::string("its surface area overflows double precision (coordinates up to ") + largest + ")");
  }
  info.duplicate_vertices = count_duplicates(V);
  if (component_labels) *component_labels = std::move(labels);
}

int largest_component(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXi& labels,
                      int num_components, double* share) {
  std::vector<double> area(num_components, 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) area[labels[F(f, 0)]] += triangle_area(V, F(f, 0), F(f, 1), F(f, 2));
  const auto largest = std::max_element(area.begin(), area.end());
  if (share) *share = *largest / std::accumulate(area.begin(), area.end(), 0.0);
  return static_cast<int>(largest - area.begin());
}

void extract_component(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXi& labels,
                       int label, Eigen::MatrixXd& Vc, Eigen::MatrixXi& Fc, Eigen::VectorXi& to_input) {
  Eigen::VectorXi to_component = Eigen::VectorXi::Constant(V.rows(), -1);
  std::vector<int> kept;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (labels[v] == label) {
      to_component[v] = static_cast<int>(kept.size());
      kept.push_back(static_cast<int>(v));
    }
  to_input = Eigen::Map<Eigen::VectorXi>(kept.data(), static_cast<Eigen::Index>(kept.size()));
  Vc.resize(to_input.size(), 3);
  for (Eigen::Index k = 0; k < to_input.size(); ++k) Vc.row(k) = V.row(to_input[k]);
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (labels[F(f, 0)] == label) faces.push_back(static_cast<int>(f));
  Fc.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k)
    for (int c = 0; c < 3; ++c) Fc(static_cast<Eigen::Index>(k), c) = to_component[F(faces[k], c)];
}

}  // namespace gisym

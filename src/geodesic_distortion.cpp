#include "gisym/geodesic_distortion.h"

#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "gisym/validate_mesh.h"

namespace gisym {

Eigen::VectorXd edge_distances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int source) {
  const Eigen::Index n = V.rows();
  std::vector<std::vector<int>> adjacent(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) adjacent[static_cast<size_t>(F(f, c))].push_back(F(f, (c + 1) % 3)),
                                adjacent[static_cast<size_t>(F(f, (c + 1) % 3))].push_back(F(f, c));
  Eigen::VectorXd dist = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  dist[source] = 0;
  heap.emplace(0.0, source);
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[u]) continue;
    for (const int v : adjacent[static_cast<size_t>(u)]) {
      const double nd = d + (V.row(u) - V.row(v)).norm();
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return dist;
}

GeodesicDistortion::GeodesicDistortion(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::vector<int> sources,
                                       std::vector<int> targets)
    : V_(V), F_(F), sources_(std::move(sources)), targets_(std::move(targets)),
      scale_(1.0 / std::sqrt(surface_area(V, F))) {}

const Eigen::VectorXd& GeodesicDistortion::field(int source) {
  auto it = fields_.find(source);
  if (it == fields_.end()) it = fields_.emplace(source, edge_distances(V_, F_, source)).first;
  return it->second;
}

double GeodesicDistortion::operator()(const Eigen::VectorXi& map) {
  double sum = 0;
  for (const int p : sources_) {
    const Eigen::VectorXd& from_p = field(p);
    const Eigen::VectorXd& from_tp = field(map[p]);
    for (const int q : targets_) sum += std::abs(from_p[q] - from_tp[map[q]]);
  }
  return scale_ * sum / static_cast<double>(sources_.size() * targets_.size());
}

}  // namespace gisym

#include "gisym/edge_graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace gisym {

EdgeGraph::EdgeGraph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      edges.emplace_back(F(f, c), F(f, (c + 1) % 3));
      edges.emplace_back(F(f, (c + 1) % 3), F(f, c));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  offsets_.assign(static_cast<size_t>(V.rows()) + 1, 0);
  for (const auto& e : edges) ++offsets_[static_cast<size_t>(e.first) + 1];
  for (size_t v = 0; v + 1 < offsets_.size(); ++v) offsets_[v + 1] += offsets_[v];
  for (const auto& e : edges) {
    neighbours_.push_back(e.second);
    lengths_.push_back((V.row(e.first) - V.row(e.second)).norm());
  }
}

void EdgeGraph::within(int source, double radius, std::vector<std::pair<int, double>>& reached) const {
  reached.clear();
  if (scratch_.size() != offsets_.size() - 1)
    scratch_.assign(offsets_.size() - 1, std::numeric_limits<double>::infinity());
  // The heap's storage is kept between calls: one search per vertex must not allocate.
  using Item = std::pair<double, int>;
  std::vector<Item>& heap = heap_;
  heap.clear();
  scratch_[static_cast<size_t>(source)] = 0;
  heap.emplace_back(0.0, source);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
    const auto [d, u] = heap.back();
    heap.pop_back();
    if (d > scratch_[static_cast<size_t>(u)]) continue;
    reached.emplace_back(u, d);
    for (int k = offsets_[static_cast<size_t>(u)]; k < offsets_[static_cast<size_t>(u) + 1]; ++k) {
      const int v = neighbours_[static_cast<size_t>(k)];
      const double nd = d + lengths_[static_cast<size_t>(k)];
      double& t = scratch_[static_cast<size_t>(v)];
      if (nd >= radius || nd >= t) continue;
      t = nd;
      heap.emplace_back(nd, v);
      std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
    }
  }
  // Every vertex given a tentative distance was settled (distances below radius), hence is in reached.
  for (const auto& [v, d] : reached) scratch_[static_cast<size_t>(v)] = std::numeric_limits<double>::infinity();
}

Eigen::VectorXd EdgeGraph::distances(int source) const {
  Eigen::VectorXd start = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(offsets_.size() - 1),
                                                    std::numeric_limits<double>::infinity());
  start[source] = 0;
  return distances(start);
}

Eigen::VectorXd EdgeGraph::distances(const Eigen::VectorXd& start) const {
  Eigen::VectorXd dist = start;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (Eigen::Index v = 0; v < dist.size(); ++v)
    if (dist[v] < std::numeric_limits<double>::infinity()) heap.emplace(dist[v], static_cast<int>(v));
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[u]) continue;
    for (int k = offsets_[static_cast<size_t>(u)]; k < offsets_[static_cast<size_t>(u) + 1]; ++k) {
      const int v = neighbours_[static_cast<size_t>(k)];
      const double nd = d + lengths_[static_cast<size_t>(k)];
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return dist;
}

}  // namespace gisym

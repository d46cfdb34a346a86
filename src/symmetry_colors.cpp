#include "gisym/symmetry_colors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "gisym/edge_graph.h"

namespace gisym {
namespace {

// Rank of each entry in [0, 1] (ties and infinities in sorted order).
Eigen::VectorXd ranks(const Eigen::VectorXd& x) {
  std::vector<Eigen::Index> order(static_cast<size_t>(x.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return x[a] < x[b]; });
  Eigen::VectorXd r(x.size());
  const double last = std::max<double>(1, static_cast<double>(x.size() - 1));
  for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k) / last;
  return r;
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// The vertex of `candidates` farthest from the field `distance` (finite entries only).
int farthest(const std::vector<int>& candidates, const Eigen::VectorXd& distance) {
  int best = candidates.front();
  for (const int c : candidates)
    if (std::isfinite(distance[c]) && (!std::isfinite(distance[best]) || distance[c] > distance[best])) best = c;
  return best;
}

}  // namespace

Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> symmetry_colors(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                                const Eigen::VectorXi& map) {
  const int n = static_cast<int>(V.rows());
  // Anchors: vertices the map fixes, else the one it moves least.
  std::vector<int> fixed;
  for (int v = 0; v < n; ++v)
    if (map[v] == v) fixed.push_back(v);
  if (fixed.empty()) {
    int least = 0;
    for (int v = 1; v < n; ++v)
      if ((V.row(v) - V.row(map[v])).squaredNorm() < (V.row(least) - V.row(map[least])).squaredNorm()) least = v;
    fixed.push_back(least);
  }
  const EdgeGraph graph(V, F);
  const int first = farthest(fixed, graph.distances(fixed.front()));
  const Eigen::VectorXd from_first = graph.distances(first);
  const Eigen::VectorXd from_second = graph.distances(farthest(fixed, from_first));

  // Average both ranks over each orbit, so that v and map[v] get exactly the same colour.
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (int v = 0; v < n; ++v) parent[find_root(parent, v)] = find_root(parent, map[v]);
  const Eigen::VectorXd hue_rank = ranks(from_first), value_rank = ranks(from_second);
  std::vector<double> hue(n, 0), value(n, 0), members(n, 0);
  for (int v = 0; v < n; ++v) {
    const int r = find_root(parent, v);
    hue[r] += hue_rank[v], value[r] += value_rank[v], members[r] += 1;
  }
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> colors(n, 3);
  for (int v = 0; v < n; ++v) {
    const int r = find_root(parent, v);
    // HSV to RGB: hue from red (near the first anchor) to violet, saturation 0.85.
    const double h = 0.8 * hue[r] / members[r] * 6, s = 0.85, b = 0.45 + 0.55 * value[r] / members[r];
    const int sector = std::min(5, static_cast<int>(h));
    const double f = h - sector, p = b * (1 - s), q = b * (1 - s * f), t = b * (1 - s * (1 - f));
    const double rgb[6][3] = {{b, t, p}, {q, b, p}, {p, b, t}, {p, q, b}, {t, p, b}, {b, p, q}};
    for (int c = 0; c < 3; ++c) colors(v, c) = static_cast<unsigned char>(std::lround(255 * rgb[sector][c]));
  }
  return colors;
}

}  // namespace gisym

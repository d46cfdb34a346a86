#include "gisym/feature_seeds.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "gisym/nearest_neighbors.h"

namespace gisym {
namespace {

// The heat kernel signature at time t: sum_k exp(-lambda_k t) phi_k(v)^2 (the constant
// eigenfunction, the same everywhere, left out).
Eigen::VectorXd heat_kernel_signature(const Eigen::MatrixXd& basis, const Eigen::VectorXd& eigenvalues, double t) {
  const Eigen::VectorXd decay = (-t * eigenvalues.array()).exp().matrix();
  return basis.array().square().matrix() * decay;
}

// The vertices where the signature is largest within `radius` (one ring first, then the
// features kept in decreasing order, each farther than `radius` from every one before).
std::vector<int> signature_maxima(const EdgeGraph& graph, const Eigen::VectorXd& h, double radius, int count) {
  std::vector<int> peaks;
  for (Eigen::Index v = 0; v < h.size(); ++v) {
    const auto [begin, end] = graph.neighbours(static_cast<int>(v));
    if (std::all_of(begin, end, [&](int u) { return h[v] > h[u] || (h[v] == h[u] && v < u); })) peaks.push_back(static_cast<int>(v));
  }
  std::stable_sort(peaks.begin(), peaks.end(), [&](int a, int b) { return h[a] > h[b]; });
  std::vector<int> features;
  std::vector<std::pair<int, double>> reached;
  std::vector<bool> near(static_cast<size_t>(h.size()), false);
  for (const int v : peaks) {
    if (static_cast<int>(features.size()) >= count) break;
    if (near[static_cast<size_t>(v)]) continue;
    features.push_back(v);
    graph.within(v, radius, reached);
    for (const auto& [u, d] : reached) near[static_cast<size_t>(u)] = true;
  }
  return features;
}

}  // namespace

FeatureSeeds feature_seeds(const EdgeGraph& graph, const Eigen::MatrixXd& basis, const Eigen::VectorXd& eigenvalues,
                           const std::vector<int>& on, const FeatureSeedOptions& options) {
  FeatureSeeds seeds;
  if (options.features < 3 || basis.cols() == 0 || on.empty() || !(eigenvalues[0] > 0)) return seeds;
  const Eigen::VectorXd h = heat_kernel_signature(basis, eigenvalues, options.heat_time / eigenvalues[0]);
  seeds.features = signature_maxima(graph, h, options.radius, options.features);
  const std::vector<int>& f = seeds.features;
  const int m = static_cast<int>(f.size());
  if (m < 3) return seeds;
  // Distances from each feature to every vertex; between the features.
  std::vector<Eigen::VectorXd> from(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) from[static_cast<size_t>(i)] = graph.distances(f[static_cast<size_t>(i)]);
  const auto d = [&](int i, int j) { return from[static_cast<size_t>(i)][f[static_cast<size_t>(j)]]; };
  const auto alike = [&](int i, int j) {
    const double a = h[f[static_cast<size_t>(i)]], b = h[f[static_cast<size_t>(j)]];
    return std::abs(a - b) <= options.signature_tolerance * std::max(a, b);
  };
  const double tol = options.distance_tolerance;
  // Each correspondence of a triple of anchors (a feature and its two nearest; every feature in
  // turn, so that one without a counterpart does not hide the rest), extended to the features
  // that fit it: feature i goes to the feature whose distances to the anchors' images are
  // nearest to i's to the anchors.
  std::map<std::vector<int>, double> correspondences;  // feature -> its image (-1: none), and the misfit
  std::vector<int> by_distance(static_cast<size_t>(m));
  for (int first = 0; first < m; ++first) {
    std::iota(by_distance.begin(), by_distance.end(), 0);
    std::stable_sort(by_distance.begin(), by_distance.end(), [&](int i, int j) { return d(first, i) < d(first, j); });
    const int anchors[3] = {first, by_distance[1], by_distance[2]};
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        for (int c = 0; c < m; ++c) {
          const int image[3] = {a, b, c};
          if (a == b || b == c || a == c) continue;
          bool fits = true;
          for (int s = 0; s < 3 && fits; ++s) {
            fits = alike(anchors[s], image[s]);
            for (int t = s + 1; t < 3 && fits; ++t) fits = std::abs(d(anchors[s], anchors[t]) - d(image[s], image[t])) <= tol;
          }
          if (!fits) continue;
          std::vector<int> pi(static_cast<size_t>(m), -1);
          double misfit = 0;
          for (int i = 0; i < m; ++i) {
            double best = 3 * tol;
            for (int k = 0; k < m; ++k) {
              if (!alike(i, k)) continue;
              double cost = 0;
              for (int s = 0; s < 3; ++s) cost += std::abs(d(i, anchors[s]) - d(k, image[s]));
              if (cost <= best) best = cost, pi[static_cast<size_t>(i)] = k;
            }
            if (pi[static_cast<size_t>(i)] >= 0) misfit += best;
          }
          bool identity = true;
          for (int i = 0; i < m; ++i) identity = identity && pi[static_cast<size_t>(i)] == i;
          if (identity) continue;
          const auto [at, inserted] = correspondences.emplace(pi, misfit);
          if (!inserted) at->second = std::min(at->second, misfit);
        }
  }
  std::vector<std::pair<double, std::vector<int>>> ranked;
  for (const auto& [pi, misfit] : correspondences) ranked.emplace_back(misfit, pi);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  if (static_cast<int>(ranked.size()) > options.max_seeds) ranked.resize(static_cast<size_t>(options.max_seeds));
  // Each start map: v in `on` goes to the u in `on` whose distances to the features' images
  // are nearest to v's to the features (the features without an image left out).
  for (const auto& [misfit, pi] : ranked) {
    std::vector<int> kept;
    for (int i = 0; i < m; ++i)
      if (pi[static_cast<size_t>(i)] >= 0) kept.push_back(i);
    RowMatrix queries(static_cast<Eigen::Index>(on.size()), static_cast<Eigen::Index>(kept.size()));
    RowMatrix targets(queries.rows(), queries.cols());
    for (size_t r = 0; r < on.size(); ++r)
      for (size_t c = 0; c < kept.size(); ++c) {
        const int i = kept[c];
        queries(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = from[static_cast<size_t>(i)][on[r]];
        targets(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = from[static_cast<size_t>(pi[static_cast<size_t>(i)])][on[r]];
      }
    Eigen::VectorXi nearest;
    Eigen::VectorXd squared_distance;
    all_pairs_nearest(queries, targets, nearest, squared_distance);
    seeds.maps.push_back(nearest);
  }
  return seeds;
}

}  // namespace gisym

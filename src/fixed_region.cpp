#include "gisym/fixed_region.h"

#include <algorithm>
#include <stdexcept>

namespace gisym {

FixedRegion::FixedRegion(const EdgeGraph& graph, const std::vector<int>& samples, const Eigen::VectorXd& weights,
                         double radius, bool wide)
    : near_vertices_(samples.size()), wide_vertices_(samples.size()), near_samples_(samples.size()), weights_(weights),
      wide_(wide) {
  int vertices = 0;
  for (const int v : samples) vertices = std::max(vertices, v + 1);
  position_.assign(static_cast<size_t>(vertices), -1);
  for (size_t r = 0; r < samples.size(); ++r) position_[static_cast<size_t>(samples[r])] = static_cast<int>(r);
  std::vector<std::pair<int, double>> reached;
  for (size_t r = 0; r < samples.size(); ++r) {
    graph.within(samples[r], (wide ? 2 : 1) * radius, reached);
    for (const auto& [v, d] : reached) {
      (d < radius ? near_vertices_ : wide_vertices_)[r].push_back(v);
      if (d < radius && v < vertices && position_[static_cast<size_t>(v)] >= 0)
        near_samples_[r].push_back(position_[static_cast<size_t>(v)]);
    }
    std::sort(near_vertices_[r].begin(), near_vertices_[r].end());
    std::sort(wide_vertices_[r].begin(), wide_vertices_[r].end());
  }
}

bool FixedRegion::near(int r, int v, bool wide) const {
  const std::vector<int>& ball = near_vertices_[static_cast<size_t>(r)];
  if (std::binary_search(ball.begin(), ball.end(), v)) return true;
  const std::vector<int>& ring = wide_vertices_[static_cast<size_t>(r)];
  return wide && std::binary_search(ring.begin(), ring.end(), v);
}

double FixedRegion::operator()(const Eigen::VectorXi& image) const {
  const auto in_place = [&](int r) { return near(r, image[r], false); };
  double region = 0;
  for (size_t r = 0; r < near_samples_.size(); ++r) {
    const std::vector<int>& ball = near_samples_[r];  // the sample itself included
    if (std::all_of(ball.begin(), ball.end(), in_place)) region += weights_[static_cast<Eigen::Index>(r)];
  }
  return weights_.sum() > 0 ? region / weights_.sum() : 0.0;
}

double FixedRegion::agreement(const Eigen::VectorXi& a, const Eigen::VectorXi& b, int stride, bool wide) const {
  if (wide && !wide_) throw std::logic_error("FixedRegion::agreement: within twice the radius of a region built without it");
  double agree = 0, total = 0;
  for (Eigen::Index r = 0; r < a.size(); r += std::max(stride, 1)) {
    total += weights_[r];
    const int p = a[r] >= 0 && a[r] < static_cast<int>(position_.size()) ? position_[static_cast<size_t>(a[r])] : -1;
    if (p >= 0 && near(p, b[r], wide)) agree += weights_[r];
  }
  return total > 0 ? agree / total : 0.0;
}

}  // namespace gisym

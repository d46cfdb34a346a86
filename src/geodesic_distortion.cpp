#include "gisym/geodesic_distortion.h"

#include <cmath>
#include <utility>

#include "gisym/validate_mesh.h"

namespace gisym {

GeodesicDistortion::GeodesicDistortion(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::vector<int> sources,
                                       std::vector<int> targets)
    : graph_(V, F), sources_(std::move(sources)), targets_(std::move(targets)),
      scale_(1.0 / std::sqrt(surface_area(V, F))) {}

const Eigen::VectorXd& GeodesicDistortion::field(int source) {
  {
    const std::lock_guard<std::mutex> lock(fields_mutex_);
    if (const auto it = fields_.find(source); it != fields_.end()) return it->second;
  }
  // Computed unlocked; two threads that both compute a field get the same one, kept once.
  Eigen::VectorXd distances = graph_.distances(source);
  const std::lock_guard<std::mutex> lock(fields_mutex_);
  return fields_.emplace(source, std::move(distances)).first->second;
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

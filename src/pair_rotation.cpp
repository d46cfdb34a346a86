#include "gisym/pair_rotation.h"

#include <algorithm>
#include <cmath>

#include "gisym/negative_eigenfunctions.h"
#include "gisym/symmetry_detection.h"

namespace gisym {
namespace {

void rotate_pair(Eigen::MatrixXd& s, int a, double angle) {
  const double c = std::cos(angle), t = std::sin(angle);
  const Eigen::VectorXd first = s.col(a), second = s.col(a + 1);
  s.col(a) = c * first + t * second;
  s.col(a + 1) = -t * first + c * second;
}

}  // namespace

std::vector<PairRotation> mixed_pair_rotations(const Eigen::MatrixXd& signature, const Eigen::VectorXd& eigenvalues,
                                               const Eigen::VectorXd& weights, const std::vector<int>& queries,
                                               double negative_threshold, const PairRotationOptions& options) {
  std::vector<PairRotation> rotations;
  if (options.max_gap <= 0 || options.angles < 2 || queries.empty()) return rotations;
  // The test runs among the queries: nearest neighbours among them, sums over 500 of them.
  Eigen::MatrixXd s = signature(queries, Eigen::all);
  const Eigen::VectorXd w = weights(queries);
  const std::vector<int> sums = sample_vertices(static_cast<int>(queries.size()), 500);
  for (int a = 0; a + 1 < s.cols(); ++a) {
    const double gap = (eigenvalues[a + 1] - eigenvalues[a]) / eigenvalues[a + 1];
    if (gap >= options.max_gap) continue;
    // The E_i of the pair's first coordinate rotated by `angle` (by pi / 2: the second's own).
    auto energy = [&](double angle) {
      Eigen::MatrixXd rotated = s;
      rotate_pair(rotated, a, angle);
      return normalized_eigenfunction_energy(rotated, w, sums, a);
    };
    const double unrotated = std::min(energy(0), energy(M_PI / 2));
    if (unrotated <= negative_threshold) continue;  // the sign test already sees a negative one
    const double step = M_PI / options.angles;
    double best_angle = 0, best = unrotated;
    for (int k = 1; k < options.angles; ++k) {
      if (2 * k == options.angles) continue;  // pi / 2 swaps the two: measured above
      const double e = energy(k * step);
      if (e < best) best = e, best_angle = k * step;
    }
    if (best_angle == 0) continue;
    for (const double angle : {best_angle - step / 2, best_angle + step / 2}) {
      const double e = energy(angle);
      if (e < best) best = e, best_angle = angle;
    }
    if (best > negative_threshold || best > options.min_gain * unrotated) continue;
    PairRotation r;
    r.coordinate = a;
    r.angle = best_angle;
    r.energy = best;
    r.unrotated = unrotated;
    rotate_pair(s, a, r.angle);
    rotations.push_back(r);
  }
  return rotations;
}

void rotate_pairs(Eigen::MatrixXd& signature, const std::vector<PairRotation>& rotations) {
  for (const PairRotation& r : rotations) rotate_pair(signature, r.coordinate, r.angle);
}

}  // namespace gisym

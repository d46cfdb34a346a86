#include "gisym/vertex_order.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>

namespace gisym {
namespace {

// x rounded to 20 significant bits, as (exponent, mantissa) packed into one word.
uint64_t rounded_bits(double x) {
  int exponent = 0;
  const double mantissa = std::frexp(x, &exponent);  // in [0.5, 1), or 0
  const auto q = static_cast<uint64_t>(std::llround(std::ldexp(mantissa, 20)));
  return (static_cast<uint64_t>(static_cast<uint32_t>(exponent)) << 32) ^ q;
}

// splitmix64's finaliser: neighbouring inputs give unrelated outputs.
uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<int> intrinsic_vertex_order(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::Index n = V.rows();
  Eigen::VectorXd area = Eigen::VectorXd::Zero(n), edges = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double face_area = 0.5 * (b - a).cross(c - a).norm();
    const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
    const double at[3] = {ab + ca, ab + bc, bc + ca};  // the face's two edges at each corner
    for (int k = 0; k < 3; ++k) {
      area[F(f, k)] += face_area;
      edges[F(f, k)] += at[k];
    }
  }
  std::vector<uint64_t> key(static_cast<size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v)
    key[static_cast<size_t>(v)] = mix(mix(rounded_bits(area[v])) ^ rounded_bits(edges[v]));
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int u, int v) { return key[static_cast<size_t>(u)] < key[static_cast<size_t>(v)]; });
  return order;
}

std::vector<int> leading(const std::vector<int>& items, int count) {
  return {items.begin(), items.begin() + std::clamp<std::ptrdiff_t>(count, 0, static_cast<std::ptrdiff_t>(items.size()))};
}

std::vector<int> leading_positions(int n, int count) {
  std::vector<int> out(static_cast<size_t>(std::clamp(count, 0, std::max(n, 0))));
  std::iota(out.begin(), out.end(), 0);
  return out;
}

}  // namespace gisym

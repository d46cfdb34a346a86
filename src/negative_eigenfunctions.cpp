#include "gisym/negative_eigenfunctions.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "gisym/parallel.h"
#include "gisym/sign_sequence.h"

namespace gisym {
namespace {

// The sum over `queries` of w_q times the squared distance from the query pattern to the nearest
// data pattern, where both patterns take |s| on every coordinate but `keep` and the queries also
// negate `flip` (one of `keep`).
double flip_energy(const Eigen::MatrixXd& s, const Eigen::VectorXd& w, const std::vector<int>& queries,
                   const std::vector<int>& keep, int flip) {
  Eigen::MatrixXd data = s.cwiseAbs();
  for (const int c : keep) data.col(c) = s.col(c);
  SignSequence signs(static_cast<size_t>(s.cols()), 1);
  signs[static_cast<size_t>(flip)] = -1;
  return sign_sequence_energy(data, w, queries, signs);
}

// The cost of negating coordinate c at every query point: sum_q w_q 4 s_c(q)^2.
double flip_cost(const Eigen::MatrixXd& s, const Eigen::VectorXd& w, const std::vector<int>& queries, int c) {
  SignSequence signs(static_cast<size_t>(s.cols()), 1);
  signs[static_cast<size_t>(c)] = -1;
  return identity_energy(s, w, queries, signs);
}

}  // namespace

double normalized_eigenfunction_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                       const std::vector<int>& queries, int i) {
  return flip_energy(signature, w, queries, {i}, i) / flip_cost(signature, w, queries, i);
}

std::vector<EigenfunctionTest> negative_eigenfunctions(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                                       const std::vector<int>& queries, double threshold) {
  // One task per coordinate: each search is too small to share among the threads well.
  std::vector<EigenfunctionTest> tests(static_cast<size_t>(signature.cols()));
  parallel_tasks(signature.cols(), [&](long i) {
    EigenfunctionTest& t = tests[static_cast<size_t>(i)];
    t.coordinate = static_cast<int>(i);
    t.energy = flip_energy(signature, w, queries, {t.coordinate}, t.coordinate);
    t.normalized = t.energy / flip_cost(signature, w, queries, t.coordinate);
    t.negative = t.normalized <= threshold;
  });
  return tests;
}

std::vector<CouplingTest> couple_eigenfunctions(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                                const std::vector<int>& queries, const std::vector<int>& negative,
                                                double threshold) {
  std::vector<CouplingTest> tests;
  for (size_t a = 0; a < negative.size(); ++a)
    for (size_t b = a + 1; b < negative.size(); ++b) {
      CouplingTest t;
      t.i = negative[a];
      t.j = negative[b];
      tests.push_back(t);
    }
  parallel_tasks(static_cast<long>(tests.size()), [&](long k) {  // one task per pair, as above
    CouplingTest& t = tests[static_cast<size_t>(k)];
    t.energy_ij = flip_energy(signature, w, queries, {t.i, t.j}, t.j) / flip_cost(signature, w, queries, t.j);
    t.energy_ji = flip_energy(signature, w, queries, {t.i, t.j}, t.i) / flip_cost(signature, w, queries, t.i);
    t.coupled = t.energy_ij > threshold && t.energy_ji > threshold;
  });
  return tests;
}

std::vector<std::vector<int>> coupling_groups(const std::vector<int>& negative,
                                              const std::vector<CouplingTest>& couplings) {
  std::map<int, int> parent;
  for (const int c : negative) parent[c] = c;
  auto root = [&](int x) {
    while (parent[x] != x) x = parent[x];
    return x;
  };
  for (const auto& t : couplings)
    if (t.coupled) {
      const int a = root(t.i), b = root(t.j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::map<int, std::vector<int>> by_root;
  for (const int c : negative) by_root[root(c)].push_back(c);
  std::vector<std::vector<int>> groups;
  for (auto& [r, members] : by_root) groups.push_back(members);
  return groups;
}

}  // namespace gisym

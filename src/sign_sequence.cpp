#include "gisym/sign_sequence.h"

namespace gisym {

std::string to_string(const SignSequence& signs) {
  std::string text;
  for (const int s : signs) text += s > 0 ? '+' : '-';
  return text;
}

RowMatrix apply_signs(const Eigen::MatrixXd& signature, const SignSequence& signs) {
  RowMatrix flipped = signature;
  for (size_t c = 0; c < signs.size(); ++c)
    if (signs[c] < 0) flipped.col(static_cast<Eigen::Index>(c)) *= -1.0;
  return flipped;
}

RowMatrix signed_queries(const Eigen::MatrixXd& signature, const std::vector<int>& queries, const SignSequence& signs) {
  RowMatrix q = signature(queries, Eigen::all);
  for (size_t c = 0; c < signs.size(); ++c)
    if (signs[c] < 0) q.col(static_cast<Eigen::Index>(c)) *= -1.0;
  return q;
}

double sign_sequence_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                            const std::vector<int>& queries, const SignSequence& signs) {
  Eigen::VectorXi index;
  Eigen::VectorXd d2;
  all_pairs_nearest(signed_queries(signature, queries, signs), RowMatrix(signature), index, d2);
  double energy = 0;
  for (size_t r = 0; r < queries.size(); ++r) energy += weights[queries[r]] * d2[static_cast<Eigen::Index>(r)];
  return energy;
}

double identity_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                       const std::vector<int>& queries, const SignSequence& signs) {
  double energy = 0;
  for (const int q : queries)
    for (size_t c = 0; c < signs.size(); ++c)
      if (signs[c] < 0) energy += weights[q] * 4.0 * signature(q, static_cast<Eigen::Index>(c)) * signature(q, static_cast<Eigen::Index>(c));
  return energy;
}

}  // namespace gisym

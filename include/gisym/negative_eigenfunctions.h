// Stage 5a: potentially negative eigenfunctions (paper, section 4.1) and their coupling (4.2).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace gisym {

// The test of one signature coordinate i.
struct EigenfunctionTest {
  int coordinate = 0;         // index into the restricted signature
  double energy = 0;          // E_i = sum_p w_p min_q ||s_i^-(p) - s_i^+(q)||^2
  double normalized = 0;      // E_i / sum_p w_p 4 s_i(p)^2 (0: negative for some symmetry; ~1: never)
  bool negative = false;      // normalized <= the threshold: potentially negative
};

// The normalised E_i of coordinate i (EigenfunctionTest::normalized; see below).
double normalized_eigenfunction_energy(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                       const std::vector<int>& queries, int i);

// E_i for every coordinate of `signature` (#V x d), queries over `queries` with weights `w`.
// s_i^+(p) keeps coordinate i and takes the absolute value of the others; s_i^- also negates i.
// The nearest neighbours are exact (sign_sequence_energy).
std::vector<EigenfunctionTest> negative_eigenfunctions(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                                       const std::vector<int>& queries, double threshold);

// The coupling test of two potentially negative coordinates i < j.
struct CouplingTest {
  int i = 0, j = 0;
  double energy_ij = 0;   // E_ij normalised like E_i (by the cost of flipping j)
  double energy_ji = 0;   // E_ji normalised by the cost of flipping i
  bool coupled = false;   // both above the threshold: no symmetry negates one without the other
};

// E_ij and E_ji for every pair of coordinates in `negative` (ascending coordinates).
std::vector<CouplingTest> couple_eigenfunctions(const Eigen::MatrixXd& signature, const Eigen::VectorXd& w,
                                                const std::vector<int>& queries, const std::vector<int>& negative,
                                                double threshold);

// Joins coupled pairs that share a coordinate until the groups are disjoint (paper, 4.2);
// a negative coordinate coupled with none is a group of its own. Groups sorted, ascending.
std::vector<std::vector<int>> coupling_groups(const std::vector<int>& negative,
                                              const std::vector<CouplingTest>& couplings);

}  // namespace gisym

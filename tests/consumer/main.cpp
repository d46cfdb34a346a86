// Calls the stages one by one, without the CLI: read, validate, Laplacian, spectrum, signature,
// pair rotations, detection, correspondence. Prints the best symmetry's sign sequence and its map's first entries.
#include <gisym/correspondence.h>
#include <gisym/laplace_spectrum.h>
#include <gisym/laplacian.h>
#include <gisym/pair_rotation.h>
#include <gisym/read_mesh.h>
#include <gisym/restricted_signature.h>
#include <gisym/symmetry_detection.h>
#include <gisym/validate_mesh.h>

#include <cmath>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  gisym::read_mesh(argv[1], V, F);
  gisym::MeshInfo info;
  gisym::validate_mesh(argv[1], V, F, info);
  V /= std::sqrt(info.area);
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  gisym::cotan_laplacian(V, F, K, A);
  Eigen::VectorXd evals;
  Eigen::MatrixXd evecs;
  gisym::laplace_spectrum(K, A, 30, -1e-2, evals, evecs);
  const auto indices = gisym::non_repeated_eigenvalues(evals, 0.02, 15);
  Eigen::MatrixXd s = gisym::restricted_signature(evals, evecs, indices);
  const auto queries = gisym::sample_vertices(static_cast<int>(V.rows()), 2000);
  const gisym::DetectionOptions options;
  gisym::rotate_pairs(s, gisym::mixed_pair_rotations(s, evals(indices), A, queries, options.negative_threshold, {}));
  const auto result = gisym::detect_symmetries(s, A, queries, options);
  if (result.symmetries.empty()) {
    std::cout << "none\n";
    return 0;
  }
  const auto& best = result.candidates[static_cast<size_t>(result.symmetries[0])];
  const Eigen::VectorXi map = gisym::symmetry_correspondence(s, best.signs);
  std::cout << gisym::to_string(best.signs) << " " << map.size() << "\n";
  return 0;
}

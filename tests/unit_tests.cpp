// C++ unit tests of gisym's stages, run by ctest (scripts/test). No framework: each check prints
// its name and the numbers it compared, and any failure makes the program exit non-zero.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "gisym/correspondence.h"
#include "gisym/edge_graph.h"
#include "gisym/error.h"
#include "gisym/fixed_region.h"
#include "gisym/laplace_spectrum.h"
#include "gisym/laplacian.h"
#include "gisym/map_refinement.h"
#include "gisym/mesh_transfer.h"
#include "gisym/nearest_neighbors.h"
#include "gisym/negative_eigenfunctions.h"
#include "gisym/orientation_features.h"
#include "gisym/pair_rotation.h"
#include "gisym/parallel.h"
#include "gisym/point_cloud_laplacian.h"
#include "gisym/point_cloud_surface.h"
#include "gisym/restricted_signature.h"
#include "gisym/sign_sequence.h"
#include "gisym/symmetry_group.h"
#include "gisym/simplify_mesh.h"
#include "gisym/validate_mesh.h"
#include "../src/cgal_surface_mesh.h"

namespace {

int failures = 0, checks = 0;

void check(bool ok, const std::string& what) {
  ++checks;
  if (!ok) ++failures;
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
}

// An icosphere of radius 1: the icosahedron, subdivided `levels` times, projected to the sphere.
void icosphere(int levels, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : P) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& f : T) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    T = next;
  }
  V.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t i = 0; i < T.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = T[i].transpose();
}

// The unit sphere's Laplace-Beltrami eigenvalues are l(l+1) with multiplicity 2l+1.
void test_sphere_spectrum(const std::string& name,
                          const std::function<void(const Eigen::MatrixXd&, const Eigen::MatrixXi&,
                                                   Eigen::SparseMatrix<double>&, Eigen::VectorXd&)>& laplacian,
                          double tolerance) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  icosphere(4, V, F);  // 2562 vertices
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  laplacian(V, F, K, A);
  Eigen::VectorXd evals;
  Eigen::MatrixXd evecs;
  gisym::SpectrumInfo info;
  // 20 computed, 16 checked: Lanczos resolves an exactly repeated eigenvalue only through
  // roundoff, so the last cluster of those asked for (here 12, x7) may come back incomplete.
  gisym::laplace_spectrum(K, A, 20, -1e-2, evals, evecs, &info);
  evecs.conservativeResize(Eigen::NoChange, 16);
  evals.conservativeResize(16);
  double worst = std::abs(evals[0]);
  int k = 1;
  for (int l = 1; l <= 3; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++k) worst = std::max(worst, std::abs(evals[k] - l * (l + 1)) / (l * (l + 1)));
  check(worst < tolerance, name + ": sphere eigenvalues 0, 2 (x3), 6 (x5), 12 (x7) within " +
                               std::to_string(tolerance) + " (worst relative error " + std::to_string(worst) + ")");
  check(info.max_residual < 1e-6, name + ": residual " + std::to_string(info.max_residual) + " < 1e-6");
  const Eigen::MatrixXd gram = evecs.transpose() * A.asDiagonal() * evecs;
  const double off = (gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff();
  check(off < 1e-8, name + ": eigenvectors are A-orthonormal (max deviation " + std::to_string(off) + ")");
  std::vector<int> dropped;
  const std::vector<int> kept = gisym::non_repeated_eigenvalues(evals, 0.05, 15, &dropped);
  check(kept.empty() && dropped.size() == 14,
        name + ": every sphere eigenvalue is repeated (" + std::to_string(dropped.size()) + " dropped, " +
            std::to_string(kept.size()) + " kept)");
}

// An ellipsoid of distinct axes (mostly non-repeated eigenvalues), 2562 vertices, scaled to area 1
// as the detector scales every mesh.
void area_one_ellipsoid(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  icosphere(4, V, F);
  V = V * Eigen::Vector3d(1.0, 0.7, 0.45).asDiagonal();
  V /= std::sqrt(gisym::surface_area(V, F));
}

// The area-1 ellipsoid (V, F), its vertex areas A and its first `count` non-constant cotangent
// eigenfunctions (#V x count, A-orthonormal).
Eigen::MatrixXd ellipsoid_eigenbasis(int count, Eigen::MatrixXd& V, Eigen::MatrixXi& F, Eigen::VectorXd& A) {
  area_one_ellipsoid(V, F);
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  gisym::cotan_laplacian(V, F, K, A);
  gisym::laplace_spectrum(K, A, count + 1, -1e-2, values, vectors);
  return vectors.rightCols(count);
}

// The preconditioned Belkin-Sun-Wang eigensolver against the direct one on an ellipsoid (distinct
// axes: mostly non-repeated eigenvalues), at the detector's defaults (area 1, shift -1e-2).
void test_belkin_spectrum() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  area_one_ellipsoid(V, F);
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  gisym::belkin_laplacian(V, F, 2.0, 3.0, true, K, A);
  const int count = 20;
  Eigen::VectorXd direct_values, values;
  Eigen::MatrixXd direct_vectors, vectors;
  gisym::SpectrumInfo info;
  gisym::laplace_spectrum(K, A, count, -1e-2, direct_values, direct_vectors);
  gisym::belkin_spectrum(V, F, K, A, 2.0, count, -1e-2, values, vectors, &info);
  double value_error = 0, vector_error = 0;
  int compared = 0;
  for (int k = 1; k < count; ++k) {
    value_error = std::max(value_error, std::abs(values[k] - direct_values[k]) / direct_values[k]);
    // Eigenvectors are defined (up to sign) only where the eigenvalue is apart from its neighbours.
    const double gap = std::min(direct_values[k] - direct_values[k - 1],
                                k + 1 < count ? direct_values[k + 1] - direct_values[k] : direct_values[k]);
    if (gap < 0.02 * direct_values[k]) continue;
    ++compared;
    vector_error = std::max(vector_error, 1 - std::abs(vectors.col(k).dot(A.asDiagonal() * direct_vectors.col(k))));
  }
  check(value_error < 1e-4, "belkin_spectrum: eigenvalues within 1e-4 of the direct solve (worst relative " +
                                std::to_string(value_error) + ", " + std::to_string(info.iterations) + " iterations)");
  check(compared >= 10 && vector_error < 1e-5,
        "belkin_spectrum: " + std::to_string(compared) + " non-repeated eigenvectors within 1e-5 of the direct solve "
        "(worst 1 - |<phi, phi_direct>_A| = " + std::to_string(vector_error) + ")");
}

void test_non_repeated() {
  Eigen::VectorXd evals(8);
  evals << 0, 1.0, 2.0, 2.01, 3.0, 4.0, 4.05, 5.0;
  std::vector<int> dropped;
  const std::vector<int> kept = gisym::non_repeated_eigenvalues(evals, 0.02, 10, &dropped);
  check(kept == std::vector<int>({1, 4}) && dropped == std::vector<int>({2, 3, 5, 6}),
        "non_repeated_eigenvalues keeps 1 and 4, drops the close pairs (2, 3) and (5, 6), never uses the last");
}

void test_signature() {
  Eigen::VectorXd evals(3);
  evals << 0, 4, 9;
  Eigen::MatrixXd evecs(2, 3);
  evecs << 1, 2, 3, 1, -2, 6;
  const Eigen::MatrixXd s = gisym::restricted_signature(evals, evecs, {1, 2});
  check(std::abs(s(0, 0) - 1) < 1e-15 && std::abs(s(1, 0) + 1) < 1e-15 && std::abs(s(0, 1) - 1) < 1e-15 &&
            std::abs(s(1, 1) - 2) < 1e-15,
        "restricted_signature divides phi_k by sqrt(lambda_k)");
}

// A hand-made embedding: points (x, y) on a grid of (2 half + 1) x count points symmetric under
// x -> -x, with a third coordinate that is even in x. Coordinate 0 (x) is negative for the
// mirror, 1 and 2 are not. Equal weights; `all` receives every row.
Eigen::MatrixXd mirror_embedding(int half, int count, double dx, double dy, Eigen::VectorXd& w, std::vector<int>& all) {
  std::vector<Eigen::RowVector3d> rows;
  for (int i = -half; i <= half; ++i)
    for (int j = 0; j < count; ++j) {
      const double x = i * dx, y = 0.2 + j * dy + 0.01 * i * i;
      rows.push_back({x, y, 0.5 * x * x + 0.3 * y * y * y});
    }
  Eigen::MatrixXd s(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t k = 0; k < rows.size(); ++k) s.row(static_cast<Eigen::Index>(k)) = rows[k];
  w = Eigen::VectorXd::Constant(s.rows(), 1.0 / static_cast<double>(s.rows()));
  all.clear();
  for (int k = 0; k < s.rows(); ++k) all.push_back(k);
  return s;
}

void test_negative_eigenfunctions() {
  Eigen::VectorXd w;
  std::vector<int> all;
  const Eigen::MatrixXd s = mirror_embedding(5, 7, 0.3, 0.25, w, all);
  const auto tests = gisym::negative_eigenfunctions(s, w, all, 0.1);
  check(tests[0].negative && tests[0].normalized < 1e-12,
        "E_0 of the mirror coordinate is 0 (" + std::to_string(tests[0].normalized) + ")");
  check(!tests[1].negative && !tests[2].negative,
        "E_1, E_2 of the even coordinates are large (" + std::to_string(tests[1].normalized) + ", " +
            std::to_string(tests[2].normalized) + ")");
  const gisym::SignSequence mirror = {-1, 1, 1};
  const double e = gisym::sign_sequence_energy(s, w, all, mirror);
  check(e < 1e-20, "E(S) of the mirror's sign sequence is 0 (" + std::to_string(e) + ")");
  const Eigen::VectorXi map = gisym::symmetry_correspondence(s, mirror);
  bool exact = true;
  for (int k = 0; k < s.rows(); ++k) exact = exact && std::abs(s(map[k], 0) + s(k, 0)) < 1e-12 && map[map[k]] == k;
  check(exact && gisym::involution_share(map) == 1.0, "the mirror's correspondence is the exact reflection");
}

// The same kind of embedding with its mirror coordinate x mixed into y by a rotation of 40
// degrees, as two eigenfunctions of close eigenvalues mix: neither mixed coordinate is negative,
// and mixed_pair_rotations() finds the rotation that unmixes them (to within its angle step).
void test_pair_rotation() {
  Eigen::VectorXd w;
  std::vector<int> all;
  const Eigen::MatrixXd s = mirror_embedding(10, 15, 0.15, 0.12, w, all);
  const Eigen::VectorXd eigenvalues = (Eigen::VectorXd(3) << 1.0, 1.1, 3.0).finished();
  const double threshold = 0.25;
  const gisym::PairRotationOptions options;
  check(gisym::mixed_pair_rotations(s, eigenvalues, w, all, threshold, options).empty(),
        "pair rotation: none where a coordinate is already negative");
  const double alpha = 40 * M_PI / 180;
  Eigen::MatrixXd mixed = s;
  mixed.col(0) = std::cos(alpha) * s.col(0) - std::sin(alpha) * s.col(1);
  mixed.col(1) = std::sin(alpha) * s.col(0) + std::cos(alpha) * s.col(1);
  const double e0 = gisym::normalized_eigenfunction_energy(mixed, w, all, 0),
               e1 = gisym::normalized_eigenfunction_energy(mixed, w, all, 1);
  const auto rotations = gisym::mixed_pair_rotations(mixed, eigenvalues, w, all, threshold, options);
  const double step = M_PI / options.angles / 2;
  gisym::rotate_pairs(mixed, rotations);
  const double unmixed = gisym::normalized_eigenfunction_energy(mixed, w, all, 0);
  check(e0 > threshold && e1 > threshold && rotations.size() == 1 && rotations[0].coordinate == 0 &&
            std::abs(rotations[0].angle - alpha) <= step + 1e-12 && unmixed <= threshold,
        "pair rotation: mixed E_0, E_1 " + std::to_string(e0) + ", " + std::to_string(e1) + " (> 0.25); " +
            std::to_string(rotations.size()) + " rotation (1) by " +
            std::to_string(rotations.empty() ? 0.0 : rotations[0].angle * 180 / M_PI) +
            " degrees (40, within the step); E_0 after it " + std::to_string(unmixed) + " (<= 0.25)");
}

// The orientation features under the ellipsoid's exact self-maps: a mirror (x -> -x) carries them
// as orientation_transform(C, 6, -1) predicts, a half-turn about z (x, y -> -x, -y) as
// orientation_transform(C, 6, +1) does, each with the other sign far off.
void test_orientation_features() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::VectorXd A;
  const Eigen::MatrixXd basis = ellipsoid_eigenbasis(20, V, F, A);
  const gisym::OrientationFeatures g = gisym::orientation_features(V, F, basis, 6);
  const gisym::NearestNeighbors tree{gisym::RowMatrix(V)};
  for (const auto& [name, flip, sign] : {std::make_tuple("mirror", Eigen::Vector3d(-1, 1, 1), -1),
                                         std::make_tuple("half-turn", Eigen::Vector3d(-1, -1, 1), 1)}) {
    Eigen::VectorXi T;
    Eigen::VectorXd d2;
    tree.nearest(gisym::RowMatrix(V * flip.asDiagonal()), T, d2);
    Eigen::MatrixXd moved(V.rows(), basis.cols()), g_moved(V.rows(), g.values.cols());
    for (Eigen::Index v = 0; v < V.rows(); ++v) moved.row(v) = basis.row(T[v]), g_moved.row(v) = g.values.row(T[v]);
    const Eigen::MatrixXd C = basis.transpose() * A.asDiagonal() * moved;  // Phi o T = Phi C
    const double right = (g_moved - g.values * gisym::orientation_transform(C, 6, sign)).norm() / g.values.norm();
    const double wrong = (g_moved - g.values * gisym::orientation_transform(C, 6, -sign)).norm() / g.values.norm();
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, ": relative residual %.1e with its sign, %.2f with the other", right, wrong);
    check(g.values.cols() == 15 && d2.maxCoeff() < 1e-20 && right < 1e-6 && wrong > 1,
          std::string("orientation features under the ") + name + numbers);
  }
}

}  // namespace

// NearestNeighbors' k nearest and all_pairs_nearest against a brute-force scan, and the correspondences' descent along
// the edges: under the identity functional map every vertex's nearest is itself, and the descent
// from the nearest of a tenth of the vertices must reach it.
void test_correspondence_search() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::VectorXd A;
  const Eigen::MatrixXd basis = ellipsoid_eigenbasis(30, V, F, A);

  const gisym::RowMatrix points = basis.topRows(500), queries = basis.bottomRows(50);
  const gisym::NearestNeighbors tree(points);
  Eigen::MatrixXi knn;
  tree.nearest(queries, 4, knn);
  int agree = 0;
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    std::vector<std::pair<double, int>> all;
    for (Eigen::Index p = 0; p < points.rows(); ++p) all.emplace_back((points.row(p) - queries.row(q)).squaredNorm(), static_cast<int>(p));
    std::sort(all.begin(), all.end());
    bool same = true;
    for (int c = 0; c < 4; ++c) same = same && knn(q, c) == all[static_cast<size_t>(c)].second;
    agree += same;
  }
  check(knn.cols() == 4 && agree == queries.rows(),
        "k nearest: the 4 nearest of " + std::to_string(agree) + " of 50 queries equal a brute-force scan's");

  // all_pairs_nearest over more than one block of queries (128) and of points (512), with every
  // point twice: the nearest is the scan's up to single-precision rounding (its exact distance
  // within 1e-6 of |q|^2 + |p|^2 of the scan's minimum), of two equal points the first, and the
  // distance returned is the exact one.
  gisym::RowMatrix doubled(1200, 30);
  doubled << basis.topRows(600), basis.topRows(600);
  const gisym::RowMatrix many = basis.bottomRows(300);
  Eigen::VectorXi nearest;
  Eigen::VectorXd d2;
  gisym::all_pairs_nearest(many, doubled, nearest, d2);
  const double largest_norm = doubled.rowwise().squaredNorm().maxCoeff();
  int exact = 0, nearly = 0;
  for (Eigen::Index q = 0; q < many.rows(); ++q) {
    Eigen::Index best = 0;
    const double least = (doubled.rowwise() - many.row(q)).rowwise().squaredNorm().minCoeff(&best);
    const double found = (doubled.row(nearest[q]) - many.row(q)).squaredNorm();
    exact += nearest[q] == best;
    nearly += nearest[q] < 600 && std::abs(d2[q] - found) <= 1e-12 * (found + 1e-300) &&
              found - least <= 1e-6 * (many.row(q).squaredNorm() + largest_norm);
  }
  check(nearly == many.rows() && exact >= many.rows() - 3,
        "all-pairs nearest: " + std::to_string(nearly) + " of 300 queries get the scan's nearest up to rounding (" +
            std::to_string(exact) + " exactly), the first of equal points, and its exact distance");

  std::vector<int> starts;
  for (int v = 0; v < V.rows(); v += 10) starts.push_back(v);
  const Eigen::VectorXi image =
      gisym::map_from_functional_map(basis, Eigen::MatrixXd::Identity(30, 30), gisym::EdgeGraph(V, F), starts, 0.5);
  int fixed = 0;
  for (Eigen::Index v = 0; v < image.size(); ++v) fixed += image[v] == v;
  check(fixed == image.size(), "correspondences: under C = I, " + std::to_string(fixed) + " of " +
                                   std::to_string(image.size()) + " vertices reach themselves from a tenth of them");

  // refine_symmetry_map from the identity with a tenth of the vertices, those at one end of the
  // ellipsoid (the largest first eigenfunction), sent to the vertex at the other end: descending
  // from that vertex alone, those stop in local minima; from the sample nearest to their image
  // too, every vertex reaches itself.
  const gisym::EdgeGraph graph(V, F);
  Eigen::Index other_end = 0;
  basis.col(1).minCoeff(&other_end);
  const double tenth = basis.col(1).maxCoeff() - 0.1 * (basis.col(1).maxCoeff() - basis.col(1).minCoeff());
  Eigen::VectorXi wrong = Eigen::VectorXi::LinSpaced(V.rows(), 0, static_cast<int>(V.rows()) - 1);
  int moved = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (basis(v, 1) > tenth) wrong[v] = static_cast<int>(other_end), ++moved;
  const Eigen::VectorXi alone =
      gisym::map_from_functional_map(basis, Eigen::MatrixXd::Identity(30, 30), graph, {}, 0, {}, &wrong);
  gisym::MapRefinementOptions rounds;
  rounds.samples = 500;
  const Eigen::VectorXi refined = gisym::refine_symmetry_map(basis, A, graph, wrong, rounds);
  int stuck = 0, reached = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) stuck += alone[v] != v, reached += refined[v] == v;
  check(stuck > 0 && reached == V.rows(),
        "refined map: of " + std::to_string(moved) + " vertices sent to the far end, " + std::to_string(stuck) +
            " stay stuck descending from there alone; " + std::to_string(reached) + " of " +
            std::to_string(V.rows()) + " reach themselves from the nearest sample too");
}

// simplify_mesh and mesh_transfer on the area-1 ellipsoid (2562 vertices) simplified to 800:
// about that many vertices, still a closed surface (Euler characteristic 2) of nearly the same
// area; the interpolation's rows are convex weights whose interpolated coarse positions lie
// within a coarse edge of the full vertices; the identity carried back moves no vertex farther
// than a coarse edge.
void test_simplify_and_transfer() {
  Eigen::MatrixXd V, Vc;
  Eigen::MatrixXi F, Fc;
  area_one_ellipsoid(V, F);
  check(!gisym::simplify_mesh(V, F, static_cast<int>(V.rows()), Vc, Fc) && Vc.rows() == 0,
        "simplify: a mesh of no more than the target's vertices is left as it is");
  const bool done = gisym::simplify_mesh(V, F, 800, Vc, Fc);
  Eigen::VectorXi labels;
  const int components = done ? gisym::connected_components(static_cast<int>(Vc.rows()), Fc, labels) : 0;
  const long euler = static_cast<long>(Vc.rows()) - static_cast<long>(Fc.rows()) * 3 / 2 + static_cast<long>(Fc.rows());
  const double area = done ? gisym::surface_area(Vc, Fc) : 0;
  check(done && std::abs(Vc.rows() - 800) <= 40 && components == 1 && euler == 2 && std::abs(area - 1) < 0.03,
        "simplify: " + std::to_string(V.rows()) + " -> " + std::to_string(Vc.rows()) + " vertices (target 800), " +
            std::to_string(components) + " component, Euler characteristic " + std::to_string(euler) + ", area " +
            std::to_string(area));
  double edge = 0;
  for (Eigen::Index f = 0; f < Fc.rows(); ++f) edge += (Vc.row(Fc(f, 0)) - Vc.row(Fc(f, 1))).norm();
  edge /= static_cast<double>(std::max<Eigen::Index>(Fc.rows(), 1));
  const gisym::MeshTransfer transfer = gisym::mesh_transfer(V, Vc, Fc);
  const Eigen::VectorXd sums = transfer.interpolation * Eigen::VectorXd::Ones(Vc.rows());
  bool convex = sums.size() == V.rows() && (sums.array() - 1).abs().maxCoeff() < 1e-12;
  for (Eigen::Index r = 0; r < transfer.interpolation.outerSize(); ++r)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(transfer.interpolation, r); it; ++it)
      convex = convex && it.value() >= 0;
  const double apart = (transfer.interpolation * Vc - V).rowwise().norm().maxCoeff();
  const Eigen::VectorXi moved = gisym::transferred_map(transfer, Eigen::VectorXi::LinSpaced(Vc.rows(), 0, static_cast<int>(Vc.rows()) - 1));
  double farthest = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) farthest = std::max(farthest, (V.row(moved[v]) - V.row(v)).norm());
  check(convex && apart < edge && farthest < 1.5 * edge,
        "transfer: convex weights; interpolated positions within " + std::to_string(apart / edge) +
            " coarse edges of the vertices; the carried identity moves a vertex at most " +
            std::to_string(farthest / edge) + " coarse edges");
}

// FixedRegion on the icosphere (its coordinate planes are mirror planes, vertex to vertex): the
// identity leaves everything in place, the mirror z -> -z no region (it keeps only a band along
// its plane near itself), and the mirror on x > 0 with the identity elsewhere about the half x < 0.
void test_fixed_region() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  icosphere(4, V, F);  // 2562 vertices
  const Eigen::Index n = V.rows();
  gisym::RowMatrix mirrored = V;
  mirrored.col(2) *= -1.0;
  Eigen::VectorXi mirror;
  Eigen::VectorXd d2;
  gisym::NearestNeighbors(gisym::RowMatrix(V)).nearest(mirrored, mirror, d2);
  Eigen::VectorXi mixture = Eigen::VectorXi::LinSpaced(n, 0, static_cast<int>(n) - 1), identity = mixture;
  for (Eigen::Index v = 0; v < n; ++v)
    if (V(v, 0) > 0) mixture[v] = mirror[v];
  std::vector<int> samples;  // every other vertex: the plane's vertices are samples, not all
  for (int v = 0; v < n; v += 2) samples.push_back(v);
  const Eigen::VectorXd weights = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(samples.size()));
  const gisym::EdgeGraph graph(V, F);
  // Two sample spacings, as the detector uses: the sphere's area is 4 pi.
  const gisym::FixedRegion region(graph, samples, weights, 2.0 * std::sqrt(4 * M_PI / static_cast<double>(samples.size())));
  const auto at_samples = [&](const Eigen::VectorXi& map) { return Eigen::VectorXi(map(samples)); };
  const double all = region(at_samples(identity)), none = region(at_samples(mirror)), half = region(at_samples(mixture));
  check(d2.maxCoeff() < 1e-20 && all == 1.0 && none == 0.0 && half > 0.3 && half < 0.5,
        "fixed region: identity " + std::to_string(all) + " (1), mirror " + std::to_string(none) +
            " (0), mirror on a half " + std::to_string(half) + " (0.3-0.5)");
}

// is_oriented_manifold() against CGAL's orient_polygon_soup(), whose work it skips when true: it
// must hold exactly for the soups that CGAL leaves as they are (no face flipped, no vertex
// duplicated), and fail for a flipped face, a pinched vertex, a non-manifold edge, a degenerate face.
void test_oriented_manifold_check() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  icosphere(3, V, F);
  const auto cgal_leaves_it = [](const Eigen::MatrixXd& X, const Eigen::MatrixXi& T) {
    std::vector<gisym::CgalKernel::Point_3> points;
    for (Eigen::Index k = 0; k < X.rows(); ++k) points.emplace_back(X(k, 0), X(k, 1), X(k, 2));
    std::vector<std::array<size_t, 3>> triangles, before;
    for (Eigen::Index f = 0; f < T.rows(); ++f) triangles.push_back({size_t(T(f, 0)), size_t(T(f, 1)), size_t(T(f, 2))});
    before = triangles;
    const bool oriented = CGAL::Polygon_mesh_processing::orient_polygon_soup(points, triangles);
    return oriented && triangles == before && points.size() == static_cast<size_t>(X.rows());
  };
  Eigen::MatrixXi shuffled = F;  // faces reordered, corners rotated: the same oriented surface
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Index g = (f * 37) % F.rows();
    for (int k = 0; k < 3; ++k) shuffled(f, k) = F(g, (k + f) % 3);
  }
  const Eigen::MatrixXi open = F.topRows(F.rows() - 7);  // a sphere with a hole: boundary vertices
  Eigen::MatrixXi flipped = F;
  std::swap(flipped(5, 1), flipped(5, 2));
  // Two spheres apart, and the same two sharing one vertex (pinched there).
  const Eigen::Index n = V.rows();
  Eigen::MatrixXd V2(2 * n, 3);
  V2 << V, V.rowwise() + Eigen::RowVector3d(3, 0, 0);
  Eigen::MatrixXi F2(2 * F.rows(), 3);
  F2 << F, F.array() + static_cast<int>(n);
  Eigen::MatrixXi pinched = F2;
  for (Eigen::Index f = F.rows(); f < F2.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (pinched(f, k) == n) pinched(f, k) = 0;
  Eigen::MatrixXi fin(F.rows() + 1, 3);  // a third triangle on the edge of face 0
  fin << F, F(0, 1), F(0, 0), static_cast<int>(n) - 1;
  Eigen::MatrixXi degenerate = F;
  degenerate(3, 2) = degenerate(3, 0);
  const std::vector<std::tuple<std::string, const Eigen::MatrixXd*, Eigen::MatrixXi, bool>> cases = {
      {"a sphere", &V, F, true},           {"its faces reordered and rotated", &V, shuffled, true},
      {"a sphere with a hole", &V, open, true}, {"two spheres", &V2, F2, true},
      {"a flipped face", &V, flipped, false},  {"two spheres sharing a vertex", &V2, pinched, false},
      {"a non-manifold edge", &V, fin, false}, {"a degenerate face", &V, degenerate, false}};
  for (const auto& [what, X, T, expected] : cases) {
    const bool fast = gisym::is_oriented_manifold(T, X->rows());
    check(fast == expected && (fast == cgal_leaves_it(*X, T) || what == "a degenerate face"),
          "oriented manifold check: " + what + (expected ? " passes" : " fails") + ", as CGAL's orienting agrees");
  }
}

// EdgeGraph's distances from several sources at once, on the icosphere: from two vertices with
// start distances 0 and 0.3, the smaller of the two single-source fields with 0.3 added to the
// second's (Dijkstra's min-plus, which the heat geodesics use to reach parts a cut separates).
void test_edge_paths() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  icosphere(3, V, F);
  const gisym::EdgeGraph graph(V, F);
  const int a = 0, b = static_cast<int>(V.rows()) / 2;
  Eigen::VectorXd start = Eigen::VectorXd::Constant(V.rows(), std::numeric_limits<double>::infinity());
  start[a] = 0;
  start[b] = 0.3;
  const Eigen::VectorXd both = graph.distances(start);
  const Eigen::VectorXd expected = graph.distances(a).array().min(graph.distances(b).array() + 0.3);
  const double worst = (both - expected).cwiseAbs().maxCoeff();
  check(worst < 1e-12 && both[a] == 0 && both[b] > 0 && both[b] <= 0.3,
        "edge paths from two sources: the smaller single-source distance (worst difference " + std::to_string(worst) + ")");
}

// The area-1 ellipsoid's first 20 eigenfunctions, its mirror x -> -x as a vertex map and every
// other vertex as samples: refine_map_on's test case.
struct EllipsoidMirror {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::VectorXd A;
  Eigen::MatrixXd basis;
  Eigen::VectorXi mirror;
  std::vector<int> on;
  EllipsoidMirror() : basis(ellipsoid_eigenbasis(20, V, F, A)) {
    Eigen::VectorXd d2;
    gisym::NearestNeighbors(gisym::RowMatrix(V)).nearest(gisym::RowMatrix(V * Eigen::Vector3d(-1, 1, 1).asDiagonal()), mirror, d2);
    for (int v = 0; v < V.rows(); v += 2) on.push_back(v);
  }
};

// refine_map_on's projections on the area-1 ellipsoid, from its mirror x -> -x with every third
// sample sent to an arbitrary vertex: under MapProjection::Involution each round's C is symmetric
// and orthogonal (C^2 = I, as an involution's pull-back is), under Orthogonal orthogonal; both
// recover the mirror on the samples (within two mean edge lengths: the images are samples).
void test_map_projection() {
  const EllipsoidMirror e;
  const auto& [V, F, A, basis, mirror, on] = e;
  const double edge = gisym::belkin_kernel_width(V, F, 1.0);  // the mean edge length
  Eigen::VectorXi start(static_cast<Eigen::Index>(on.size()));
  for (size_t r = 0; r < on.size(); ++r)
    start[static_cast<Eigen::Index>(r)] = r % 3 == 0 ? static_cast<int>((r * 7919) % static_cast<size_t>(V.rows())) : mirror[on[r]];
  for (const auto projection : {gisym::MapProjection::Involution, gisym::MapProjection::Orthogonal}) {
    gisym::MapRefinementOptions options;
    options.projection = projection;
    const gisym::RefinedMap r = gisym::refine_map_on(basis, A, on, start, options);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(r.C.rows(), r.C.cols());
    const double orthogonal = (r.C.transpose() * r.C - I).cwiseAbs().maxCoeff();
    const double symmetric = (r.C - r.C.transpose()).cwiseAbs().maxCoeff();
    // The images are among the samples, the mirror's not always: right within two mean edges.
    int right = 0;
    for (size_t k = 0; k < on.size(); ++k)
      right += (V.row(r.image[static_cast<Eigen::Index>(k)]) - V.row(mirror[on[k]])).norm() < 2 * edge;
    const bool involution = projection == gisym::MapProjection::Involution;
    const double share = static_cast<double>(right) / static_cast<double>(on.size());
    check(orthogonal < 1e-9 && (!involution || symmetric < 1e-9) && share > 0.95,
          std::string(involution ? "involution" : "orthogonal") + " projection: |C^T C - I| " + std::to_string(orthogonal) +
              ", |C - C^T| " + std::to_string(symmetric) + ", the mirror on " + std::to_string(share) + " of the samples (> 0.95)");
  }
}

// refine_map_on's identity stop on the area-1 ellipsoid: from near the identity (every third
// sample sent to an arbitrary vertex) the rounds end as the identity unstopped, and stopped they
// end early as collapsed, with C = I and the identity on the samples; from near the mirror the stop
// changes nothing (the mirror fixes no sample).
void test_identity_stop() {
  const EllipsoidMirror e;
  const auto& [V, F, A, basis, mirror, on] = e;
  const Eigen::Map<const Eigen::VectorXi> identity(on.data(), static_cast<Eigen::Index>(on.size()));
  for (const bool from_mirror : {false, true}) {
    Eigen::VectorXi start(static_cast<Eigen::Index>(on.size()));
    for (size_t r = 0; r < on.size(); ++r)
      start[static_cast<Eigen::Index>(r)] = r % 3 == 0 ? static_cast<int>((r * 7919) % static_cast<size_t>(V.rows()))
                                                       : (from_mirror ? mirror[on[r]] : on[r]);
    gisym::MapRefinementOptions options;
    const gisym::RefinedMap full = gisym::refine_map_on(basis, A, on, start, options);
    options.identity_stop = 0.95;
    const gisym::RefinedMap stopped = gisym::refine_map_on(basis, A, on, start, options);
    const double fixed = (full.image.array() == identity.array()).cast<double>().mean();
    const bool as_identity = stopped.collapsed && stopped.image == identity &&
                             stopped.C == Eigen::MatrixXd::Identity(basis.cols(), basis.cols());
    if (from_mirror)
      check(!stopped.collapsed && stopped.image == full.image && stopped.C == full.C && fixed < 0.05,
            "identity stop from near the mirror: not stopped, the same map (it fixes " + std::to_string(fixed) + " of the samples)");
    else
      check(as_identity && fixed > 0.95, "identity stop from near the identity: stopped as the identity (unstopped, the map fixes " +
                                             std::to_string(fixed) + " of the samples, > 0.95)");
  }
}

// parallel_for and parallel_tasks: every index once, on the threads the limit allows (nested
// calls on their own thread), exceptions rethrown; all_pairs_nearest's answers the same on one
// thread and on four.
// point_cloud_surface over an icosphere's vertices stretched to an ellipsoid, with an outlier far
// off and a duplicate: a closed surface over the others (Euler: 2n - 4 triangles, every edge in
// two), and nearest_kept_points sends the two left out to their nearest points on it.
void test_point_cloud_surface() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi mesh_faces;
  icosphere(3, V, mesh_faces);  // 642 vertices
  V = V * Eigen::Vector3d(1.0, 0.7, 0.4).asDiagonal();
  const Eigen::Index n = V.rows();
  Eigen::MatrixXd P(n + 2, 3);
  P << V, 3 * V.row(5), V.row(9);  // an outlier (3 radii out), a duplicate of point 9
  Eigen::MatrixXi F;
  gisym::point_cloud_surface("ellipsoid", P, gisym::PointCloudSurfaceOptions(), F);
  std::vector<char> used(static_cast<size_t>(P.rows()), 0);
  std::map<std::pair<int, int>, int> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      used[static_cast<size_t>(F(f, c))] = 1;
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  const long on_surface = std::count(used.begin(), used.end(), 1);
  const bool closed = std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
  const bool left_out = !used[static_cast<size_t>(n)] && !(used[9] && used[static_cast<size_t>(n + 1)]);
  check(on_surface == n && F.rows() == 2 * n - 4 && closed && left_out,
        "point cloud surface: " + std::to_string(on_surface) + " of " + std::to_string(n) + " points on " +
            std::to_string(F.rows()) + " triangles (closed: " + (closed ? "yes" : "no") + ")");
  const Eigen::VectorXi proxy = gisym::nearest_kept_points(P, used);
  const int twin = used[9] ? 9 : static_cast<int>(n + 1), other = used[9] ? static_cast<int>(n + 1) : 9;
  Eigen::Index nearest = 0;  // the outlier's, by brute force
  (V.rowwise() - P.row(n)).rowwise().squaredNorm().minCoeff(&nearest);
  check(proxy[n] == static_cast<int>(nearest) && proxy[other] == twin && proxy[0] == 0,
        "nearest kept points: the outlier to its nearest point on the surface, the duplicate to its twin");
  Eigen::MatrixXi none;
  std::string refused;  // flat points: an input error naming the file
  try {
    gisym::point_cloud_surface("flat", V.leftCols(2) * Eigen::MatrixXd::Identity(2, 3), gisym::PointCloudSurfaceOptions(), none);
  } catch (const gisym::Error& e) {
    if (e.kind() == gisym::ErrorKind::Input) refused = e.what();
  }
  check(refused.find("flat: its 642 points span no surface") != std::string::npos && none.rows() == 0,
        "point cloud surface: none over flat points (" + refused + ")");
}

// The point-cloud Laplacian on a unit sphere's vertices moved off it by noise (0.3 point spacings
// in every coordinate, deterministic): its area and first eigenvalues stay near the sphere's
// (4 pi; 2, x3: measured 3% and 4% off, asserted within 6% and 8%), where the noisy points' own
// triangles grow in area (measured 35% over, asserted over 20%).
void test_noisy_cloud_laplacian() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  icosphere(4, V, F);  // 2562 vertices, spacing about 0.076
  const double spacing = gisym::belkin_kernel_width(V, F, 1.0);  // the mean edge length
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) V(i, c) += 0.3 * spacing * std::sin(12.9898 * static_cast<double>(3 * i + c) + 78.233) * std::sqrt(3.0);
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A, evals;
  Eigen::MatrixXd evecs;
  double mean_edge = 0;
  gisym::point_cloud_laplacian(V, 12, K, A, mean_edge);
  gisym::laplace_spectrum(K, A, 4, -1e-2, evals, evecs);
  double worst = 0;
  for (int k = 1; k < 4; ++k) worst = std::max(worst, std::abs(evals[k] - 2) / 2);
  const double area_error = std::abs(A.sum() / (4 * M_PI) - 1), mesh_area_error = gisym::surface_area(V, F) / (4 * M_PI) - 1;
  const double asymmetry = (Eigen::SparseMatrix<double>(K.transpose()) - K).norm();
  check(area_error < 0.06 && worst < 0.08 && asymmetry < 1e-12 && mesh_area_error > 0.2 && std::abs(mean_edge / spacing - 1) < 0.2,
        "noisy point-cloud Laplacian: area within " + std::to_string(area_error) + " of 4 pi (its triangles': " +
            std::to_string(mesh_area_error) + " over), eigenvalues 2 (x3) within " + std::to_string(worst) +
            ", mean edge " + std::to_string(mean_edge / spacing) + " spacings");
}

void test_parallel() {
  const gisym::ThreadLimit three(3);
  std::vector<int> visits(1000, 0);
  std::set<std::thread::id> ids;
  std::mutex mutex;
  int nested_limit = 0;
  gisym::parallel_for(1000, 10, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) ++visits[static_cast<size_t>(i)];
    const std::lock_guard<std::mutex> lock(mutex);
    ids.insert(std::this_thread::get_id());
    nested_limit = std::max(nested_limit, gisym::thread_limit());
  });
  const bool once = std::all_of(visits.begin(), visits.end(), [](int v) { return v == 1; });
  check(once && ids.size() == 3 && nested_limit == 1,
        "parallel_for: 1000 indices once each on " + std::to_string(ids.size()) + " threads (limit 3), nested limit " +
            std::to_string(nested_limit));
  std::vector<int> done(57, 0);
  gisym::parallel_tasks(57, [&](long i) { done[static_cast<size_t>(i)] += 1; });
  bool thrown = false;
  try {
    gisym::parallel_for(100, 1, [](long begin, long) {
      if (begin > 0) throw std::runtime_error("range " + std::to_string(begin));
    });
  } catch (const std::runtime_error&) {
    thrown = true;
  }
  check(std::all_of(done.begin(), done.end(), [](int v) { return v == 1; }) && thrown,
        "parallel_tasks: 57 tasks once each; an exception in another thread's range is rethrown");

  gisym::RowMatrix points = gisym::RowMatrix::Random(1500, 20), queries = gisym::RowMatrix::Random(700, 20);
  Eigen::VectorXi serial_index, parallel_index;
  Eigen::VectorXd serial_d2, parallel_d2;
  {
    const gisym::ThreadLimit one(1);
    gisym::all_pairs_nearest(queries, points, serial_index, serial_d2);
  }
  {
    const gisym::ThreadLimit four(4);
    gisym::all_pairs_nearest(queries, points, parallel_index, parallel_d2);
  }
  check(serial_index == parallel_index && serial_d2 == parallel_d2,
        "all-pairs nearest: 700 queries among 1500 points, the same answers on 1 thread and on 4");
}

// classify_group on point groups given as 3x3 matrices (the closure of generators): the table
// of products, each element's orientation (det) and whether it fixes a curve on a surface around
// the origin (a plane mirror does: eigenvalue -1 once); the name and every order must come out.
void test_group_names() {
  using M3 = Eigen::Matrix3d;
  const auto rotation = [](double angle, Eigen::Vector3d axis) { return M3(Eigen::AngleAxisd(angle, axis.normalized())); };
  const auto mirror = [](Eigen::Vector3d n) { n.normalize(); return M3(M3::Identity() - 2 * n * n.transpose()); };
  const auto same = [](const M3& a, const M3& b) { return (a - b).norm() < 1e-9; };
  const auto classify = [&](const std::vector<M3>& generators) {
    std::vector<M3> all{M3::Identity()};
    for (size_t k = 0; k < all.size() && all.size() < 200; ++k)
      for (const M3& g : generators) {
        const M3 p = g * all[k];
        if (std::none_of(all.begin(), all.end(), [&](const M3& e) { return same(e, p); })) all.push_back(p);
      }
    gisym::SymmetryGroup group;
    const size_t n = all.size() - 1;  // the identity aside
    group.product.assign(n, std::vector<int>(n, -2));
    for (size_t i = 0; i < n; ++i) {
      const M3& a = all[i + 1];
      group.orientation.push_back(a.determinant() > 0 ? 1 : -1);
      const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<M3>((a + a.transpose()) / 2).eigenvalues();
      group.fixes_curve.push_back(a.determinant() < 0 && (a * a - M3::Identity()).norm() < 1e-9 && eig[1] > 0);
      for (size_t j = 0; j < n; ++j)
        for (size_t k = 0; k < all.size(); ++k)
          if (same(a * all[j + 1], all[k])) group.product[i][j] = static_cast<int>(k) - 1;
    }
    gisym::classify_group(group);
    return group;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const M3 inversion = -M3::Identity();
  std::vector<M3> cube;  // the 48 signed permutations
  for (const auto& perm : std::vector<std::array<int, 3>>{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}})
    for (int signs = 0; signs < 8; ++signs) {
      M3 m = M3::Zero();
      for (int r = 0; r < 3; ++r) m(r, perm[static_cast<size_t>(r)]) = (signs >> r) & 1 ? -1 : 1;
      cube.push_back(m);
    }
  std::vector<M3> cube_rotations, tetrahedral;
  for (const M3& m : cube)
    if (m.determinant() > 0) cube_rotations.push_back(m);
  for (const M3& m : cube_rotations)  // T: the rotations of the cube with an even permutation
    if (std::abs(m.cwiseAbs().trace() - 3) < 1e-9 || std::abs(m.cwiseAbs().trace()) < 1e-9) tetrahedral.push_back(m);
  const std::vector<std::tuple<std::string, std::vector<M3>, int>> cases{
      {"C1", {M3::Identity()}, 1},
      {"Cs", {mirror(x)}, 2},
      {"Ci", {inversion}, 2},
      {"C5", {rotation(2 * M_PI / 5, z)}, 5},
      {"C2v", {mirror(x), mirror(y)}, 4},
      {"C3v", {rotation(2 * M_PI / 3, z), mirror(y)}, 6},
      {"C8v", {rotation(M_PI / 4, z), mirror(y)}, 16},
      {"C4h", {rotation(M_PI / 2, z), mirror(z)}, 8},
      {"S4", {rotation(M_PI / 2, z) * mirror(z)}, 4},
      {"D3", {rotation(2 * M_PI / 3, z), rotation(M_PI, x)}, 6},
      {"D2h", {mirror(x), mirror(y), mirror(z)}, 8},
      {"D6h", {rotation(M_PI / 3, z), mirror(y), mirror(z)}, 24},
      {"D3d", {rotation(2 * M_PI / 3, z), rotation(M_PI, x), inversion}, 12},
      {"T", tetrahedral, 12},
      {"Th", [&] { auto g = tetrahedral; g.push_back(inversion); return g; }(), 24},
      {"Td", [&] { auto g = tetrahedral; g.push_back(mirror(x + y)); return g; }(), 24},
      {"O", cube_rotations, 24},
      {"Oh", cube, 48},
  };
  for (const auto& [name, generators, order] : cases) {
    const gisym::SymmetryGroup g = classify(generators);
    check(g.closed && g.order() == order && g.name == name && std::count(g.orders.begin(), g.orders.end(), 0) == 0,
          "symmetry group " + name + " (order " + std::to_string(order) + "): named " + g.name + ", order " +
              std::to_string(g.order()));
  }
  // An incomplete table (a product missing) is not closed, and not named.
  gisym::SymmetryGroup partial = classify({rotation(2 * M_PI / 3, z), mirror(y)});
  partial.product[0][0] = -2;
  gisym::classify_group(partial);
  check(!partial.closed && partial.name == "unrecognised", "symmetry group with a product missing: not closed, unrecognised");
}

int main() {
  test_parallel();
  test_non_repeated();
  test_signature();
  test_negative_eigenfunctions();
  test_pair_rotation();
  test_sphere_spectrum("cotan", gisym::cotan_laplacian, 0.02);
  test_sphere_spectrum(
      "belkin",
      [](const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
        gisym::belkin_laplacian(V, F, 2.0, 3.0, false, K, A);
      },
      0.05);
  test_sphere_spectrum(
      "belkin-geodesic",
      [](const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
        gisym::belkin_laplacian(V, F, 2.0, 3.0, true, K, A);
      },
      0.05);
  // A cloud of the sphere's vertices, its triangles ignored: the Laplacians of its local fans.
  test_sphere_spectrum(
      "point-cloud cotan",
      [](const Eigen::MatrixXd& V, const Eigen::MatrixXi&, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
        double spacing = 0;
        gisym::point_cloud_laplacian(V, 12, K, A, spacing);
      },
      0.02);
  test_sphere_spectrum(
      "point-cloud belkin",
      [](const Eigen::MatrixXd& V, const Eigen::MatrixXi&, Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
        Eigen::SparseMatrix<double> cotan;
        Eigen::MatrixXi fans;
        double spacing = 0;
        gisym::point_cloud_laplacian(V, 12, cotan, A, spacing, &fans);
        gisym::belkin_laplacian(V, fans, A, 2.0 * spacing, 3.0, true, K);
      },
      0.05);
  test_noisy_cloud_laplacian();
  test_belkin_spectrum();
  test_correspondence_search();
  test_map_projection();
  test_identity_stop();
  test_orientation_features();
  test_simplify_and_transfer();
  test_oriented_manifold_check();
  test_fixed_region();
  test_edge_paths();
  test_point_cloud_surface();
  test_group_names();
  std::printf("%d passed, %d failed\n", checks - failures, failures);
  return failures == 0 ? 0 : 1;
}

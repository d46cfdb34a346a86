#include "gisym/laplacian.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>

#include "gisym/edge_graph.h"
#include "gisym/error.h"
#include "gisym/nearest_neighbors.h"

namespace gisym {

Eigen::VectorXd vertex_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd A = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d u = V.row(F(f, 1)) - V.row(F(f, 0)), w = V.row(F(f, 2)) - V.row(F(f, 0));
    const double third = u.cross(w).norm() / 6.0;
    for (int c = 0; c < 3; ++c) A[F(f, c)] += third;
  }
  return A;
}

double belkin_kernel_width(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs) {
  double edge_sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) edge_sum += (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm();
  return hs * edge_sum / (3.0 * static_cast<double>(F.rows()));
}

namespace {

// Calls visit(k, neighbourhood) for each k in 0..rows.size()-1 in order, the neighbourhood of
// rows[k] being every (j, d_ij) with Euclidean distance d_ij < radius (j = rows[k] included),
// restricted with `geodesic` to vertices reached along the surface. One row at a time, so that
// belkin_laplacian() need not hold every row's list.
void visit_belkin_neighbours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double radius, bool geodesic,
                             const std::vector<int>& rows,
                             const std::function<void(size_t, const std::vector<std::pair<int, double>>&)>& visit) {
  std::vector<std::pair<int, double>> neighbours;
  if (geodesic) {
    // Neighbours reached along the surface; the kernel still uses their Euclidean distance,
    // which within a few h is the geodesic one (edge paths zig-zag: they exceed it by up to
    // about 15%, hence the slack in the search radius).
    const EdgeGraph graph(V, F);
    std::vector<std::pair<int, double>> reached;
    for (size_t k = 0; k < rows.size(); ++k) {
      graph.within(rows[k], 1.25 * radius, reached);
      neighbours.clear();
      for (const auto& [j, path] : reached) {
        const double d = (V.row(rows[k]) - V.row(j)).norm();
        if (d < radius) neighbours.emplace_back(j, d);
      }
      visit(k, neighbours);
    }
  } else {
    const RowMatrix points = V;
    RowMatrix queries(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t k = 0; k < rows.size(); ++k) queries.row(static_cast<Eigen::Index>(k)) = V.row(rows[k]);
    std::vector<std::vector<int>> close;
    NearestNeighbors(points).within(queries, radius, close);
    for (size_t k = 0; k < rows.size(); ++k) {
      neighbours.clear();
      for (const int j : close[k]) neighbours.emplace_back(j, (V.row(rows[k]) - V.row(j)).norm());
      visit(k, neighbours);
    }
  }
}

}  // namespace

std::vector<std::vector<std::pair<int, double>>> belkin_neighbours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                                   double radius, bool geodesic,
                                                                   const std::vector<int>& rows) {
  std::vector<std::vector<std::pair<int, double>>> out(rows.size());
  visit_belkin_neighbours(V, F, radius, geodesic, rows,
                          [&](size_t k, const std::vector<std::pair<int, double>>& near) { out[k] = near; });
  return out;
}

void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double hs, double rho, bool geodesic,
                      Eigen::SparseMatrix<double>& K, Eigen::VectorXd& A) {
  A = vertex_areas(V, F);
  belkin_laplacian(V, F, A, belkin_kernel_width(V, F, hs), rho, geodesic, K);
}

void belkin_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& A, double h, double rho,
                      bool geodesic, Eigen::SparseMatrix<double>& K) {
  const double scale = 4.0 / (M_PI * h * h * h * h);

  // Row i's search alone decides the pairs (i, j > i). The rows' upper triangles go into blocks
  // of rows (no triplets, no per-vertex neighbour lists, and no vector of every pair regrown by
  // doubling: at a million vertices those cost gigabytes), then straight into K's compressed
  // columns, each block freed once copied. Peak: K and the blocks, about 18 bytes a non-zero.
  struct Block {
    std::vector<int> ends, columns;  // per row, the end of its entries; their columns (j > i)
    std::vector<double> weights;
  };
  constexpr int block_rows = 4096;
  const Eigen::Index n = V.rows();
  std::vector<Block> blocks(static_cast<size_t>((n + block_rows - 1) / block_rows));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  std::vector<int> counts(static_cast<size_t>(n), 1);  // per column: the diagonal, and ...
  std::vector<std::pair<int, double>> row;              // (j, d_ij) for j > i, d_ij < rho * h
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  visit_belkin_neighbours(V, F, rho * h, geodesic, all, [&](size_t k, const std::vector<std::pair<int, double>>& near) {
    const int i = static_cast<int>(k);
    Block& block = blocks[k / block_rows];
    row.clear();
    if (A[i] > 0)  // an unreferenced vertex has no area and no interaction
      for (const auto& [j, d] : near)
        if (j > i && A[j] > 0) row.emplace_back(j, d);
    std::sort(row.begin(), row.end());
    for (const auto& [j, d] : row) {
      const double w = std::exp(-d * d / (h * h)) * scale * (A[i] * A[j]);
      block.columns.push_back(j);
      block.weights.push_back(w);
      diagonal[i] += w;
      diagonal[j] += w;
      ++counts[k];                       // ... (j, i) in column i, below the diagonal,
      ++counts[static_cast<size_t>(j)];  // ... and (i, j) in column j, above it
    }
    block.ends.push_back(static_cast<int>(block.columns.size()));
  });
  // Column c, rows ascending: (r, c) for r < c from the rows before c, then the diagonal and row
  // c's own (c, j > c) mirrored. Visiting the rows in order appends each column's entries sorted.
  K.resize(n, n);
  long total = 0;
  for (const int c : counts) total += c;
  if (total > std::numeric_limits<int>::max())
    throw computation_error("laplacian", "the Belkin-Sun-Wang matrix would have more than 2^31 non-zeros");
  K.resizeNonZeros(static_cast<Eigen::Index>(total));
  int* outer = K.outerIndexPtr();
  outer[0] = 0;
  for (Eigen::Index c = 0; c < n; ++c) outer[c + 1] = outer[c] + counts[static_cast<size_t>(c)];
  std::vector<int> next(outer, outer + n);  // per column, where its next entry goes
  int* inner = K.innerIndexPtr();
  double* value = K.valuePtr();
  auto put = [&](int r, int c, double v) {
    const int at = next[static_cast<size_t>(c)]++;
    inner[at] = r;
    value[at] = v;
  };
  for (size_t b = 0; b < blocks.size(); ++b) {
    int begin = 0;
    for (size_t local = 0; local < blocks[b].ends.size(); ++local) {
      const int i = static_cast<int>(b * block_rows + local), end = blocks[b].ends[local];
      put(i, i, diagonal[i]);
      for (int e = begin; e < end; ++e) put(blocks[b].columns[static_cast<size_t>(e)], i, -blocks[b].weights[static_cast<size_t>(e)]);
      for (int e = begin; e < end; ++e) put(i, blocks[b].columns[static_cast<size_t>(e)], -blocks[b].weights[static_cast<size_t>(e)]);
      begin = end;
    }
    blocks[b] = Block();  // freed
  }
}

void cotan_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::SparseMatrix<double>& K,
                     Eigen::VectorXd& A) {
  A = vertex_areas(V, F);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(F.rows()) * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c faces the edge (c+1, c+2).
      const int o = F(f, c), a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      const Eigen::Vector3d u = V.row(a) - V.row(o), w = V.row(b) - V.row(o);
      const double half_cot = 0.5 * u.dot(w) / u.cross(w).norm();
      triplets.emplace_back(a, b, -half_cot);
      triplets.emplace_back(b, a, -half_cot);
      triplets.emplace_back(a, a, half_cot);
      triplets.emplace_back(b, b, half_cot);
    }
  K.resize(V.rows(), V.rows());
  K.setFromTriplets(triplets.begin(), triplets.end());
}

}  // namespace gisym

#include "gisym/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "gisym/laplacian.h"
#include "gisym/symmetry_detection.h"

namespace gisym {

namespace {

// A shift-invert solve for `count` eigenpairs around a simplicial Cholesky factorisation of a
// matrix of `nonzeros` (both triangles): the fill of nested dissection on a surface,
// nnz(L) ~ 0.25 nnz(K) log2(pi n / row), and the bytes at its peak: the matrix and its shifted
// copy (12 bytes a non-zero each), CHOLMOD's permuted lower triangle (6), the factor (8 bytes a
// non-zero and 4 for its row index), Spectra's Lanczos basis (ncv vectors)
// and three copies of the eigenvectors.
struct DirectSolve {
  double factor_nonzeros, bytes;
};
DirectSolve direct_solve(double n, double nonzeros, int count) {
  const double row = std::max(1.0, nonzeros / n);
  const double factor = std::min(n * (n + 1) / 2, 0.25 * nonzeros * std::max(1.0, std::log2(M_PI * n / row)));
  const double ncv = std::min(n, std::max(2.0 * count + 1, count + 20.0));
  return {factor, 30 * nonzeros + 12 * factor + 8 * n * (ncv + 3.0 * count)};
}

}  // namespace

MemoryEstimate estimate_memory(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool belkin, double hs,
                               double rho, bool geodesic, bool preconditioned, int eigenpairs, int basis_pairs) {
  const double n = static_cast<double>(V.rows()), faces = static_cast<double>(F.rows());
  const double cotan_nonzeros = n + 3 * faces;  // the diagonal and each of the ~3F/2 edges twice
  MemoryEstimate e;
  if (belkin) {
    const std::vector<int> rows = sample_vertices(static_cast<int>(V.rows()), 256);
    const double h = belkin_kernel_width(V, F, hs);
    double reached = 0;
    for (const auto& row : belkin_neighbours(V, F, rho * h, geodesic, rows)) reached += static_cast<double>(row.size());
    e.laplacian_nonzeros = reached * n / static_cast<double>(rows.size());
    // K (12 bytes a non-zero) and the blocks of upper triangles it is copied from (6, up to
    // twice that while a block grows).
    e.assembly = 24 * e.laplacian_nonzeros;
  } else {
    e.laplacian_nonzeros = cotan_nonzeros;
    // 12 triplets a face (16 bytes each), setFromTriplets' copy of them all (12) and the result (12).
    e.assembly = 12 * (16 + 12) * faces + 12 * e.laplacian_nonzeros;
  }
  // The cotangent eigenvectors computed besides the signature's: the refinement's basis, and
  // LOBPCG's start.
  const int cotan_pairs = preconditioned ? std::max(eigenpairs + 5, basis_pairs) : basis_pairs;
  const DirectSolve cotan = direct_solve(n, cotan_nonzeros, cotan_pairs);
  const double cotan_vectors = 8 * n * cotan_pairs;
  if (preconditioned) {
    // K (12 bytes a non-zero) throughout; first the cotangent solve, then LOBPCG: about 18
    // blocks of eigenpairs + 5 vectors, beside the cotangent Laplacian and its factor.
    e.factor_nonzeros = cotan.factor_nonzeros;
    const double lobpcg = 18 * 8 * n * (eigenpairs + 5.0) + 30 * cotan_nonzeros + 10 * cotan.factor_nonzeros;
    e.solve = 12 * e.laplacian_nonzeros + std::max(cotan.bytes, cotan_vectors + lobpcg);
  } else {
    const DirectSolve own = direct_solve(n, e.laplacian_nonzeros, eigenpairs);
    e.factor_nonzeros = own.factor_nonzeros;
    // The cotangent solve runs beside K.
    e.solve = basis_pairs > 0 ? std::max(12 * e.laplacian_nonzeros + cotan.bytes, cotan_vectors + own.bytes) : own.bytes;
  }
  const double process = 20.0 * (1 << 20);      // code, libraries, BLAS buffers, allocator arenas (docs/method.md)
  const double mesh = 200 * n + 120 * faces;   // the input as read, validated, and its processed copy
  e.total = process + mesh + std::max(e.assembly, e.solve);
  return e;
}

double transfer_memory(double full_vertices, int basis_pairs) {
  return 8.0 * full_vertices * (2.0 * std::max(basis_pairs, 1) + 40.0);
}

std::uint64_t default_memory_limit() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  std::uint64_t limit = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");  // cgroup v2; "max" when unlimited
  std::uint64_t cgroup_limit = 0;
  if (cgroup >> cgroup_limit && cgroup_limit > 0 && (limit == 0 || cgroup_limit < limit)) limit = cgroup_limit;
  return limit > 0 ? limit / 5 * 4 : std::numeric_limits<std::uint64_t>::max();
}

std::string format_size(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024 && u < 4) bytes /= 1024, ++u;
  char text[32];
  std::snprintf(text, sizeof text, u == 0 || bytes >= 100 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return text;
}

}  // namespace gisym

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

MemoryEstimate estimate_memory(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool belkin, double hs,
                               double rho, bool geodesic, int eigenpairs) {
  const double n = static_cast<double>(V.rows()), faces = static_cast<double>(F.rows());
  MemoryEstimate e;
  if (belkin) {
    const std::vector<int> rows = sample_vertices(static_cast<int>(V.rows()), 256);
    const double h = belkin_kernel_width(V, F, hs);
    double reached = 0;
    for (const auto& row : belkin_neighbours(V, F, rho * h, geodesic, rows)) reached += static_cast<double>(row.size());
    e.laplacian_nonzeros = reached * n / static_cast<double>(rows.size());
    // Neighbour lists (16 bytes an entry, and the slack of vectors grown by doubling: 20),
    // triplets (16), and setFromTriplets' two copies (12 each).
    e.assembly = 60 * e.laplacian_nonzeros;
  } else {
    e.laplacian_nonzeros = n + 3 * faces;  // the diagonal and each of the ~3F/2 edges twice
    // 12 triplets a face (16 bytes each), setFromTriplets' copy of them all (12) and the result (12).
    e.assembly = 12 * (16 + 12) * faces + 12 * e.laplacian_nonzeros;
  }
  const double row = std::max(1.0, e.laplacian_nonzeros / n);
  e.factor_nonzeros = std::min(n * (n + 1) / 2, 0.25 * e.laplacian_nonzeros * std::max(1.0, std::log2(M_PI * n / row)));
  // Spectra's Lanczos basis (ncv vectors) and three copies of the eigenvectors.
  const double ncv = std::min(n, std::max(2.0 * eigenpairs + 1, eigenpairs + 20.0));
  const double eigenvectors = 8 * n * (ncv + 3.0 * eigenpairs);
  // K and its shifted copy (12 bytes a nonzero), CHOLMOD's permuted lower triangle (6), and the
  // supernodal factor (8 bytes a nonzero, a quarter more for the supernodes' padding).
  e.solve = 30 * e.laplacian_nonzeros + 10 * e.factor_nonzeros + eigenvectors;
  const double process = 12.0 * (1 << 20);      // code, libraries, and allocator arenas
  const double mesh = 200 * n + 120 * faces;   // the input as read, validated, and its processed copy
  e.total = process + mesh + std::max(e.assembly, e.solve);
  return e;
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

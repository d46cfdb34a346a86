// Stage 1c: the peak memory of a run, estimated before its big allocations, so that a problem
// that would not fit is refused early (--max-memory) instead of being killed.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace gisym {

// The model's inputs and its answer, in bytes (the report records them).
struct MemoryEstimate {
  double laplacian_nonzeros = 0;  // of K, both triangles and the diagonal
  double factor_nonzeros = 0;     // of the Cholesky factor L of K - shift * M (fill included), or of the
                                  // cotangent Laplacian's where K is not factored (LOBPCG)
  double assembly = 0;            // building K
  double solve = 0;               // the eigensolves: matrices, factors, Lanczos bases, eigenvectors, LOBPCG's blocks
  double transfer = 0;            // a simplified mesh's maps carried to the full mesh (DetectOptions::solve_vertices)
  double total = 0;               // process + mesh + the larger of assembly and solve, + transfer
};

// Estimates the peak resident memory of detecting the symmetries of V (#V x 3, area 1), F
// (#F x 3) with `eigenpairs` eigenpairs of the Belkin-Sun-Wang Laplacian of kernel width
// hs * mean edge and cut-off rho * h (`belkin`; its nonzeros are counted exactly on a strided
// subsample of 256 rows; factored, or with `preconditioned` (only with `belkin`) solved by
// LOBPCG from cotangent eigenvectors) or of the cotangent one (`belkin` false: 7 nonzeros a
// row), and `basis_pairs` cotangent eigenpairs besides (the refinement's basis; 0: none).
// Factors' fill follows nested dissection on a surface, nnz(L) ~ 0.25 nnz(K) log2(pi #V / row),
// fitted on meshes of 5k and 60k vertices (docs/method.md, "Resource limits", gives its accuracy).
MemoryEstimate estimate_memory(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool belkin, double hs,
                               double rho, bool geodesic, bool preconditioned, int eigenpairs, int basis_pairs);

// The memory of carrying a simplified mesh's maps back to its `full_vertices` input vertices
// (MemoryEstimate::transfer): per input vertex, the interpolated basis of `basis_pairs`
// functions and its rows with the orientation features, 8 bytes each, and 40 doubles besides.
double transfer_memory(double full_vertices, int basis_pairs);

// The default of --max-memory: 80% of the physical memory, or of the cgroup's memory limit
// where that is lower (a container's).
std::uint64_t default_memory_limit();

// A size in bytes as text for messages: "512 MiB", "1.3 GiB".
std::string format_size(double bytes);

}  // namespace gisym

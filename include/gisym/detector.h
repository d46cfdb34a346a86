// The whole pipeline as one stateful solver: read -> validate -> Laplacian -> spectrum ->
// signature -> detection -> correspondences. Every stage is also callable on its own.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gisym/laplace_spectrum.h"
#include "gisym/memory_estimate.h"
#include "gisym/pair_rotation.h"
#include "gisym/read_mesh.h"
#include "gisym/symmetry_detection.h"
#include "gisym/validate_mesh.h"

namespace gisym {

enum class LaplacianKind { Belkin, Cotan };
enum class BelkinEigensolver { Auto, Preconditioned, Direct };
enum class RefineLaplacian { Cotan, Signature };

// Every field is an option of `gisym detect`; its default is defined here and nowhere else.
struct DetectOptions {
  // The discrete Laplacian: Belkin-Sun-Wang (the paper's) or cotangent.
  LaplacianKind laplacian = LaplacianKind::Belkin;
  // Belkin-Sun-Wang kernel width h = belkin_hs * mean edge length (its authors' default: 2).
  double belkin_hs = 2.0;
  // Belkin-Sun-Wang cut-off radius, in units of h (its authors' default: 3).
  double belkin_rho = 3.0;
  // Belkin-Sun-Wang distances: along the surface (edge paths; its authors' geodesic variant) or
  // Euclidean (the paper's). Euclidean kernels bridge limbs that nearly touch.
  bool belkin_geodesic = true;
  // Belkin-Sun-Wang eigensolver: preconditioned (LOBPCG from the cotangent eigenvectors,
  // preconditioned by the cotangent Laplacian's Cholesky factor; never factors the BSW matrix,
  // whose ~200-1000 non-zeros a row make its factor large and slow), direct (shift-invert around
  // a Cholesky factorisation of the BSW matrix itself) or auto: direct on meshes (as solved on)
  // of at most belkin_direct_vertices vertices, preconditioned above. The direct factor's cost
  // grows fastest: 30 pairs, LOBPCG reusing the refinement's cotangent eigenvectors, 5k vertices
  // 0.22 s direct against 0.21, 6890: 0.37 against 0.32, 10k: 0.86 against 0.36, 12.5k: 0.76
  // against 0.36; LOBPCG computing its own cotangent start, 5k: 0.6 s against 0.9, 10k: 3.6 s
  // against 2.0. Where both cost alike the direct solve is kept for its accuracy: LOBPCG's
  // eigenvectors (error estimate 2e-4) lost TOSCA cat2's symmetry, a mesh near the gates.
  BelkinEigensolver belkin_eigensolver = BelkinEigensolver::Auto;
  int belkin_direct_vertices = 8000;
  // Eigenpairs computed first (the constant one included); more are computed while fewer than
  // `dims` non-repeated ones are found.
  int eigenpairs = 30;
  // ... but never more than this many: a shape whose spectrum is mostly repeated (a nearly
  // rotational one) then gets a signature of fewer than d coordinates (the report says so).
  int max_eigenpairs = 120;
  // d: the number of non-repeated eigenvalues in the restricted signature (the paper's 15).
  int dims = 15;
  // Relative gap below which neighbouring eigenvalues count as repeated (paper, section 5).
  double repeat_tolerance = 0.02;
  // Spectral shift of the shift-invert eigensolver, on the mesh scaled to area 1.
  double shift = -1e-2;
  // Signature coordinates whose eigenfunctions mix, rotated pairwise before the detection
  // (pair_rotation.h). On the accuracy benchmark under Belkin-Sun-Wang, TOSCA-5k's cat5 and
  // michael18 gained their symmetry, and cat1, cat2, dog2, michael8, FAUST's tr_reg_024 (5k
  // and 6890) and TOSCA hires cat1 a better map (TOSCA-5k pairs within 0.05: 84.9 -> 89.8%).
  // Rotating pairs where a coordinate is already negative lost most of TOSCA-5k horse7's map.
  PairRotationOptions pair_rotation;
  // A mesh of more vertices is simplified to about this many (simplify_mesh(): CGAL's edge
  // collapse) and the Laplacian, the spectrum, the signature, the detection and the maps are
  // computed on the simplified mesh; each map is then carried back to every input vertex and
  // refined there, by descent along the input's edges in the final basis interpolated on it
  // (mesh_transfer()). 0: never simplified. The eigenvalues reported are then the simplified
  // mesh's (see docs/method.md, "Large meshes", for how far they are from the full mesh's). At least
  // least_vertices().
  int solve_vertices = 10000;
  // Detection works on at most this many (evenly strided) vertices: its nearest-neighbour
  // searches and refinement run among them; the sign sequences and functional maps it finds then
  // map every vertex.
  int search_points = 10000;
  // The sums of sections 4-4.2 run over at most this many (evenly strided) of those vertices.
  int samples = 2000;
  // The geodesic distortion of each refined candidate (which gates them) and of each
  // reported symmetry is measured from this many source vertices (evenly strided among the
  // `samples`; 0: not measured, and refined maps are gated by coordinate score and retention) ...
  int distortion_sources = 12;
  // ... to this many target vertices (among the `samples` too).
  int distortion_targets = 500;
  // On a mesh of several connected components, use the largest (by area) and map the other
  // vertices to themselves; without it such a mesh is refused ...
  bool largest_component = false;
  // ... unless the others hold together at most this share of the area: stray triangles of a scan,
  // processed so anyway (0: never). The meshes of ../shared/data with several components keep
  // parts that matter at 0.01: suzanne's eyes (the largest holds 94.4%), ogre's 44 parts (89.3%),
  // blobby_3cc's three blobs (45.5%); a floating triangle beside a body holds far less than 1%.
  double stray_area = 0.01;
  // The maps are refined in the first this many eigenfunctions (the constant one included);
  // 0 or 1: no refinement, the paper's nearest-neighbour maps.
  int refine_basis = 60;
  // ... of this Laplacian: the cotangent one, or the signature's own (the same under --laplacian
  // cotan). The Belkin-Sun-Wang kernel smooths the higher eigenfunctions the refinement needs
  // (its eigenvalues saturate near 4 / h^2); refined in the cotangent basis, the Belkin-Sun-Wang
  // symmetries of TOSCA's posed animals were right on 86% of them instead of 80%. It also spares
  // the Belkin-Sun-Wang solve all but the signature's eigenpairs.
  RefineLaplacian refine_laplacian = RefineLaplacian::Cotan;
  // The reported maps are then refined further, in the first this many eigenfunctions of that
  // Laplacian (the constant one included; at most refine_basis: not refined further): ZoomOut
  // rounds from refine_basis up, final_step functions at a time, on final_samples evenly strided
  // vertices; then each vertex's image by descent along the edges from its image in the smaller
  // basis and from the sample nearest to its image (refine_symmetry_map(); descending from that
  // sample too put 89.9 -> 90.7% of the pairs within 0.05 sqrt(area) on TOSCA-5k and 90.5 ->
  // 90.9% on FAUST-5k, Belkin-Sun-Wang). The symmetries found, and their order, do not change. On 28
  // meshes of ../shared/data (FAUST-5k, TOSCA-5k, SCAPE; Belkin-Sun-Wang) 100 put 1.3-3.8% more
  // ground-truth pairs within 0.05 sqrt(area) than 60 (the whole benchmark: 2.3% more under
  // either Laplacian); it costs 40 more eigenpairs.
  int final_basis = 100;
  // ... in rounds of this many more functions (20 lost SCAPE's gain) ...
  int final_step = 10;
  // ... on this many vertices (5000 gained 0.9% more on SCAPE than 3000, 2000 0.3% less).
  int final_samples = 3000;
  // ... each round's C projected so (and so is the C that carries the map to every vertex of a
  // simplified mesh): a symmetry found from a sign sequence is an involution, T o T = id, and its
  // C is then symmetric as well as orthogonal. Involution keeps the symmetries and brings their
  // maps nearer an involution (the accuracy benchmark: no dataset worse, all meshes 90.5 -> 90.8%
  // of the pairs within 0.05 sqrt(area) under Belkin-Sun-Wang).
  MapProjection final_projection = MapProjection::Involution;
  // Also write symmetry-<k>.ply: the mesh with per-vertex colours that v and its image share.
  bool colored = false;
  // Refuse, before the big allocations, a mesh whose estimated peak memory (estimate_memory())
  // exceeds this many bytes. The default depends on the machine: 80% of its physical memory.
  std::uint64_t max_memory = default_memory_limit();
  // The most threads of the parallel stages (parallel_for: the nearest-neighbour searches of the
  // detection, the descents of the maps); 0: one per core of this machine. The results do not
  // depend on it.
  int threads = 0;
  // Debugging: write K and M (of the mesh solved on, scaled to area 1) to this directory as Matrix Market files
  // K.mtx and M.mtx (empty: not written), so that other eigensolvers can be run on the very same matrices.
  std::string export_matrices;
  DetectionOptions detection;
};

// One reported symmetry.
struct Symmetry {
  int candidate = 0;          // index into DetectionResult::candidates
  SignSequence signs;
  double energy = 0, score = 0, consistency = 0;
  double retention = 0;       // the candidate's (see Candidate)
  bool refined = false;       // the map was refined in the eigenbasis (ranked by retention, not score)
  int orientation = 0;        // refined as a reflection (-1) or a rotation (+1); 0: not compared
  Eigen::VectorXi map;        // #V of the input: map[i] is the image of input vertex i
  double distortion = -1;     // mean |g(p,q) - g(T p, T q)| / sqrt(area) on sampled pairs; -1: not measured
  double fixed_share = 0;     // share of vertices with map[i] == i
  double involution_share = 0;  // share of vertices with map[map[i]] == i
};

// Everything a run found and measured, for the report.
struct DetectReport {
  std::string mesh_path;
  ReadInfo read;
  MeshInfo mesh;
  int used_vertices = 0;            // vertices in the processed component
  int solved_vertices = 0;          // ... and in the mesh solved on: its simplification (solve_vertices), or itself
  bool used_largest_component = false;
  int stray_components = 0;         // components left out as stray (DetectOptions::stray_area), 0 with --largest-component
  double stray_area_share = 0;      // the share of the area all components but the largest hold
  int threads = 1;                  // the threads the parallel stages could use (DetectOptions::threads resolved)
  Eigen::VectorXd eigenvalues;      // of the area-1 mesh, ascending, the constant one first
  MemoryEstimate memory;
  SpectrumInfo spectrum;
  int null_eigenvalues = 1;         // leading eigenvalues that are zero: 1 unless the Laplacian is disconnected
  std::vector<int> repeated;        // eigenvalue indices dropped as repeated
  std::vector<int> signature;       // eigenvalue indices of the restricted signature's coordinates
  std::vector<PairRotation> pair_rotations;  // applied to those coordinates, in order, before the detection
  DetectionResult detection;
  std::vector<Symmetry> symmetries;  // best first
  std::vector<std::pair<std::string, double>> timings;  // stage -> seconds
};

// The fewest vertices a mesh needs for `options.dims` eigenpairs: an input mesh with fewer is
// refused (exit 3), and so is a --solve-vertices below it (exit 2).
inline int least_vertices(const DetectOptions& options) { return options.dims + 3; }

class Detector {
 public:
  explicit Detector(DetectOptions options = {}) : options_(std::move(options)) {}
  const DetectOptions& options() const { return options_; }

  // Progress messages of long stages (one line each, no newline).
  void set_progress(std::function<void(const std::string&)> progress) { progress_ = std::move(progress); }

  // Runs every stage on the mesh file `path`. Throws gisym::Error.
  DetectReport run(const std::string& path) const;

  // Runs every stage after reading: V, F as read from `path` (used in messages only).
  DetectReport run(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                   const ReadInfo& read = {}) const;

 private:
  DetectOptions options_;
  std::function<void(const std::string&)> progress_;
};

}  // namespace gisym

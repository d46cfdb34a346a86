// The whole pipeline as one stateful solver: read -> validate -> Laplacian -> spectrum ->
// signature -> detection -> correspondences. Every stage is also callable on its own.
#pragma once
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gisym/feature_seeds.h"
#include "gisym/laplace_spectrum.h"
#include "gisym/memory_estimate.h"
#include "gisym/pair_rotation.h"
#include "gisym/point_cloud_surface.h"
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
  // Belkin-Sun-Wang kernel width h, in mean edge lengths (its authors' default).
  double belkin_hs = 2.0;
  // Belkin-Sun-Wang cut-off radius, in units of h (its authors' default).
  double belkin_rho = 3.0;
  // Belkin-Sun-Wang distances along the surface (edge paths), else Euclidean (the paper's).
  bool belkin_geodesic = true;
  // Belkin-Sun-Wang eigensolver: LOBPCG preconditioned by the cotangent Laplacian, a direct
  // shift-invert factorisation, or auto: direct up to belkin_direct_vertices (docs/method.md, "Defaults").
  BelkinEigensolver belkin_eigensolver = BelkinEigensolver::Auto;
  int belkin_direct_vertices = 8000;
  // Eigenpairs computed first (the constant one included); more while fewer than `dims` are
  // non-repeated ...
  int eigenpairs = 30;
  // ... up to this many (a mostly repeated spectrum then gets fewer than d coordinates).
  int max_eigenpairs = 120;
  // d: the non-repeated eigenvalues in the restricted signature (the paper's 15).
  int dims = 15;
  // Relative gap below which neighbouring eigenvalues count as repeated (paper, section 5).
  double repeat_tolerance = 0.02;
  // Spectral shift of the shift-invert eigensolver, on the mesh scaled to area 1.
  double shift = -1e-2;
  // Signature coordinates whose eigenfunctions mix, rotated pairwise (pair_rotation.h; docs/method.md, "Defaults").
  PairRotationOptions pair_rotation;
  // Meshes of more vertices are solved on a simplification to about this many and the maps
  // carried back to every vertex (docs/method.md, "Large meshes"); a point cloud of more points,
  // on an even subsample of them (grid_subsample()), the others mapping as their nearest one;
  // 0: never. At least least_vertices().
  int solve_vertices = 10000;
  // Detection searches and refines among at most this many (evenly strided) vertices.
  int search_points = 10000;
  // The sums of sections 4-4.2 run over at most this many (evenly strided) of those.
  int samples = 2000;
  // The geodesic distortion (a gate) is measured from this many sources among the samples (0: not
  // measured; refined maps are then gated by coordinate score) ...
  int distortion_sources = 12;
  // ... to this many targets among the samples.
  int distortion_targets = 500;
  // Read the input as a point cloud: its faces ignored, a surface reconstructed over its points
  // (point_cloud_surface.h), of which the largest component is processed (as with
  // largest_component). Input without faces (.xyz, .pts, a PLY of vertices) is one anyway.
  bool as_points = false;
  PointCloudSurfaceOptions cloud;  // how a cloud's surface is made
  // A cloud's Laplacians (both kinds, and the areas) from local Delaunay fans of each point and
  // this many nearest points (point_cloud_laplacian.h), not from its surface's triangles; 0: from
  // the triangles.
  int cloud_laplacian_neighbors = 12;
  // Process the largest connected component (by area), the other vertices mapping to
  // themselves; else such a mesh is refused ...
  bool largest_component = false;
  // ... unless the others hold at most this share of the area (stray triangles; docs/method.md, "Defaults"); 0: never.
  double stray_area = 0.01;
  // The maps are refined in the first this many eigenfunctions (constant included); 0 or 1: the
  // paper's nearest-neighbour maps.
  int refine_basis = 60;
  // ... of this Laplacian: the cotangent one or the signature's own (docs/method.md, "Defaults").
  RefineLaplacian refine_laplacian = RefineLaplacian::Cotan;
  // The reported maps are refined further in this many eigenfunctions (at most refine_basis: not
  // refined further; refine_symmetry_map(); docs/method.md, "Defaults") ...
  int final_basis = 100;
  // ... in rounds of this many more functions ...
  int final_step = 10;
  // ... on this many vertices ...
  int final_samples = 3000;
  // ... each round's C projected to an involution's (symmetric orthogonal) or an orthogonal one.
  MapProjection final_projection = MapProjection::Involution;
  // Also write symmetry-<k>.ply: the mesh with per-vertex colours that v and its image share.
  bool colored = false;
  // Refuse, before the big allocations, a mesh whose estimated peak memory exceeds this many
  // bytes (estimate_memory()); default: 80% of this machine's physical memory.
  std::uint64_t max_memory = default_memory_limit();
  // The most threads of the parallel stages; 0: one per core. The results do not depend on it.
  int threads = 0;
  // Debugging: write K and M of the area-1 mesh solved on to this directory (K.mtx, M.mtx,
  // Matrix Market); empty: not written.
  std::string export_matrices;
  DetectionOptions detection;
  // Start maps of the symmetry group's search (DetectionOptions::max_group_order).
  FeatureSeedOptions group_seeds;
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
  bool point_cloud = false;         // the input was a point cloud (no faces, or DetectOptions::as_points)
  int cloud_sampled = 0;            // ... its points the surface was made over (all, or an even subsample: solve_vertices)
  int surface_faces = 0;            // ... the triangles reconstructed over them
  int nearest_mapped = 0;           // ... its points outside the processed component: each maps as its nearest one in it
  bool cloud_laplacian = false;     // ... its Laplacians made from its points' fans (DetectOptions::cloud_laplacian_neighbors)
  int used_vertices = 0;            // vertices in the processed component
  int solved_vertices = 0;          // ... and in the mesh solved on: its simplification (solve_vertices), or itself
  bool used_largest_component = false;
  int stray_components = 0;         // components left out as stray (DetectOptions::stray_area), 0 with --largest-component
  double stray_area_share = 0;      // the share of the area all components but the largest hold
  int threads = 1;                  // the threads the parallel stages could use (DetectOptions::threads resolved)
  Eigen::VectorXd eigenvalues;      // of the area-1 mesh, ascending, the constant one first
  // With Detector::set_keep_eigenvectors: #V of the input x eigenvalues, their eigenvectors
  // (M-orthonormal on the area-1 mesh solved on), interpolated from a simplification, NaN on
  // vertices outside the processed component; else empty.
  Eigen::MatrixXd eigenvectors;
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
  // A flag that stops a run early once set (from another thread): run() then throws gisym::Error
  // (ErrorKind::Interrupted), within about a second (StopScope in gisym/parallel.h).
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  // Keep the eigenvectors in the report (DetectReport::eigenvectors; off: they are #V x 30 and
  // more doubles).
  void set_keep_eigenvectors(bool keep) { keep_eigenvectors_ = keep; }

  // Runs every stage on the mesh file `path`. Throws gisym::Error.
  DetectReport run(const std::string& path) const;

  // Runs every stage after reading: V, F as read from `path` (used in messages only), in any
  // memory layout (no copy is made of them but the library's own, scaled, one).
  DetectReport run(const std::string& path, const VertexView& V, const FaceView& F, const ReadInfo& read = {}) const;

 private:
  DetectOptions options_;
  std::function<void(const std::string&)> progress_;
  const std::atomic<bool>* stop_ = nullptr;
  bool keep_eigenvectors_ = false;
};

}  // namespace gisym

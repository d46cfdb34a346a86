#include "gisym/options.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gisym {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

double parse_double(const std::string& text, double lo, double hi) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !(v >= lo && v <= hi))
    throw std::invalid_argument("expected a number in [" + number(lo) + ", " + number(hi) + "], got '" + text + "'");
  return v;
}

int parse_int(const std::string& text, int lo, int hi) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || v < lo || v > hi)
    throw std::invalid_argument("expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "], got '" + text + "'");
  return static_cast<int>(v);
}

// A size in bytes, with an optional binary suffix: 500M, 8G, 1.5G, 2T, 4096.
std::uint64_t parse_size(const std::string& text) {
  size_t used = 0;
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string suffix = used > 0 ? text.substr(used) : "";
  const std::string units = "KMGT";
  const size_t power = suffix.empty() ? 0 : units.find(static_cast<char>(std::toupper(suffix[0]))) + 1;
  const bool suffix_ok = suffix.empty() || ((suffix.size() == 1 || suffix.substr(1) == "iB" || suffix.substr(1) == "B") && power > 0);
  if (used == 0 || !suffix_ok || !(v >= 1) || v * std::pow(1024.0, power) > 1e18)
    throw std::invalid_argument("expected a size such as 500M, 8G or 1.5G (K, M, G, T: powers of 1024), got '" + text + "'");
  return static_cast<std::uint64_t>(v * std::pow(1024.0, power));
}

// One table row per option: its name, the field it sets, the accepted range and its help.
#define GISYM_REAL(NAME, FIELD, LO, HI, HELP)                                                    \
  OptionSpec{NAME, "X", HELP, [](const DetectOptions& o) { return number(o.FIELD); },           \
             [](DetectOptions& o, const std::string& v) { o.FIELD = parse_double(v, LO, HI); }}
#define GISYM_INT(NAME, FIELD, LO, HI, HELP)                                                     \
  OptionSpec{NAME, "N", HELP, [](const DetectOptions& o) { return std::to_string(o.FIELD); },   \
             [](DetectOptions& o, const std::string& v) { o.FIELD = parse_int(v, LO, HI); }}
#define GISYM_FLAG(NAME, FIELD, HELP)                                                            \
  OptionSpec{NAME, "", HELP, [](const DetectOptions& o) { return std::string(o.FIELD ? "true" : "false"); }, \
             [](DetectOptions& o, const std::string&) { o.FIELD = true; }}

// An option `gisym --help` lists (the others only `gisym --help-all`).
OptionSpec common(OptionSpec spec) {
  spec.common = true;
  return spec;
}

}  // namespace

const std::vector<OptionSpec>& detect_option_specs() {
  static const std::vector<OptionSpec> specs = {
      common(OptionSpec{"laplacian", "belkin|cotan", "discrete Laplacian: Belkin-Sun-Wang (the paper's) or cotangent",
                 [](const DetectOptions& o) { return std::string(o.laplacian == LaplacianKind::Belkin ? "belkin" : "cotan"); },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "belkin") o.laplacian = LaplacianKind::Belkin;
                   else if (v == "cotan") o.laplacian = LaplacianKind::Cotan;
                   else throw std::invalid_argument("expected belkin or cotan, got '" + v + "'");
                 }}),
      GISYM_REAL("belkin-hs", belkin_hs, 0.1, 100, "Belkin-Sun-Wang kernel width h, in mean edge lengths"),
      GISYM_REAL("belkin-rho", belkin_rho, 0.5, 20, "Belkin-Sun-Wang cut-off radius, in units of h"),
      OptionSpec{"belkin-distance", "geodesic|euclidean",
                 "distances of the Belkin-Sun-Wang kernel: along the surface or straight (the paper's)",
                 [](const DetectOptions& o) { return std::string(o.belkin_geodesic ? "geodesic" : "euclidean"); },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "geodesic") o.belkin_geodesic = true;
                   else if (v == "euclidean") o.belkin_geodesic = false;
                   else throw std::invalid_argument("expected geodesic or euclidean, got '" + v + "'");
                 }},
      OptionSpec{"belkin-eigensolver", "auto|preconditioned|direct",
                 "Belkin-Sun-Wang eigensolver: LOBPCG preconditioned by the cotangent Laplacian, a direct "
                 "factorisation, or auto (direct up to --belkin-direct-vertices)",
                 [](const DetectOptions& o) {
                   return std::string(o.belkin_eigensolver == BelkinEigensolver::Auto             ? "auto"
                                      : o.belkin_eigensolver == BelkinEigensolver::Preconditioned ? "preconditioned"
                                                                                                   : "direct");
                 },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "auto") o.belkin_eigensolver = BelkinEigensolver::Auto;
                   else if (v == "preconditioned") o.belkin_eigensolver = BelkinEigensolver::Preconditioned;
                   else if (v == "direct") o.belkin_eigensolver = BelkinEigensolver::Direct;
                   else throw std::invalid_argument("expected auto, preconditioned or direct, got '" + v + "'");
                 }},
      GISYM_INT("belkin-direct-vertices", belkin_direct_vertices, 0, 2000000000,
                 "auto: the most vertices (of the mesh solved on) whose Belkin-Sun-Wang eigenpairs are solved directly"),
      GISYM_INT("eigenpairs", eigenpairs, 2, 100000, "eigenpairs computed first (more while fewer than d are non-repeated)"),
      GISYM_INT("max-eigenpairs", max_eigenpairs, 2, 100000, "most eigenpairs computed while looking for d non-repeated ones"),
      common(GISYM_INT("dims", dims, 1, 200, "d: non-repeated eigenvalues in the restricted signature")),
      GISYM_REAL("repeat-tol", repeat_tolerance, 0, 1, "relative eigenvalue gap below which eigenvalues count as repeated"),
      GISYM_REAL("shift", shift, -1e6, -1e-12, "spectral shift of the shift-invert eigensolver (area-1 mesh)"),
      GISYM_REAL("pair-gap", pair_rotation.max_gap, 0, 1,
                 "consecutive signature coordinates whose eigenvalues' relative gap is below X are rotated pairwise where that makes one far more negative (0: never)"),
      GISYM_REAL("pair-gain", pair_rotation.min_gain, 0, 1,
                 "a pair neither of whose coordinates is potentially negative is rotated when that makes one so, with an E_i at most X times the lower unrotated one"),
      GISYM_INT("pair-angles", pair_rotation.angles, 2, 3600, "angles tried per pair, evenly spaced in [0, pi), then two halfway beside the best"),
      GISYM_INT("search-points", search_points, 10, 100000000,
                 "vertices (evenly strided) the detection searches and refines among"),
      GISYM_INT("samples", samples, 10, 100000000, "vertices (evenly strided among those) the detection sums run over"),
      GISYM_INT("distortion-sources", distortion_sources, 0, 100000,
                 "source vertices of the geodesic distortion that gates refined maps (0: not measured)"),
      GISYM_INT("distortion-targets", distortion_targets, 1, 10000000, "target vertices of the reported geodesic distortion"),
      common(GISYM_FLAG("colored", colored,
                 "also write symmetry-<k>.ply, the mesh coloured so that each vertex and its image share a colour")),
      OptionSpec{"export-matrices", "DIR", "debugging: write K and M of the area-1 mesh solved on (its simplification, see --solve-vertices) to DIR/K.mtx, DIR/M.mtx (Matrix Market)",
                 [](const DetectOptions& o) { return o.export_matrices; },
                 [](DetectOptions& o, const std::string& v) {
                   if (v.empty()) throw std::invalid_argument("expected a directory");
                   o.export_matrices = v;
                 }},
      common(GISYM_FLAG("as-points", as_points,
                 "read the input as a point cloud: its faces ignored, a surface reconstructed over its points "
                 "(input without faces, such as .xyz, .pts or a PLY of vertices, is one anyway)")),
      GISYM_INT("cloud-outlier-neighbors", cloud.outlier_neighbors, 1, 1000,
                 "a point cloud's outliers: a point's isolation is its mean distance to this many nearest points"),
      GISYM_REAL("cloud-outlier-ratio", cloud.outlier_ratio, 0, 1e6,
                 "a cloud's point whose isolation exceeds its neighbours' median this many times is left out of "
                 "its surface (it maps as its nearest point; 0: none)"),
      GISYM_INT("cloud-laplacian-neighbors", cloud_laplacian_neighbors, 0, 1000,
                 "a point cloud's Laplacians from local Delaunay fans of each point and this many nearest points, not "
                 "from its surface's triangles (0: from the triangles)"),
      common(GISYM_FLAG("largest-component", largest_component,
                 "process the largest connected component; other vertices map to themselves")),
      common(GISYM_REAL("stray-area", stray_area, 0, 0.5,
                 "without --largest-component, the largest component is processed alone (the others map to "
                 "themselves) when the others hold together at most this share of the area (0: never)")),
      common(OptionSpec{"max-memory", "SIZE",
                 "refuse a mesh whose estimated peak memory exceeds SIZE (500M, 8G; bytes without a suffix); "
                 "default: 80% of this machine's memory",
                 [](const DetectOptions& o) { return std::to_string(o.max_memory); },
                 [](DetectOptions& o, const std::string& v) { o.max_memory = parse_size(v); }}),
      common(GISYM_INT("threads", threads, 0, 1024,
                "most threads of the parallel stages (0: one per core of this machine); the results do not depend on it")),
      GISYM_REAL("negative-threshold", detection.negative_threshold, 0, 10,
                 "normalised E_i at or below which an eigenfunction is potentially negative (paper 4.1)"),
      GISYM_REAL("coupling-threshold", detection.coupling_threshold, 0, 10,
                 "normalised E_ij and E_ji above which two eigenfunctions are coupled (paper 4.2)"),
      GISYM_REAL("max-score", detection.max_score, 0, 10,
                 "largest score E(S)/E_identity(S) reported as a symmetry"),
      common(GISYM_REAL("max-distortion", detection.max_distortion, 0, 100,
                 "largest geodesic distortion (mean |g(p,q) - g(Tp,Tq)| / sqrt(area)) of a refined symmetry")),
      GISYM_REAL("max-coordinate-score", detection.max_coordinate_score, 0, 10,
                 "without a distortion (--distortion-sources 0): largest median per-coordinate negation residual of a symmetry"),
      GISYM_REAL("min-retention", detection.min_retention, 0, 1,
                 "smallest retention (share of each eigenfunction kept in its eigenspace) of a refined symmetry"),
      GISYM_REAL("max-retention-gap", detection.max_retention_gap, 0, 1,
                 "a refined symmetry needs a retention within this of the best eligible one's"),
      GISYM_REAL("max-fixed-share", detection.max_fixed_share, 0, 1,
                 "largest share of vertices a symmetry may fix (more: a partial symmetry)"),
      GISYM_REAL("fixed-share-penalty", detection.fixed_share_penalty, 0, 100,
                 "refined symmetries reported in the order of retention minus X times the share of vertices they fix"),
      OptionSpec{"rank", "score|energy", "rank candidates by normalised score or by the paper's raw E(S)",
                 [](const DetectOptions& o) { return std::string(o.detection.rank_by_score ? "score" : "energy"); },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "score") o.detection.rank_by_score = true;
                   else if (v == "energy") o.detection.rank_by_score = false;
                   else throw std::invalid_argument("expected score or energy, got '" + v + "'");
                 }},
      common(GISYM_INT("solve-vertices", solve_vertices, 0, 100000000,
                 "meshes of more vertices are solved on a simplification to about N vertices, the maps carried back to every vertex (0: never)")),
      GISYM_INT("refine-basis", refine_basis, 0, 100000,
                 "eigenfunctions the maps are refined in, ZoomOut-style (0: the paper's nearest-neighbour map)"),
      OptionSpec{"refine-laplacian", "cotan|signature",
                 "Laplacian of the refinement's eigenfunctions: cotangent, or the signature's own",
                 [](const DetectOptions& o) { return std::string(o.refine_laplacian == RefineLaplacian::Cotan ? "cotan" : "signature"); },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "cotan") o.refine_laplacian = RefineLaplacian::Cotan;
                   else if (v == "signature") o.refine_laplacian = RefineLaplacian::Signature;
                   else throw std::invalid_argument("expected cotan or signature, got '" + v + "'");
                 }},
      GISYM_INT("final-basis", final_basis, 0, 100000,
                 "eigenfunctions the reported maps are then refined in (at most --refine-basis: not refined further)"),
      GISYM_INT("final-step", final_step, 1, 100000, "eigenfunctions added per round of that refinement"),
      GISYM_INT("final-samples", final_samples, 10, 100000000, "vertices that refinement's rounds run on"),
      OptionSpec{"final-projection", "involution|orthogonal",
                 "each round of that refinement projects its functional map C to the nearest symmetric orthogonal matrix (an involution's, T o T = id) or to the nearest orthogonal one",
                 [](const DetectOptions& o) {
                   return std::string(o.final_projection == MapProjection::Involution ? "involution" : "orthogonal");
                 },
                 [](DetectOptions& o, const std::string& v) {
                   if (v == "involution") o.final_projection = MapProjection::Involution;
                   else if (v == "orthogonal") o.final_projection = MapProjection::Orthogonal;
                   else throw std::invalid_argument("expected involution or orthogonal, got '" + v + "'");
                 }},
      GISYM_INT("refine-candidates", detection.refine_candidates, 0, 1000,
                 "best distinct candidates whose maps are refined and scored again (0: no refinement)"),
      GISYM_INT("refine-first", detection.refinement.first, 2, 100000, "eigenfunctions of the refinement's first round"),
      GISYM_INT("refine-restart", detection.refine_restart, 0, 100000,
                 "eigenfunctions of the first round of each candidate's second refinement (0: refined once)"),
      GISYM_REAL("rescue-collapse-stop", detection.rescue_collapse_stop, 0, 1,
                 "when no refined map passes the gates, the candidates are refined again, the basis growing only until a map fixes more than this share of its samples (0: no second pass)"),
      GISYM_REAL("identity-stop", detection.identity_stop, 0, 1,
                 "a refinement stops when a round's map fixes more than this share of its samples, scored as the identity (0: refined to the end)"),
      GISYM_INT("refine-step", detection.refinement.step, 1, 100000, "eigenfunctions added per refinement round"),
      GISYM_INT("orientation-functions", detection.orientation_functions, 0, 100,
                 "refined maps that pass the score and retention gates refined again as reflections, comparing n.(grad phi_i x grad phi_j) of the first N eigenfunctions; every refined map's orientation measured (0: off)"),
      GISYM_REAL("refine-epsilon", detection.refinement.epsilon, 0, 10,
                 "refined maps of every vertex: the kd-tree's starts up to 1+X times farther than the nearest (0: exact)"),
      common(GISYM_INT("max-symmetries", detection.max_symmetries, 1, 1000, "most symmetries reported")),
      GISYM_INT("max-group-order", detection.max_group_order, 0, 10000,
                 "the symmetry group is searched and closed under composition up to this many elements, the identity included (0: no group search)"),
      GISYM_INT("group-features", group_seeds.features, 0, 1000,
                 "the group's start maps map three of the N largest heat kernel signature maxima onto three others (0: none)"),
      GISYM_REAL("group-feature-radius", group_seeds.radius, 0, 10, "each feature the largest maximum within this distance (the mesh has area 1)"),
      GISYM_REAL("group-heat-time", group_seeds.heat_time, 0, 1000, "the features' heat kernel signature at t = X / lambda_1"),
      GISYM_REAL("group-signature-tolerance", group_seeds.signature_tolerance, 0, 10,
                 "corresponding features' signatures differ by at most this share of the larger"),
      GISYM_REAL("group-distance-tolerance", group_seeds.distance_tolerance, 0, 10,
                 "corresponding features' distances to the anchors differ by at most this (the mesh has area 1)"),
      GISYM_INT("group-max-seeds", group_seeds.max_seeds, 0, 100000, "most start maps from feature correspondences"),
      GISYM_INT("seed-dims", detection.seed_dims, 0, 16, "leading coordinates searched exhaustively for seeds (0: off)"),
      GISYM_INT("seed-count", detection.seed_count, 1, 1000, "best seeds refined"),
      GISYM_INT("refine-iterations", detection.refine_iterations, 0, 1000, "rounds of sign refinement"),
      GISYM_FLAG("exhaustive", detection.exhaustive, "also rank all 2^d sequences on a subsample (section 4)"),
      GISYM_INT("exhaustive-samples", detection.exhaustive_samples, 10, 1000000, "vertices in the exhaustive search's subsample"),
  };
  return specs;
}

const OptionSpec* find_detect_option(const std::string& name) {
  for (const auto& spec : detect_option_specs())
    if (spec.name == name) return &spec;
  return nullptr;
}

void set_detect_option(DetectOptions& options, const std::string& name, const std::string& text) {
  const OptionSpec* spec = find_detect_option(name);
  if (!spec) throw std::invalid_argument("unknown option --" + name + " (see gisym --help)");
  try {
    spec->set(options, text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--" + name + ": " + e.what());
  }
}

void check_option_bounds(const DetectOptions& options) {
  if (options.solve_vertices > 0 && options.solve_vertices < least_vertices(options))
    throw std::invalid_argument("--solve-vertices: expected 0 or at least " + std::to_string(least_vertices(options)) +
                                " (--dims + 3), got " + std::to_string(options.solve_vertices));
}

}  // namespace gisym

#include "gisym/detector.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>

#include "gisym/correspondence.h"
#include "gisym/error.h"
#include "gisym/feature_seeds.h"
#include "gisym/fixed_region.h"
#include "gisym/geodesic_distortion.h"
#include "gisym/laplacian.h"
#include "gisym/mesh_transfer.h"
#include "gisym/orientation_features.h"
#include "gisym/parallel.h"
#include "gisym/point_cloud_laplacian.h"
#include "gisym/point_cloud_surface.h"
#include "gisym/restricted_signature.h"
#include "gisym/simplify_mesh.h"

namespace gisym {
namespace {

class StageTimer {
 public:
  explicit StageTimer(std::vector<std::pair<std::string, double>>& timings) : timings_(timings) {}
  void done(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    timings_.emplace_back(stage, std::chrono::duration<double>(now - start_).count());
    start_ = now;
  }
  // Stages that ran at the same time (parallel_for), each timed on its own, then the next
  // stage's clock started.
  void done_together(const std::vector<std::pair<std::string, double>>& stages) {
    for (const auto& stage : stages) timings_.push_back(stage);
    start_ = std::chrono::steady_clock::now();
  }

 private:
  std::vector<std::pair<std::string, double>>& timings_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// --export-matrices: K (lower triangle, symmetric) and M = diag(A) as Matrix Market files.
void export_matrices(const std::string& dir, const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  auto write = [&](const std::string& name, const Eigen::SparseMatrix<double>& S) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw computation_error("export-matrices", "cannot write " + path);
    const Eigen::SparseMatrix<double> lower = S.triangularView<Eigen::Lower>();
    std::fprintf(f, "%%%%MatrixMarket matrix coordinate real symmetric\n%ld %ld %ld\n", static_cast<long>(S.rows()),
                 static_cast<long>(S.cols()), static_cast<long>(lower.nonZeros()));
    for (Eigen::Index c = 0; c < lower.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(lower, c); it; ++it)
        std::fprintf(f, "%ld %ld %.17g\n", static_cast<long>(it.row() + 1), static_cast<long>(it.col() + 1), it.value());
    if (std::fclose(f) != 0) throw computation_error("export-matrices", "cannot write " + path);
  };
  write("K.mtx", K);
  Eigen::SparseMatrix<double> M(A.size(), A.size());
  M.setIdentity();
  M.diagonal() = A;
  write("M.mtx", M);
}

// A point cloud's points outside the processed component (left out of its surface, or on
// another component) map as their nearest point in it does: a map for every point.
void map_outside_by_nearest(const VertexView& V_in, const Eigen::VectorXi& to_input, DetectReport& report) {
  std::vector<char> inside(static_cast<size_t>(V_in.rows()), 0);
  for (const int v : to_input) inside[static_cast<size_t>(v)] = 1;
  const Eigen::VectorXi proxy = nearest_kept_points(V_in, inside);
  report.nearest_mapped = static_cast<int>(V_in.rows() - to_input.size());
  for (Symmetry& sym : report.symmetries)
    for (Eigen::Index v = 0; v < V_in.rows(); ++v) sym.map[v] = sym.map[proxy[v]];
}

}  // namespace

DetectReport Detector::run(const std::string& path) const {
  const StopScope stop_of_read(stop_);
  std::vector<std::pair<std::string, double>> read_timing;
  StageTimer timer(read_timing);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  ReadInfo read;
  read_mesh(path, V, F, &read);
  timer.done("read");
  DetectReport report = run(path, V, F, read);
  report.timings.insert(report.timings.begin(), read_timing.front());
  return report;
}

DetectReport Detector::run(const std::string& path, const VertexView& V_in, const FaceView& F_in,
                           const ReadInfo& read) const {
  const DetectOptions& o = options_;
  const StopScope stop_of_run(stop_);
  auto progress = [&](const std::string& m) {
    stop_point();
    if (progress_) progress_(m);
  };
  if (o.dims < 1) throw Error(ErrorKind::Computation, "options: dims must be at least 1");
  if (o.solve_vertices > 0 && o.solve_vertices < least_vertices(o))
    throw Error(ErrorKind::Computation, "options: solve_vertices must be 0 or at least dims + 3");
  const ThreadLimit thread_limit_of_run(o.threads);
  DetectReport report;
  report.mesh_path = path;
  report.read = read;
  report.threads = thread_limit();
  StageTimer timer(report.timings);

  // 1. A point cloud gets its surface; validate; keep one component; scale to area 1 (makes
  // every threshold scale-free).
  Eigen::MatrixXi F_all = F_in;
  report.point_cloud = o.as_points || F_in.rows() == 0;
  if (report.point_cloud) {
    // A cloud of more points than solve_vertices gets its surface over an even subsample of
    // them, the others mapping as their nearest point on it: its Laplacians are then made from
    // its points (cloud_laplacian_neighbors), not from a simplification's triangles.
    const std::vector<int> sampled = grid_subsample(V_in, o.solve_vertices);  // all of them for 0
    Eigen::MatrixXi F_sampled;
    point_cloud_surface(path, V_in(sampled, Eigen::all), o.cloud, F_sampled);
    F_all = F_sampled.unaryExpr([&](int v) { return sampled[static_cast<size_t>(v)]; });
    report.cloud_sampled = static_cast<int>(sampled.size());
    report.surface_faces = static_cast<int>(F_all.rows());
    progress("surface: " + std::to_string(F_all.rows()) + " triangles over " + std::to_string(sampled.size()) + " of " +
             std::to_string(V_in.rows()) + " points (advancing front)");
    timer.done("surface");
  }
  Eigen::VectorXi labels;
  validate_mesh(path, V_in, F_all, report.mesh, &labels);
  const int components = report.mesh.components;
  // From here on the mesh scaled by a power of two (exact), so that no area over- or underflows.
  const Eigen::MatrixXd V_scaled = exactly_rescaled(V_in);
  double largest_share = 1;
  const int keep = largest_component(V_scaled, F_all, labels, components, &largest_share);
  // A cloud's components are its surface's, pieces the reconstruction left apart: its largest is
  // processed, the other points mapping as their nearest point on it.
  if (components > 1 && !o.largest_component && !report.point_cloud) {
    report.stray_area_share = 1 - largest_share;
    if (!(report.stray_area_share <= o.stray_area)) {
      char share[16];
      std::snprintf(share, sizeof share, "%.1f%%", 100 * largest_share);
      throw input_error(path, "has " + std::to_string(components) + " connected components, the largest holding " + share +
                                  " of the area (use --largest-component to process the largest)");
    }
    report.stray_components = components - 1;
  }
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::VectorXi to_input;
  extract_component(V_scaled, F_all, labels, keep, V, F, to_input);
  report.used_largest_component = components > 1;
  report.used_vertices = static_cast<int>(V.rows());
  const int needed = least_vertices(o);
  if (V.rows() < needed)
    throw input_error(path, "has " + std::to_string(V.rows()) + " usable vertices; at least " +
                                std::to_string(needed) + " are needed for " + std::to_string(o.dims) + " eigenpairs");
  auto to_unit_area = [](Eigen::MatrixXd& X, const Eigen::MatrixXi& T) {
    const Eigen::RowVector3d centroid = X.colwise().mean();
    X = (X.rowwise() - centroid) / std::sqrt(surface_area(X, T));
  };
  to_unit_area(V, F);
  timer.done("validate");

  // 1b. A large mesh is solved on its simplification: V, F become it, and the component itself
  // is kept in V_full, F_full for step 6.
  Eigen::MatrixXd V_full;
  Eigen::MatrixXi F_full;
  MeshTransfer transfer;
  if (o.solve_vertices > 0 && V.rows() > o.solve_vertices) {
    progress("simplify: " + std::to_string(V.rows()) + " to about " + std::to_string(o.solve_vertices) + " vertices");
    Eigen::MatrixXd Vc;
    Eigen::MatrixXi Fc;
    if (simplify_mesh(V, F, o.solve_vertices, Vc, Fc)) {
      transfer = mesh_transfer(V, Vc, Fc);  // in V's frame, before Vc is scaled
      V_full = std::move(V);
      F_full = std::move(F);
      V = std::move(Vc);
      F = std::move(Fc);
      to_unit_area(V, F);
    }
    timer.done("simplify");
  }
  const bool simplified = V_full.rows() > 0;
  report.solved_vertices = static_cast<int>(V.rows());

  // Refuse now, not when the allocator gives out, a problem that would not fit.
  const int n = static_cast<int>(V.rows());
  const bool belkin = o.laplacian == LaplacianKind::Belkin;
  // Under Belkin-Sun-Wang the maps are refined in the cotangent eigenbasis (refine_laplacian), and
  // the Belkin-Sun-Wang solve needs only the signature's eigenpairs.
  const bool cotan_refinement = belkin && o.refine_laplacian == RefineLaplacian::Cotan && o.refine_basis > 1;
  const int basis_count = o.refine_basis > 1 ? std::max(o.refine_basis, o.final_basis) : 0;  // refinement and final maps
  int count = std::min(std::max({o.eigenpairs, o.dims + 2, cotan_refinement ? 0 : basis_count}), n - 1);
  const int cotan_count = cotan_refinement ? std::min(basis_count, n - 1) : 0;
  const bool preconditioned = belkin && (o.belkin_eigensolver == BelkinEigensolver::Preconditioned ||
                                         (o.belkin_eigensolver == BelkinEigensolver::Auto && n > o.belkin_direct_vertices));
  report.memory = estimate_memory(V, F, belkin, o.belkin_hs, o.belkin_rho, o.belkin_geodesic, preconditioned, count,
                                  cotan_count);
  if (simplified) {  // step 6
    report.memory.transfer = transfer_memory(static_cast<double>(V_full.rows()), basis_count);
    report.memory.total += report.memory.transfer;
  }
  if (report.memory.total > static_cast<double>(o.max_memory))
    throw Error(ErrorKind::Computation, path + ": needs an estimated " + format_size(report.memory.total) +
                                            " of memory, more than --max-memory " + format_size(static_cast<double>(o.max_memory)));
  timer.done("memory estimate");

  // 2. Laplacian, and (3a) under Belkin-Sun-Wang the cotangent refinement basis: independent
  // of each other, so computed at the same time when there are threads for both (their
  // timings then overlap).
  progress("Laplacian (" + std::string(belkin ? "belkin" : "cotan") + ") on " +
           std::to_string(V.rows()) + " vertices");
  if (cotan_refinement)
    progress("eigensolve: " + std::to_string(cotan_count) + " cotangent eigenpairs (the refinement's basis)");
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  CotanSpectrum cotan;  // the refinement's basis under Belkin-Sun-Wang, and LOBPCG's start
  std::vector<std::pair<std::string, double>> stage_times{{"laplacian", 0.0}, {"refinement basis", 0.0}};
  const auto timed = [&](size_t stage, const auto& compute) {
    const auto start = std::chrono::steady_clock::now();
    compute();
    stage_times[stage].second += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // A cloud's cotangent Laplacian and areas from its points' fans, the Belkin-Sun-Wang kernel's
  // width from their spacing.
  const bool cloud_laplacian = report.point_cloud && o.cloud_laplacian_neighbors > 0;  // a cloud is subsampled, never simplified
  report.cloud_laplacian = cloud_laplacian;
  Eigen::SparseMatrix<double> cloud_K;
  Eigen::MatrixXi cloud_fans;  // the Belkin-Sun-Wang kernel's neighbourhoods follow their edges and the surface's
  double cloud_edge = 0;
  if (cloud_laplacian) {
    timed(0, [&] {
      Eigen::MatrixXi fans;
      point_cloud_laplacian(V, o.cloud_laplacian_neighbors, cloud_K, A, cloud_edge, &fans);
      cloud_fans.resize(fans.rows() + F.rows(), 3);
      cloud_fans << fans, F;
    });
    if (!belkin) K = std::move(cloud_K);  // only Belkin-Sun-Wang's refinement basis needs it again
  }
  parallel_for(cotan_refinement ? 2 : 1, 1, [&](long begin, long end) {
    for (long task = begin; task < end; ++task) {
      if (task == 0)
        timed(0, [&] {
          if (belkin && cloud_laplacian)
            belkin_laplacian(V, cloud_fans, A, o.belkin_hs * cloud_edge, o.belkin_rho, o.belkin_geodesic, K);
          else if (belkin)
            belkin_laplacian(V, F, o.belkin_hs, o.belkin_rho, o.belkin_geodesic, K, A);
          else if (!cloud_laplacian)
            cotan_laplacian(V, F, K, A);
        });
      else
        timed(1, [&] {
          cotan = cloud_laplacian ? cotan_spectrum(cloud_K, A, cotan_count, o.shift) : cotan_spectrum(V, F, cotan_count, o.shift);
        });
    }
  });
  if (!cotan_refinement) stage_times.pop_back();
  timer.done_together(stage_times);
  if (!o.export_matrices.empty()) export_matrices(o.export_matrices, K, A);

  // 3. Spectrum: more eigenpairs while fewer than d non-repeated ones are found.
  Eigen::MatrixXd evecs;
  for (;;) {
    progress("eigensolve: " + std::to_string(count) + " eigenpairs");
    if (preconditioned) {
      belkin_spectrum(V, F, K, A, o.belkin_hs, count, o.shift, report.eigenvalues, evecs, &report.spectrum,
                      cotan_refinement ? &cotan : nullptr);
    } else {
      laplace_spectrum(K, A, count, o.shift, report.eigenvalues, evecs, &report.spectrum);
    }
    report.signature = non_repeated_eigenvalues(report.eigenvalues, o.repeat_tolerance, o.dims, &report.repeated);
    if (static_cast<int>(report.signature.size()) >= o.dims || count >= std::min(n - 1, o.max_eigenpairs)) break;
    count = std::min({count + o.dims, n - 1, o.max_eigenpairs});
  }
  if (report.signature.empty())
    throw computation_error("signature", "no non-repeated eigenvalue among the first " + std::to_string(count));
  if (keep_eigenvectors_) {  // at every input vertex, in the input's order
    report.eigenvectors.setConstant(V_in.rows(), evecs.cols(), std::numeric_limits<double>::quiet_NaN());
    report.eigenvectors(to_input, Eigen::all) = simplified ? Eigen::MatrixXd(transfer.interpolation * evecs) : evecs;
  }
  timer.done("eigensolve");

  // 4. Restricted GPS.
  Eigen::MatrixXd s = restricted_signature(report.eigenvalues, evecs, report.signature);
  timer.done("signature");

  // 5. Detection, on an evenly strided subsample of the vertices (all of them up to
  // search_points): its sums run over 2000 queries and its refinement over 1000, so a finer
  // point set only slows the nearest-neighbour searches. What it finds, sign sequences and
  // functional maps, applies to every vertex.
  progress("detection: d = " + std::to_string(s.cols()));
  const std::vector<int> points = sample_vertices(n, o.search_points);
  auto rows_at = [&](const Eigen::MatrixXd& X) { return Eigen::MatrixXd(X(points, Eigen::all)); };
  const Eigen::VectorXd point_areas = A(points);
  const std::vector<int> queries = sample_vertices(static_cast<int>(points.size()), o.samples);  // positions in `points`
  // 4b. Pairs of coordinates whose eigenfunctions mix, rotated (tested among the queries).
  report.pair_rotations = mixed_pair_rotations(rows_at(s), report.eigenvalues(report.signature), point_areas, queries,
                                               o.detection.negative_threshold, o.pair_rotation);
  rotate_pairs(s, report.pair_rotations);
  timer.done("pair rotation");
  // The refinement basis: the first refine_basis eigenpairs (the signature's, or the cotangent
  // ones), the null ones (constant per part) left out: every map keeps them.
  report.null_eigenvalues = null_eigenvalues(report.eigenvalues);
  const Eigen::VectorXd& basis_values = cotan_refinement ? cotan.values : report.eigenvalues;
  const Eigen::MatrixXd& basis_vectors = cotan_refinement ? cotan.vectors : evecs;
  const Eigen::Index null = null_eigenvalues(basis_values);
  auto columns = [&](int count) {  // of the first `count` eigenpairs, the non-null ones computed
    return std::max<Eigen::Index>(std::min<Eigen::Index>(count, basis_vectors.cols()) - null, 0);
  };
  const Eigen::Index basis_size = columns(o.refine_basis);
  const Eigen::MatrixXd basis = basis_vectors.middleCols(null, basis_size);
  // ... and the final maps' larger one (final_basis), empty when not larger or not refining.
  const Eigen::Index final_size = columns(basis_count);
  const Eigen::MatrixXd final_basis =
      final_size > basis_size ? Eigen::MatrixXd(basis_vectors.middleCols(null, final_size)) : Eigen::MatrixXd();
  if (cotan_refinement) cotan.vectors.resize(0, 0);  // copied into the two bases
  // The refined maps are known on the queries only, as positions in `points`: the mesh
  // vertices of the queries, and of a map's images.
  std::vector<int> query_vertices;
  for (const int r : queries) query_vertices.push_back(points[static_cast<size_t>(r)]);
  auto image_vertices = [&](const Eigen::VectorXi& image) {
    return Eigen::VectorXi(image.unaryExpr([&](int p) { return points[static_cast<size_t>(p)]; }));
  };
  // The geodesic distortion gates the refined maps: its sample vertices are queries. One
  // instance, so its distance fields serve the reported maps too.
  auto among_queries = [&](int count) {
    std::vector<int> picked;
    for (const int r : sample_vertices(static_cast<int>(queries.size()), count))
      picked.push_back(query_vertices[static_cast<size_t>(r)]);
    return picked;
  };
  GeodesicDistortion geodesic(V, F, among_queries(o.distortion_sources), among_queries(o.distortion_targets));
  QueryMapDistortion query_map_distortion;
  if (o.distortion_sources > 0)
    query_map_distortion = [&](const Eigen::VectorXi& image) {
      Eigen::VectorXi map = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
      map(query_vertices) = image_vertices(image);
      return geodesic(map);
    };
  // Orientation features of the refinement basis (on the whole mesh: they need its triangles;
  // none with fewer than 2 functions, which detect_symmetries then ignores); the final basis'
  // too, which begins with the same functions.
  const OrientationFeatures orientation = orientation_features(V, F, basis, o.detection.orientation_functions);
  const OrientationFeatures orientation_at_points{rows_at(orientation.values), orientation.functions};
  // The fixed regions of the picked symmetries (when there are several to order), within two
  // query spacings (the mesh has area 1): a ball of that radius holds about a dozen queries.
  std::unique_ptr<FixedRegion> fixed_region;
  const auto query_region = [&]() -> const FixedRegion& {
    if (!fixed_region)
      fixed_region = std::make_unique<FixedRegion>(geodesic.graph(), query_vertices, A(query_vertices),
                                                   2.0 / std::sqrt(static_cast<double>(query_vertices.size())),
                                                   o.detection.max_group_order > 1);
    return *fixed_region;
  };
  const QueryMapFixedRegion query_map_fixed_region = [&](const Eigen::VectorXi& image) {
    return query_region()(image_vertices(image));
  };
  // The symmetry group's search: maps compared by where they send the queries, and start maps
  // from correspondences of feature points (on the queries, as positions in `points`).
  const QueryMapAgreement query_map_agreement = [&](const Eigen::VectorXi& a, const Eigen::VectorXi& b, int stride,
                                                    bool wide) {
    return query_region().agreement(image_vertices(a), image_vertices(b), stride, wide);
  };
  std::vector<Eigen::VectorXi> seed_maps;
  if (o.detection.max_group_order > 1)
    for (const Eigen::VectorXi& seed :
         feature_seeds(geodesic.graph(), basis, basis_values.segment(null, basis_size), query_vertices, o.group_seeds).maps)
      seed_maps.push_back(seed.unaryExpr([&](int r) { return queries[static_cast<size_t>(r)]; }));
  report.detection = detect_symmetries(rows_at(s), point_areas, queries, o.detection, rows_at(basis),
                                       basis_values.segment(null, basis_size), query_map_distortion,
                                       &orientation_at_points, query_map_fixed_region, query_map_agreement, seed_maps);
  timer.done("detection");

  // 6. Correspondences for every vertex, in the input's own vertex order, and their distortion.
  // On a simplified mesh: the basis the maps end in (the final one, or the refinement's) and the
  // orientation features, interpolated on the full mesh.
  const Eigen::MatrixXd& end_basis = final_basis.size() > 0 ? final_basis : basis;
  Eigen::MatrixXd full_basis;
  OrientationFeatures full_orientation;
  std::unique_ptr<EdgeGraph> full_graph;
  std::vector<int> every_vertex;  // of the simplified mesh
  if (simplified) {
    full_basis = transfer.interpolation * end_basis;
    full_orientation = {transfer.interpolation * orientation.values, orientation.functions};
    full_graph = std::make_unique<EdgeGraph>(V_full, F_full);
    every_vertex.resize(static_cast<size_t>(n));
    std::iota(every_vertex.begin(), every_vertex.end(), 0);
  }
  for (size_t picked = 0; picked < report.detection.symmetries.size(); ++picked) {
    const int k = report.detection.symmetries[picked];
    const Candidate& c = report.detection.candidates[static_cast<size_t>(k)];
    // An element of the group of another order than 2 is no involution (its C is not symmetric).
    const SymmetryGroup& group = report.detection.group;
    const MapProjection projection =
        report.detection.group_searched && group.orders[picked] != 2 ? MapProjection::Orthogonal : o.final_projection;
    Symmetry sym;
    sym.candidate = k;
    sym.signs = c.signs;
    sym.energy = c.energy;
    sym.score = c.score;
    sym.consistency = c.consistency;
    sym.retention = c.retention;
    sym.refined = c.functional_map.size() > 0;
    sym.orientation = c.orientation;
    Eigen::VectorXi local = c.functional_map.size() > 0
                                ? map_from_functional_map(basis, c.functional_map, geodesic.graph(), points,
                                                          o.detection.refinement.epsilon, {&orientation, c.orientation})
                                : symmetry_correspondence(s, c.signs);
    if (c.functional_map.size() > 0 && final_basis.size() > 0) {
      MapRefinementOptions rounds;
      rounds.first = static_cast<int>(basis_size);
      rounds.step = o.final_step;
      rounds.samples = o.final_samples;
      rounds.projection = projection;
      if (c.collapse_stopped) rounds.collapse_stop = o.detection.rescue_collapse_stop;
      local = refine_symmetry_map(final_basis, A, geodesic.graph(), local, rounds, {&orientation, c.orientation});
    }
    if (o.distortion_sources > 0) sym.distortion = geodesic(local);  // on the mesh solved on
    if (simplified) {
      // Each full vertex descends from the image of its simplified vertex under the functional
      // map of the simplified mesh's map (unrefined maps: that image).
      Eigen::VectorXi full = transferred_map(transfer, local);
      if (c.functional_map.size() > 0) {
        MapRefinementOptions whole;  // one round, in the whole basis
        whole.first = static_cast<int>(end_basis.cols());
        whole.projection = projection;
        const Eigen::MatrixXd C = refine_map_on(end_basis, A, every_vertex, local, whole).C;
        full = map_from_functional_map(full_basis, C, *full_graph, {}, 0, {&full_orientation, c.orientation}, &full);
      }
      local = std::move(full);
    }
    sym.map = Eigen::VectorXi::LinSpaced(V_in.rows(), 0, static_cast<int>(V_in.rows()) - 1);
    for (Eigen::Index v = 0; v < local.size(); ++v) sym.map[to_input[v]] = to_input[local[v]];
    sym.fixed_share = fixed_share(local);  // over the processed component
    sym.involution_share = involution_share(local);
    report.symmetries.push_back(std::move(sym));
  }
  if (report.point_cloud) map_outside_by_nearest(V_in, to_input, report);
  timer.done("correspondence");
  return report;
}

}  // namespace gisym

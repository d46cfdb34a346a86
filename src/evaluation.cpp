#include "gisym/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "gisym/error.h"
#include "gisym/nearest_neighbors.h"
#include "gisym/point_cloud_surface.h"
#include "gisym/read_mesh.h"
#include "gisym/symmetry_detection.h"

namespace gisym {
namespace {

// Calls line_fn(text, line_number) for every line that is neither blank nor a '#' comment.
template <typename LineFn>
void for_each_data_line(const std::string& path, LineFn&& line_fn) {
  if (!std::filesystem::exists(path)) throw input_error(path, "no such file");
  if (!std::filesystem::is_regular_file(path)) throw input_error(path, "not a regular file");
  std::ifstream in(path);
  if (!in) throw input_error(path, "cannot open");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    line_fn(line, number);
  }
  if (in.bad()) throw input_error(path, "read error");
}

// Reads exactly `count` vertex indices in [0, num_vertices) from line `number` of `path`.
void parse_indices(const std::string& path, const std::string& line, int number, int count, int num_vertices,
                   int* out) {
  std::istringstream s(line);
  std::string rest;
  long long v = 0;
  for (int k = 0; k < count; ++k) {
    if (!(s >> v) || (k + 1 == count && s >> rest))
      throw input_error(path, "line " + std::to_string(number) + ": expected " +
                                  (count == 1 ? "one vertex index" : "two vertex indices 'i j'") + ", got '" +
                                  line.substr(0, 40) + (line.size() > 40 ? "...'" : "'"));
    if (v < 0 || v >= num_vertices)
      throw input_error(path, "line " + std::to_string(number) + ": vertex index " + std::to_string(v) +
                                  " out of range (the mesh has " + std::to_string(num_vertices) + " vertices)");
    out[k] = static_cast<int>(v);
  }
}

}  // namespace

Eigen::VectorXi read_vertex_map(const std::string& path, int num_vertices) {
  std::vector<int> map;
  map.reserve(static_cast<size_t>(num_vertices));
  for_each_data_line(path, [&](const std::string& line, int number) {
    int v;
    parse_indices(path, line, number, 1, num_vertices, &v);
    map.push_back(v);
  });
  if (static_cast<int>(map.size()) != num_vertices)
    throw input_error(path, std::to_string(map.size()) + " map lines for a mesh of " + std::to_string(num_vertices) +
                                " vertices");
  return Eigen::Map<Eigen::VectorXi>(map.data(), num_vertices);
}

Eigen::MatrixXi read_vertex_pairs(const std::string& path, int num_vertices) {
  std::vector<int> flat;
  for_each_data_line(path, [&](const std::string& line, int number) {
    int ij[2];
    parse_indices(path, line, number, 2, num_vertices, ij);
    flat.insert(flat.end(), ij, ij + 2);
  });
  if (flat.empty()) throw input_error(path, "no vertex pairs");
  return Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>>(
      flat.data(), static_cast<Eigen::Index>(flat.size() / 2), 2);
}

std::vector<Eigen::VectorXd> pair_errors(HeatGeodesics& geodesics, const std::vector<Eigen::VectorXi>& maps,
                                         const Eigen::MatrixXi& pairs, double scale) {
  std::vector<Eigen::VectorXd> errors(maps.size(), Eigen::VectorXd(pairs.rows()));
  std::vector<Eigen::Index> order(static_cast<size_t>(pairs.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return pairs(a, 1) < pairs(b, 1); });
  for (size_t start = 0; start < order.size();) {
    const int target = pairs(order[start], 1);
    const Eigen::VectorXd from_target = geodesics.distances(target);
    for (; start < order.size() && pairs(order[start], 1) == target; ++start)
      for (size_t m = 0; m < maps.size(); ++m)
        errors[m][order[start]] = from_target[maps[m][pairs(order[start], 0)]] / scale;
  }
  return errors;
}

const std::vector<double>& error_thresholds() {
  static const std::vector<double> thresholds{0.025, 0.05, 0.10, 0.25};
  return thresholds;
}

ErrorSummary summarize_errors(const Eigen::VectorXd& errors) {
  ErrorSummary s;
  std::vector<double> sorted(errors.data(), errors.data() + errors.size());
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  if (n == 0) return s;
  // Infinite errors sort last; the mean is the finite ones' when there are no others.
  const auto finite_end = std::lower_bound(sorted.begin(), sorted.end(), std::numeric_limits<double>::infinity());
  const size_t finite = static_cast<size_t>(finite_end - sorted.begin());
  s.infinite = static_cast<int>(n - finite);
  s.finite_mean = finite > 0 ? std::accumulate(sorted.begin(), finite_end, 0.0) / static_cast<double>(finite)
                             : std::numeric_limits<double>::quiet_NaN();
  s.mean = s.infinite > 0 ? std::numeric_limits<double>::infinity() : s.finite_mean;
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  for (const double t : error_thresholds())
    s.within.push_back(double(std::upper_bound(sorted.begin(), sorted.end(), t) - sorted.begin()) / double(n));
  return s;
}

namespace {

// The errors of `maps` (their images: vertices of V, the identity last) on `pairs` (i: a
// position in the maps, j: a vertex of V), on the geodesics of V, F scaled by sqrt(e.mesh.area),
// and their summaries into e.
void measure(Evaluation& e, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<Eigen::VectorXi>& maps,
             const Eigen::MatrixXi& pairs) {
  const auto start = std::chrono::steady_clock::now();
  HeatGeodesics geodesics(V, F);
  const std::vector<Eigen::VectorXd> errors = pair_errors(geodesics, maps, pairs, std::sqrt(e.mesh.area));
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e.geodesic_vertices = geodesics.simplified_vertices();

  e.pairs = static_cast<int>(pairs.rows());
  std::vector<int> targets(pairs.col(1).data(), pairs.col(1).data() + pairs.rows());
  std::sort(targets.begin(), targets.end());
  e.targets = static_cast<int>(std::unique(targets.begin(), targets.end()) - targets.begin());
  for (size_t m = 0; m + 1 < maps.size(); ++m) e.maps.push_back(summarize_errors(errors[m]));
  e.identity = summarize_errors(errors.back());
  for (size_t m = 1; m < e.maps.size(); ++m) {
    const ErrorSummary &a = e.maps[m], &b = e.maps[static_cast<size_t>(e.best)];
    // Fewer pairs in the wrong component first: with any, every mean is infinite.
    if (std::make_tuple(a.infinite, a.finite_mean, a.median) < std::make_tuple(b.infinite, b.finite_mean, b.median))
      e.best = static_cast<int>(m);
  }
}

// Checks the maps and pairs of n points, and returns the pairs evaluated (at most max_pairs, evenly
// strided); the identity is appended to maps.
Eigen::MatrixXi checked_pairs(Evaluation& e, int n, std::vector<Eigen::VectorXi>& maps, const std::vector<std::string>& map_names,
                              const std::string& truth_name, const Eigen::MatrixXi& all_pairs, int max_pairs) {
  if (maps.size() != map_names.size()) throw std::invalid_argument("evaluate_maps: a name for every map");
  for (size_t m = 0; m < maps.size(); ++m)
    if (maps[m].size() != n || (n > 0 && (maps[m].minCoeff() < 0 || maps[m].maxCoeff() >= n)))
      throw input_error(map_names[m], "not a map of the mesh's " + std::to_string(n) + " vertices");
  if (all_pairs.rows() == 0 || all_pairs.cols() != 2 || all_pairs.minCoeff() < 0 || all_pairs.maxCoeff() >= n)
    throw input_error(truth_name, "not pairs (i, j) of the mesh's vertices");
  e.truth_pairs = static_cast<int>(all_pairs.rows());
  const std::vector<int> sample = sample_vertices(e.truth_pairs, max_pairs > 0 ? max_pairs : e.truth_pairs);
  maps.push_back(Eigen::VectorXi::LinSpaced(n, 0, n - 1));  // the identity, last
  return all_pairs(sample, Eigen::all);
}

}  // namespace

Evaluation evaluate_maps(const std::string& mesh_path, const std::vector<std::string>& map_paths,
                         const std::string& truth_path, int max_pairs, const std::string& surface_path) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  read_mesh(mesh_path, V, F);
  const int n = static_cast<int>(V.rows());
  const Eigen::MatrixXi pairs = read_vertex_pairs(truth_path, n);
  std::vector<Eigen::VectorXi> maps;
  for (const auto& path : map_paths) maps.push_back(read_vertex_map(path, n));
  if (surface_path.empty()) return evaluate_maps(mesh_path, V, F, maps, map_paths, truth_path, pairs, max_pairs);
  Eigen::MatrixXd Vs;
  Eigen::MatrixXi Fs;
  read_mesh(surface_path, Vs, Fs);
  return evaluate_maps_on_surface(mesh_path, V, maps, map_paths, truth_path, pairs, max_pairs, surface_path, Vs, Fs);
}

Evaluation evaluate_maps_on_surface(const std::string& cloud_name, const Eigen::MatrixXd& P, std::vector<Eigen::VectorXi> maps,
                                    const std::vector<std::string>& map_names, const std::string& truth_name,
                                    const Eigen::MatrixXi& all_pairs, int max_pairs, const std::string& surface_name,
                                    const Eigen::MatrixXd& Vs, Eigen::MatrixXi Fs) {
  Evaluation e;
  e.mesh_path = surface_name, e.truth_path = truth_name, e.map_paths = map_names, e.cloud_path = cloud_name;
  e.point_cloud = true;
  if (Fs.rows() == 0) throw input_error(surface_name, "has no faces: --surface needs a mesh");
  validate_mesh(surface_name, Vs, Fs, e.mesh);
  Eigen::MatrixXi pairs = checked_pairs(e, static_cast<int>(P.rows()), maps, map_names, truth_name, all_pairs, max_pairs);
  Eigen::VectorXi nearest;
  Eigen::VectorXd squared_distance;
  NearestNeighbors(RowMatrix(Vs)).nearest(RowMatrix(P), nearest, squared_distance);
  for (Eigen::VectorXi& map : maps) map = nearest(map).eval();
  pairs.col(1) = nearest(pairs.col(1)).eval();
  measure(e, Vs, Fs, maps, pairs);
  return e;
}

Evaluation evaluate_maps(const std::string& mesh_path, const Eigen::MatrixXd& V, Eigen::MatrixXi F,
                         std::vector<Eigen::VectorXi> maps, const std::vector<std::string>& map_names,
                         const std::string& truth_name, const Eigen::MatrixXi& all_pairs, int max_pairs) {
  Evaluation e;
  e.mesh_path = mesh_path, e.truth_path = truth_name, e.map_paths = map_names;
  e.point_cloud = F.rows() == 0;  // geodesics on the surface gisym detect reconstructs by default
  if (e.point_cloud) point_cloud_surface(mesh_path, V, PointCloudSurfaceOptions(), F);
  Eigen::VectorXi labels;  // connected_components(): -1 on points no face uses
  validate_mesh(mesh_path, V, F, e.mesh, &labels);
  const int n = e.mesh.vertices;
  Eigen::MatrixXi pairs = checked_pairs(e, n, maps, map_names, truth_name, all_pairs, max_pairs);
  if (e.point_cloud) {  // images and targets off the surface measured from their nearest point on it
    std::vector<char> on_surface(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) on_surface[static_cast<size_t>(v)] = labels[v] >= 0;
    const Eigen::VectorXi proxy = nearest_kept_points(V, on_surface);
    for (Eigen::VectorXi& map : maps) map = proxy(map).eval();
    pairs.col(1) = proxy(pairs.col(1)).eval();
  }
  measure(e, V, F, maps, pairs);
  return e;
}

}  // namespace gisym

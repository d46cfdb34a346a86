#include "gisym/report.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "gisym/error.h"
#include "gisym/options.h"
#include "gisym/symmetry_colors.h"

namespace gisym {
namespace {

// A minimal JSON writer: enough for the report, with stable formatting.
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream out;
  out << std::setprecision(12) << v;
  return out.str();
}

template <typename T, typename F>
std::string array(const T& items, F&& item) {
  std::string out = "[";
  bool first = true;
  for (const auto& x : items) {
    out += (first ? "" : ", ") + item(x);
    first = false;
  }
  return out + "]";
}

std::string ints(const std::vector<int>& v) {
  return array(v, [](int x) { return std::to_string(x); });
}

std::string boolean(bool b) { return b ? "true" : "false"; }

// A JSON object of named numbers, in their order.
std::string object(const std::vector<std::pair<std::string, double>>& fields) {
  std::string out = "{";
  for (size_t k = 0; k < fields.size(); ++k) out += (k ? ", " : "") + quote(fields[k].first) + ": " + num(fields[k].second);
  return out + "}";
}

// Candidate::orientation in words.
std::string orientation_word(int sign) { return sign < 0 ? "reflection" : sign > 0 ? "rotation" : "not compared"; }

// Set while write_outputs() commits; an interrupt then waits for the commit (interrupted()).
std::atomic<bool> committing{false};
std::atomic<int> pending_signal{0};

// Ends the process by `sig` as if no handler were installed: its exit status says so.
void end_by(int sig) {
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void interrupted(int sig) {
  if (committing.load()) pending_signal.store(sig);
  else end_by(sig);
}

// While one exists, an interrupt waits for its end (see install_interrupt_handlers()).
class HoldInterrupts {
 public:
  HoldInterrupts() { committing.store(true); }
  ~HoldInterrupts() {
    committing.store(false);
    if (const int sig = pending_signal.exchange(0)) end_by(sig);
  }
  HoldInterrupts(const HoldInterrupts&) = delete;
  HoldInterrupts& operator=(const HoldInterrupts&) = delete;
};

// An exclusive flock on a directory while it exists: other gisym processes wait to commit there.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  const int fd_;
};

// Writes every file under a temporary name first, then renames them all: an I/O failure leaves
// no half-written file under a final name.
void write_all(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  std::vector<std::filesystem::path> written;
  std::error_code ec;
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  for (const auto& [file, text] : files) {
    const std::filesystem::path tmp = file.string() + suffix;
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    written.push_back(tmp);
    if (!out) {
      for (const auto& t : written) std::filesystem::remove(t, ec);
      throw computation_error("write", "cannot write " + tmp.string());
    }
  }
  for (const auto& [file, text] : files) {
    std::filesystem::rename(file.string() + suffix, file, ec);
    if (ec) throw computation_error("write", "cannot rename to " + file.string() + ": " + ec.message());
  }
}

std::string symmetry_file_name(size_t k, const char* extension = ".txt") {
  return "symmetry-" + std::to_string(k) + extension;
}

// An ASCII PLY of V, F with per-vertex colours, which MeshLab, Blender and trimesh read.
std::string colored_ply(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const Eigen::Matrix<unsigned char, Eigen::Dynamic, 3>& colors, const std::string& comment) {
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\ncomment " << comment << "\nelement vertex " << V.rows()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
      << "property uchar blue\nelement face " << F.rows() << "\nproperty list uchar int vertex_indices\nend_header\n"
      << std::setprecision(17);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    ply << V(v, 0) << ' ' << V(v, 1) << ' ' << V(v, 2) << ' ' << int(colors(v, 0)) << ' ' << int(colors(v, 1)) << ' '
        << int(colors(v, 2)) << '\n';
  for (Eigen::Index f = 0; f < F.rows(); ++f) ply << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
  return ply.str();
}

// The options of the gates a symmetry had to pass (DetectionResult::refined, measured).
std::string gates(const DetectionResult& detection) {
  return std::string("max-score, ") + (detection.refined ? "min-retention, " : "") + "max-fixed-share and " +
         (detection.measured ? "max-distortion" : "max-coordinate-score");
}

// The symmetry group's section: its elements (symmetry-<k> for the first max_symmetries), the
// composition table (products[i][j]: element i o element j, -1 the identity, null none found).
std::string group_json(const DetectReport& r) {
  const DetectionResult& d = r.detection;
  if (!d.group_searched) return "{\"searched\": false}";
  const SymmetryGroup& g = d.group;
  std::string elements;
  for (size_t i = 0; i < g.elements.size(); ++i) {
    const std::string kind = g.orientation[i] > 0 ? "rotation" : g.orders[i] == 2 ? "reflection" : "rotoreflection";
    elements += std::string(i ? ",\n      " : "\n      ") + "{\"id\": " + std::to_string(i) + ", \"candidate\": " +
                std::to_string(g.elements[i]) + ", \"type\": " + quote(kind) + ", \"order\": " + std::to_string(g.orders[i]) +
                ", \"fixes_curve\": " + boolean(g.fixes_curve[i]) + ", \"file\": " +
                (i < r.symmetries.size() ? quote(symmetry_file_name(i)) : std::string("null")) + "}";
  }
  const auto table = [&](const auto& cell) {
    std::string rows;
    for (size_t i = 0; i < g.product.size(); ++i) {
      rows += std::string(i ? ",\n      [" : "\n      [");
      for (size_t j = 0; j < g.product[i].size(); ++j) rows += (j ? ", " : "") + cell(i, j);
      rows += "]";
    }
    return "[" + rows + (rows.empty() ? "]" : "\n    ]");
  };
  return "{\"searched\": true, \"order\": " + std::to_string(g.order()) + ", \"name\": " + quote(g.name) +
         ", \"closed\": " + boolean(g.closed) + ",\n    \"elements\": [" + elements + (elements.empty() ? "]" : "\n    ]") +
         ",\n    \"products\": " + table([&](size_t i, size_t j) {
           return g.product[i][j] == -2 ? std::string("null") : std::to_string(g.product[i][j]);
         }) +
         ",\n    \"product_agreement\": " + table([&](size_t i, size_t j) { return num(g.match[i][j]); }) + "}";
}

}  // namespace

std::string largest_component_note(const DetectReport& r, const DetectOptions& options) {
  if (!r.used_largest_component) return "";
  const std::string others = std::to_string(r.mesh.vertices - r.used_vertices - r.mesh.unreferenced_vertices) +
                             (r.point_cloud ? " points of the others map as their nearest processed point"
                                            : " vertices of the others map to themselves");
  if (r.stray_components == 0)
    return "the largest of " + std::to_string(r.mesh.components) + " components was processed; the " + others;
  char share[64];
  std::snprintf(share, sizeof share, "%.3g%% of the area, at most --stray-area %s", 100 * r.stray_area_share,
                num(options.stray_area).c_str());
  return "the largest of " + std::to_string(r.mesh.components) + " components was processed, the others being stray (" +
         share + "); the " + others;
}

// What a user should know about how the input was processed, one sentence each.
std::vector<std::string> notes(const DetectReport& r, const DetectOptions& options) {
  std::vector<std::string> out;
  if (r.read.polygon_faces > 0) out.push_back(std::to_string(r.read.polygon_faces) + " polygon faces were fan-triangulated");
  if (r.read.rejected_faces > 0) out.push_back(std::to_string(r.read.rejected_faces) + " faces with fewer than 3 corners were ignored");
  if (r.mesh.degenerate_faces > 0) out.push_back(std::to_string(r.mesh.degenerate_faces) + " degenerate (zero-area) faces were dropped");
  if (r.point_cloud)
    out.push_back("a point cloud of " + std::to_string(r.mesh.vertices) + " points: a surface of " +
                  std::to_string(r.surface_faces) + " triangles was reconstructed over " +
                  (r.cloud_sampled < r.mesh.vertices ? "an even subsample of " + std::to_string(r.cloud_sampled) + " of them"
                                                     : std::string("them")) +
                  " (advancing front)" +
                  (r.cloud_laplacian ? ", its Laplacians made from local Delaunay fans of each point and its " +
                                           std::to_string(options.cloud_laplacian_neighbors) + " nearest points"
                                     : "") +
                  (r.nearest_mapped > 0 ? "; the " + std::to_string(r.nearest_mapped) +
                                              " points off the surface processed map as their nearest point on it"
                                        : ""));
  else if (r.mesh.unreferenced_vertices > 0)
    out.push_back(std::to_string(r.mesh.unreferenced_vertices) + " vertices used by no face map to themselves");
  if (r.mesh.duplicate_vertices > 0)
    out.push_back(std::to_string(r.mesh.duplicate_vertices) +
                  " vertices repeat the position of an earlier vertex; they were kept as separate vertices");
  if (r.used_largest_component) out.push_back(largest_component_note(r, options));
  if (r.solved_vertices < r.used_vertices)
    out.push_back("solved on a simplification of the mesh to " + std::to_string(r.solved_vertices) + " of its " +
                  std::to_string(r.used_vertices) +
                  " vertices (--solve-vertices): the eigenvalues, the signature and the distortions are the "
                  "simplified mesh's; the maps were carried back to every vertex and refined there");
  else if (options.solve_vertices > 0 && r.used_vertices > options.solve_vertices)
    out.push_back("solved at full size, not simplified to --solve-vertices " + std::to_string(options.solve_vertices) +
                  ": the mesh cannot be made an oriented halfedge mesh without cutting it (it is non-orientable or "
                  "has a pinched vertex or edge), which CGAL's simplification needs");
  if (r.null_eigenvalues > 1)
    out.push_back("the Laplacian has " + std::to_string(r.null_eigenvalues) +
                  " zero eigenvalues: its kernel does not connect the mesh (a seam of edges longer than its radius; "
                  "try --laplacian cotan); their eigenvectors were left out");
  if (static_cast<int>(r.signature.size()) < options.dims)
    out.push_back("only " + std::to_string(r.signature.size()) + " of the first " + std::to_string(r.eigenvalues.size()) +
                  " eigenvalues are non-repeated: the signature has d = " + std::to_string(r.signature.size()) +
                  " instead of " + std::to_string(options.dims));
  return out;
}

std::string report_json(const DetectReport& r, const DetectOptions& options) {
  std::ostringstream j;
  j << "{\n  \"status\": \"ok\",\n";
  j << "  \"gisym_version\": " << quote(GISYM_VERSION) << ",\n";
  j << "  \"instruction_set\": " << quote(GISYM_ARCH) << ",\n";
  j << "  \"message\": " << quote(r.symmetries.empty() ? "no good symmetry found (no candidate passes " + gates(r.detection) + ")"
                                                        : std::to_string(r.symmetries.size()) + " symmetr" +
                                                              (r.symmetries.size() == 1 ? "y" : "ies") + " found")
    << ",\n";
  j << "  \"notes\": " << array(notes(r, options), quote) << ",\n";
  j << "  \"mesh\": {\"path\": " << quote(r.mesh_path) << ", \"vertices\": " << r.mesh.vertices
    << ", \"faces\": " << r.mesh.faces << ", \"area\": " << num(r.mesh.area) << ", \"components\": " << r.mesh.components
    << ", \"polygon_faces\": " << r.read.polygon_faces << ", \"rejected_faces\": " << r.read.rejected_faces
    << ", \"degenerate_faces\": " << r.mesh.degenerate_faces << ", \"unreferenced_vertices\": " << r.mesh.unreferenced_vertices
    << ", \"duplicate_vertices\": " << r.mesh.duplicate_vertices
    << ", \"used_vertices\": " << r.used_vertices << ", \"used_largest_component\": " << boolean(r.used_largest_component)
    << ", \"stray_components\": " << r.stray_components << ", \"stray_area_share\": " << num(r.stray_area_share)
    << ", \"solved_vertices\": " << r.solved_vertices << ", \"point_cloud\": " << boolean(r.point_cloud)
    << ", \"cloud_sampled\": " << r.cloud_sampled << ", \"surface_faces\": " << r.surface_faces << ", \"nearest_mapped\": " << r.nearest_mapped
    << ", \"cloud_laplacian\": " << boolean(r.cloud_laplacian) << "},\n";
  j << "  \"options\": {";
  bool first = true;
  for (const auto& spec : detect_option_specs()) {
    const std::string v = spec.get(options);
    const bool is_text = spec.value_name.find('|') != std::string::npos || spec.value_name == "DIR";
    j << (first ? "" : ", ") << quote(spec.name) << ": " << (is_text ? quote(v) : v);
    first = false;
  }
  j << "},\n";
  j << "  \"eigenvalues\": " << array(std::vector<double>(r.eigenvalues.data(), r.eigenvalues.data() + r.eigenvalues.size()), num) << ",\n";
  j << "  \"memory\": {\"estimate\": " << num(std::round(r.memory.total)) << ", \"limit\": " << options.max_memory
    << ", \"laplacian_nonzeros\": " << num(std::round(r.memory.laplacian_nonzeros))
    << ", \"factor_nonzeros\": " << num(std::round(r.memory.factor_nonzeros)) << ", \"assembly\": " << num(std::round(r.memory.assembly))
    << ", \"solve\": " << num(std::round(r.memory.solve)) << ", \"transfer\": " << num(std::round(r.memory.transfer)) << "},\n";
  j << "  \"eigensolver\": {\"iterations\": " << r.spectrum.iterations << ", \"operations\": " << r.spectrum.operations
    << ", \"max_residual\": " << num(r.spectrum.max_residual)
    << ", \"max_error_estimate\": " << num(r.spectrum.max_error_estimate) << "},\n";
  j << "  \"repeated\": " << ints(r.repeated) << ",\n";
  j << "  \"signature\": " << ints(r.signature) << ",\n";
  j << "  \"pair_rotations\": " << array(r.pair_rotations, [&](const PairRotation& p) {
    return "{\"coordinates\": [" + std::to_string(p.coordinate) + ", " + std::to_string(p.coordinate + 1) +
           "], \"angle_degrees\": " + num(p.angle * 180 / M_PI) + ", \"E_normalized\": " + num(p.energy) +
           ", \"E_unrotated\": " + num(p.unrotated) + "}";
  }) << ",\n";
  j << "  \"eigenfunctions\": " << array(r.detection.eigenfunctions, [&](const EigenfunctionTest& t) {
    const int index = r.signature[static_cast<size_t>(t.coordinate)];
    return "{\"coordinate\": " + std::to_string(t.coordinate) + ", \"index\": " + std::to_string(index) +
           ", \"eigenvalue\": " + num(r.eigenvalues[index]) + ", \"E\": " + num(t.energy) +
           ", \"E_normalized\": " + num(t.normalized) + ", \"negative\": " + boolean(t.negative) + "}";
  }) << ",\n";
  j << "  \"couplings\": " << array(r.detection.couplings, [](const CouplingTest& t) {
    return "{\"i\": " + std::to_string(t.i) + ", \"j\": " + std::to_string(t.j) + ", \"E_ij\": " + num(t.energy_ij) +
           ", \"E_ji\": " + num(t.energy_ji) + ", \"coupled\": " + boolean(t.coupled) + "}";
  }) << ",\n";
  j << "  \"groups\": " << array(r.detection.groups, ints) << ",\n";
  j << "  \"candidates\": " << array(r.detection.candidates, [](const Candidate& c) {
    return "{\"sign_sequence\": " + quote(to_string(c.signs)) + ", \"source\": " + quote(c.source) +
           ", \"energy\": " + num(c.energy) + ", \"identity_energy\": " + num(c.identity) + ", \"score\": " + num(c.score) +
           ", \"consistency\": " + num(c.consistency) + ", \"fixed_share\": " + num(c.fixed) + ", \"fixed_region\": " + num(c.fixed_region) + ", \"retention\": " + num(c.retention) + ", \"coordinate_score\": " + num(c.coordinate_score) + ", \"distortion\": " + num(c.distortion) + ", \"orientation\": " + quote(orientation_word(c.orientation)) + ", \"orientation_measure\": " + num(c.orientation_measure) + ", \"collapse_stopped\": " + boolean(c.collapse_stopped) + ", \"kept\": " + boolean(c.kept) + "}";
  }) << ",\n";
  size_t k = 0;
  j << "  \"symmetries\": " << array(r.symmetries, [&](const Symmetry& s) {
    const size_t id = k++;
    return "{\"id\": " + std::to_string(id) + ", \"file\": " + quote(symmetry_file_name(id)) +
           ", \"candidate\": " + std::to_string(s.candidate) + ", \"sign_sequence\": " + quote(to_string(s.signs)) +
           ", \"energy\": " + num(s.energy) + ", \"score\": " + num(s.score) + ", \"consistency\": " + num(s.consistency) +
           ", \"retention\": " + num(s.retention) + ", \"refined\": " + boolean(s.refined) + ", \"orientation\": " + quote(orientation_word(s.orientation)) + ", \"distortion\": " + num(s.distortion) + ", \"fixed_share\": " + num(s.fixed_share) + ", \"involution_share\": " + num(s.involution_share) +
           ", \"group_search_only\": " +
           boolean(r.detection.group_searched && std::count(r.detection.sign_picks.begin(), r.detection.sign_picks.end(), s.candidate) == 0) +
           ", \"margins\": " + object(r.detection.margins[id]) + "}";
  }) << ",\n";
  j << "  \"group\": " << group_json(r) << ",\n";
  j << "  \"timings\": " << object(r.timings) << ",\n";
  j << "  \"threads\": " << r.threads << "\n}\n";
  return j.str();
}

std::string evaluation_json(const Evaluation& e) {
  const auto summary = [](const ErrorSummary& s) {
    std::string within;
    for (size_t t = 0; t < s.within.size(); ++t)
      within += (t ? ", " : "") + quote(num(error_thresholds()[t])) + ": " + num(s.within[t]);
    return "{\"mean\": " + num(s.mean) + ", \"median\": " + num(s.median) + ", \"within\": {" + within +
           "}, \"infinite\": " + std::to_string(s.infinite) + ", \"finite_mean\": " + num(s.finite_mean) + "}";
  };
  std::ostringstream j;
  j << "{\n  \"mesh\": {\"path\": " << quote(e.mesh_path) << ", \"vertices\": " << e.mesh.vertices
    << ", \"area\": " << num(e.mesh.area) << ", \"components\": " << e.mesh.components << "},\n";
  j << "  \"truth\": {\"path\": " << quote(e.truth_path) << ", \"truth_pairs\": " << e.truth_pairs << ", \"pairs\": " << e.pairs << ", \"targets\": " << e.targets
    << "},\n";
  j << "  \"maps\": [";
  for (size_t m = 0; m < e.maps.size(); ++m)
    j << (m ? ",\n    " : "\n    ") << "{\"file\": " << quote(e.map_paths[m]) << ", \"errors\": " << summary(e.maps[m]) << "}";
  j << "\n  ],\n  \"identity\": " << summary(e.identity) << ",\n";
  j << "  \"best\": " << quote(e.map_paths[static_cast<size_t>(e.best)]) << ",\n";
  j << "  \"geodesic_vertices\": " << e.geodesic_vertices << ",\n";
  j << "  \"point_cloud\": " << boolean(e.point_cloud) << ",\n";
  j << "  \"cloud\": " << (e.cloud_path.empty() ? std::string("null") : quote(e.cloud_path)) << ",\n";
  j << "  \"seconds\": " << num(e.seconds) << "\n}\n";
  return j.str();
}

void check_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path existing = fs::absolute(dir, ec);
  while (!ec && !fs::exists(existing, ec) && existing.has_relative_path()) existing = existing.parent_path();
  if (ec || !fs::is_directory(existing, ec) || ::access(existing.c_str(), W_OK | X_OK) != 0)
    throw computation_error("write", "cannot create output directory " + dir);
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = interrupted;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &action, nullptr);
}

void write_outputs(const std::string& dir, const DetectReport& report, const DetectOptions& options,
                   const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  namespace fs = std::filesystem;
  if (options.colored && V.rows() != report.mesh.vertices)
    throw computation_error("write", "the coloured PLY needs the mesh's " + std::to_string(report.mesh.vertices) + " vertices");
  std::vector<std::pair<fs::path, std::string>> files;
  for (size_t k = 0; k < report.symmetries.size(); ++k) {
    const Symmetry& s = report.symmetries[k];
    std::ostringstream text;
    text << "# gisym symmetry map\n# mesh: " << report.mesh_path << "\n# symmetry: " << k
         << "\n# sign_sequence: " << to_string(s.signs) << "\n# orientation: " << orientation_word(s.orientation)
         << "\n# score: " << num(s.score)
         << "\n# energy: " << num(s.energy) << "\n# vertices: " << s.map.size()
         << "\n# line i (after this header) holds the 0-based index of the image of vertex i\n";
    for (Eigen::Index i = 0; i < s.map.size(); ++i) text << s.map[i] << '\n';
    files.emplace_back(fs::path(dir) / symmetry_file_name(k), text.str());
    if (options.colored)
      files.emplace_back(fs::path(dir) / symmetry_file_name(k, ".ply"),
                         colored_ply(V, F, symmetry_colors(V, F, s.map),
                                     "gisym symmetry " + std::to_string(k) + ": a vertex and its image share a colour"));
  }
  files.emplace_back(fs::path(dir) / "report.json", report_json(report, options));
  std::error_code ec;
  // The commit, from creating the directory to removing stale maps: no interrupt lands inside it,
  // and no other gisym process commits to the same directory at once.
  const HoldInterrupts hold;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw computation_error("write", "cannot create output directory " + dir);
  const DirectoryLock lock(dir);
  write_all(files);
  // Maps left by an earlier run that found more symmetries, or pictures of other maps, would mislead.
  if (!options.colored)
    for (size_t k = 0; k < report.symmetries.size(); ++k) fs::remove(fs::path(dir) / symmetry_file_name(k, ".ply"), ec);
  for (size_t k = report.symmetries.size();; ++k) {
    const fs::path stale = fs::path(dir) / symmetry_file_name(k);
    if (!fs::exists(stale)) break;
    fs::remove(stale, ec);
    fs::remove(fs::path(dir) / symmetry_file_name(k, ".ply"), ec);
  }
}

}  // namespace gisym

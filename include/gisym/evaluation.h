// Evaluation (not part of detect): the geodesic error of vertex maps against ground-truth pairs.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "gisym/heat_geodesics.h"
#include "gisym/validate_mesh.h"

namespace gisym {

// A map file as `gisym detect` writes it (symmetry-<k>.txt): lines starting with '#' are the
// header, then exactly `num_vertices` lines, line i holding the 0-based image of vertex i.
// Throws gisym::Error (Input) naming `path` when it is missing or unreadable, a line is not one
// integer, the count differs or an index is out of range.
Eigen::VectorXi read_vertex_map(const std::string& path, int num_vertices);

// Ground-truth pairs: lines starting with '#' are comments, every other line is "i j" (0-based,
// j the true image of i). Returns #P x 2. Throws gisym::Error (Input) naming `path` when it is
// missing, malformed, holds no pair or an index is out of range.
Eigen::MatrixXi read_vertex_pairs(const std::string& path, int num_vertices);

// Error of each pair (i, j) of `pairs` (#P x 2) under each map (maps[m][i]: the predicted image
// of i): the geodesic distance between maps[m][i] and j, divided by `scale` (sqrt of the total
// area gives the normalised error). One heat solve per distinct j, shared by all maps; no
// distance matrix is kept. Returns one #P vector per map; infinity where the prediction lies in
// another component than j.
std::vector<Eigen::VectorXd> pair_errors(HeatGeodesics& geodesics, const std::vector<Eigen::VectorXi>& maps,
                                         const Eigen::MatrixXi& pairs, double scale);

// The pair-error thresholds reported, in units of sqrt(area).
const std::vector<double>& error_thresholds();

// Mean, median and, per error_thresholds() entry, the share of errors at or below it; and how
// many errors are infinite (a prediction in another component than the true image), which make
// the mean infinite too, and the mean of the others (NaN when none is finite).
struct ErrorSummary {
  double mean = 0, median = 0;
  std::vector<double> within;
  int infinite = 0;
  double finite_mean = 0;  // of the finite errors
};
ErrorSummary summarize_errors(const Eigen::VectorXd& errors);

// What `gisym eval` measured.
struct Evaluation {
  std::string mesh_path, truth_path;
  MeshInfo mesh;
  int truth_pairs = 0;                        // pairs in the truth file
  int pairs = 0, targets = 0;                 // pairs evaluated, distinct j among them
  std::vector<std::string> map_paths;
  std::vector<ErrorSummary> maps;             // per map_paths entry
  ErrorSummary identity;                      // the identity map: the floor any map must beat
  int best = 0;  // index of the map with the fewest infinite errors, then the lowest mean of the others, then median
  double seconds = 0;                         // geodesics and errors, reading excluded
  int geodesic_vertices = 0;                  // > 0: geodesics solved on a simplification of this many
                                              // vertices (HeatGeodesics::simplified_vertices())
  bool point_cloud = false;                   // no faces: geodesics on the surface reconstructed over the
                                              // points (point_cloud_surface.h), points off it by their nearest
  std::string cloud_path;                     // with a surface: the points (a cloud sampled from mesh_path,
                                              // the surface) whose maps are measured, each by its nearest vertex
};

// The pairs evaluate_maps() measures by default (`gisym eval --max-pairs`): one heat solve each,
// and a share's sampling error at 2000 pairs is about 1%.
constexpr int kDefaultMaxPairs = 2000;

// Reads the mesh or point cloud (read_mesh, validate_mesh; several components allowed), the pairs and every map,
// then measures them on at most `max_pairs` pairs (an evenly strided sample of the file's pairs;
// 0: all). The time grows with the distinct j: one heat solve each. With `surface_path`, the
// geodesics are that mesh's, each point of `mesh_path` (its faces ignored) standing for its
// nearest vertex of it: for a cloud sampled from a mesh. Throws gisym::Error.
Evaluation evaluate_maps(const std::string& mesh_path, const std::vector<std::string>& map_paths,
                         const std::string& truth_path, int max_pairs, const std::string& surface_path = "");
// The same on a mesh, maps and pairs in memory (the Python module's gisym.evaluate): V, F as
// read_mesh() gives them, maps[m] the images of the #V vertices (named map_names[m] in errors and
// in Evaluation::map_paths), all_pairs #P x 2. Throws gisym::Error (Input) naming the mesh, a
// map or the truth when it is invalid.
Evaluation evaluate_maps(const std::string& mesh_path, const Eigen::MatrixXd& V, Eigen::MatrixXi F,
                         std::vector<Eigen::VectorXi> maps, const std::vector<std::string>& map_names,
                         const std::string& truth_name, const Eigen::MatrixXi& all_pairs, int max_pairs);
// The same for the maps and pairs of a cloud's points P (#P x 3; maps[m] their images, pairs of
// them) measured on the geodesics of a mesh Vs, Fs it was sampled from, each point, image and
// true image by its nearest vertex (gisym eval --surface; Evaluation::cloud_path = cloud_name).
Evaluation evaluate_maps_on_surface(const std::string& cloud_name, const Eigen::MatrixXd& P, std::vector<Eigen::VectorXi> maps,
                                    const std::vector<std::string>& map_names, const std::string& truth_name,
                                    const Eigen::MatrixXi& all_pairs, int max_pairs, const std::string& surface_name,
                                    const Eigen::MatrixXd& Vs, Eigen::MatrixXi Fs);

}  // namespace gisym

// Stage 6b: refinement of a symmetry's point map in a growing spectral basis (ZoomOut-style:
// Melzi et al. 2019), beyond the paper's nearest-neighbour map of section 4.3.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "gisym/edge_graph.h"
#include "gisym/orientation_features.h"

namespace gisym {

// What each round's C is projected to: the nearest orthogonal matrix (an isometry's C is
// orthogonal), or the nearest symmetric orthogonal one (an involution's: T o T = id gives C^2 = I,
// and with C orthogonal, C = C^T).
enum class MapProjection { Orthogonal, Involution };

struct MapRefinementOptions {
  // The basis grows from this many eigenfunctions (few: the first, most stable ones fix the
  // map's coarse structure from a rough start; docs/method.md, "Defaults") ...
  int first = 4;
  // ... by this many per round, up to every column of the basis (docs/method.md, "Defaults").
  int step = 5;
  // The rounds run on this many (evenly strided) vertices; only the last one maps every vertex.
  int samples = 2000;
  // The map of every vertex is found in dozens of dimensions, where exact kd-tree search is slow:
  // its kd-tree's answers may be up to (1 + this) times farther than the nearest (0: exact),
  // before the descent along the edges (map_from_functional_map()). The rounds on the samples
  // are exact.
  double epsilon = 0.5;
  // The collapse stop: when a round's map fixes more than this share of the vertices `on` while
  // the map it started from fixed at most this share, the basis stops growing, and the last map
  // before that round gives C (in every function of the basis). 0: never stopped. A weakly
  // symmetric shape's map can slide to the identity as finer eigenfunctions join; so does a
  // partial symmetry's, which is how it is told apart; hence stopped only when asked.
  double collapse_stop = 0;
  // The identity stop: when a round's map fixes more than this share of the vertices `on`, the
  // refinement ends there as collapsed (RefinedMap::collapsed): a map that far gone ends as the
  // identity, and the rounds that remain are the most costly. 0: never stopped.
  double identity_stop = 0;
  // Orthogonal for the detection's rounds (docs/method.md, "Defaults"); the reported maps'
  // rounds take DetectOptions::final_projection.
  MapProjection projection = MapProjection::Orthogonal;
};

// The orientation term of a refinement: every nearest-neighbour search also compares the
// orientation features (their rows as the basis'), carried by the map as a reflection
// (sign -1: it reverses orientation) or a rotation (+1). From the start maps that the sign
// sequences give, the rounds alone may converge to either kind, whatever the start's signs.
struct Orientation {
  const OrientationFeatures* features = nullptr;  // none: orientation is not compared
  int sign = 0;
  // Whether rounds with the first k basis functions use it (C must cover the features' functions).
  bool active(int k) const { return features && sign != 0 && features->functions >= 2 && k >= features->functions; }
};

// A map refined on a set of vertices: image[r] is the image of vertex on[r] (one of `on`), and
// C (K x K) the functional map: Phi o T ~ Phi C, Phi the basis.
struct RefinedMap {
  Eigen::VectorXi image;
  Eigen::MatrixXd C;
  bool collapsed = false;  // stopped by options.identity_stop: image is then the identity, C = I
};

// The ZoomOut rounds on the vertices `on`, from the images `image` (image[r] = T(on[r]), any
// vertex). basis: #V x K eigenfunctions (ascending eigenvalues, A-orthonormal); A: vertex areas.
// Each round with the first k functions: C = Phi_k^T A (Phi_k o T) over `on` (the pull-back of
// functions by T), projected as options.projection says (orthogonal or symmetric orthogonal); then
// T(v) becomes the vertex u of `on` whose Phi_k(u) is nearest to Phi_k(v) C. The sign flips of the
// paper are C's diagonal; C also carries what they cannot: the rotations T makes inside repeated
// eigenspaces and the mixing of nearly repeated ones.
RefinedMap refine_map_on(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const std::vector<int>& on,
                         const Eigen::VectorXi& image, const MapRefinementOptions& options = {},
                         const Orientation& orientation = {});

// The map among the vertices `on` under the functional map C (k x k, k <= K): image[r] = the
// vertex u of `on` whose first k basis values are nearest to those of on[r] times C.
Eigen::VectorXi map_among(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const std::vector<int>& on,
                          const Orientation& orientation = {});

// The point map of every vertex under the functional map C (K x K): T(v) = a vertex u whose
// Phi(u) is nearest to Phi(v) C. First the 4 nearest among the vertices `starts` (a kd-tree, up
// to (1 + epsilon) times farther than the nearest), then from each downhill along the mesh's
// edges (`graph`: the one ring, then the two ring) while a vertex is nearer; the nearest of these
// local minima. With `starts` every vertex this is the kd-tree's answer or nearer; with a
// subsample, the exact nearest for 97% of the vertices on a 60k-vertex mesh, at a cost that
// grows with #V (a kd-tree among all vertices in dozens of dimensions grew 40x from 160k to
// 1.28M vertices). With `orientation`, the orientation features are compared too. With
// `initial` (#V), for a C close to that of a known good map, each vertex v descends from
// initial[v] and, when `starts` is not empty, from the start nearest to v's image (an exact
// search; epsilon is not used).
Eigen::VectorXi map_from_functional_map(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& C, const EdgeGraph& graph,
                                        const std::vector<int>& starts, double epsilon, const Orientation& orientation = {},
                                        const Eigen::VectorXi* initial = nullptr);

// A good self-map `map` (#V; map[v] = T(v)) of the mesh whose edges are `graph`, refined in a
// larger basis: the ZoomOut rounds (refine_map_on) on options.samples evenly strided vertices
// from the first options.first functions of `basis` up to all of them, then every vertex's image
// under the last round's C by descent from map[v] and from the sample nearest to that image (an
// exact search): from map[v] alone, a vertex whose old image lay in the wrong part stays in the
// local minimum there. With options.collapse_stop, from map[v] alone: a C stopped before the map
// collapses is trusted only near that map (docs/method.md, "Defaults"). Returns the refined map
// (#V).
Eigen::VectorXi refine_symmetry_map(const Eigen::MatrixXd& basis, const Eigen::VectorXd& A, const EdgeGraph& graph,
                                    const Eigen::VectorXi& map, const MapRefinementOptions& options = {},
                                    const Orientation& orientation = {});

}  // namespace gisym

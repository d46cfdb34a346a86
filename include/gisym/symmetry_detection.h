// Stage 5b: candidate sign sequences, their refinement and their ranking.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gisym/map_refinement.h"
#include "gisym/negative_eigenfunctions.h"
#include "gisym/sign_sequence.h"
#include "gisym/symmetry_group.h"

namespace gisym {

// Every field is an option of `gisym detect`; its default is defined here and nowhere else.
struct DetectionOptions {
  // Normalised E_i at or below which eigenfunction i is potentially negative (paper, 4.1).
  double negative_threshold = 0.25;
  // Normalised E_ij and E_ji both above this: i and j are coupled (paper, 4.2).
  double coupling_threshold = 0.25;
  // A candidate is a symmetry when its score E(S) / identity_energy(S) is at most this ...
  double max_score = 0.3;
  // ... and, refined, its retention (the share of each eigenfunction kept in its own eigenspace:
  // an isometry commutes with the Laplacian) is at least this (docs/method.md, "Defaults") ...
  double min_retention = 0.5;
  // ... and its geodesic distortion, mean |g(p,q) - g(Tp,Tq)| / sqrt(area), when measured, at
  // most this (docs/method.md, "Defaults") ...
  double max_distortion = 0.07;
  // ... or, without a distortion, its coordinate score (the median over its negated coordinates
  // of how well the map negates each) at most this.
  double max_coordinate_score = 0.09;
  // A refined symmetry's retention must be within this of the best eligible one's (else it is a
  // symmetry of a smooth part of the shape, not of the whole).
  double max_retention_gap = 0.2;
  // A map that fixes more than this share of the queries is a partial symmetry: an isometry other
  // than the identity fixes no open region.
  double max_fixed_share = 0.15;
  // Picked symmetries are reported in the order of their retention minus this times the share of
  // the queries in a region they leave in place (Candidate::fixed_region; docs/method.md, "Defaults").
  double fixed_share_penalty = 2;
  // Rank candidates by the normalised score (true) or, as the paper does, by the raw E(S).
  bool rank_by_score = true;
  // At most this many symmetries are reported.
  int max_symmetries = 4;
  // The first this many signature coordinates are searched exhaustively (2^n sequences) for
  // seeds, which sign refinement extends to all d coordinates; 0: no seeding.
  int seed_dims = 8;
  // How many of the best seeds are refined (docs/method.md, "Defaults").
  int seed_count = 12;
  // Sign refinement: at most this many rounds of "map from the signs, then signs from the map".
  int refine_iterations = 8;
  // Also rank all 2^d sequences on a subsample (section 4's exhaustive search; slow for d > 16).
  bool exhaustive = false;
  // Vertices in the exhaustive search's subsample.
  int exhaustive_samples = 400;
  // The best this many distinct candidates have their maps refined in the eigenbasis (ZoomOut
  // rounds on the queries) and are scored again; only refined candidates are then reported. 0,
  // or no eigenbasis: the paper's nearest-neighbour maps.
  int refine_candidates = 8;
  // The rounds of that refinement (its `samples` field is not used: they run on the queries).
  MapRefinementOptions refinement;
  // A refined map that passes the score and retention gates is refined again as a reflection,
  // comparing the orientation features of the first this many eigenfunctions
  // (orientation_features.h), and replaced by the result if that is eligible. Every refined map's
  // orientation is measured. 0: orientation neither compared nor measured.
  int orientation_functions = 6;
  // Each candidate is refined a second time, the rounds starting from this many eigenfunctions
  // instead of refinement.first (0: once only); the gates and the ranking choose (docs/method.md, "Defaults").
  int refine_restart = 10;
  // When no refined map passes the gates, every candidate is refined once more, stopped where its
  // map fixes this share of the samples (MapRefinementOptions::collapse_stop; docs/method.md, "Defaults"); 0: no second
  // pass.
  double rescue_collapse_stop = 0.15;
  // A refinement round whose map fixes more than this share of the samples ends the refinement:
  // the map is collapsing to the identity, and is scored as the identity, which no gate passes
  // (MapRefinementOptions::identity_stop; docs/method.md, "Defaults"); 0: refined to the end.
  double identity_stop = 0.95;
  // The symmetry group is closed under composition up to this many elements, the identity
  // included (120: the icosahedral group with its mirrors); 0 or 1: no group search, the
  // symmetries picked as the paper's.
  int max_group_order = 120;
};

// One candidate sign sequence and how it scored.
struct Candidate {
  SignSequence signs;
  std::string source;       // "paper-group", "paper-composition", "seed", "exhaustive" (+ "+refined")
  double energy = 0;        // E(S), area-weighted
  double identity = 0;      // identity_energy(S)
  double score = 1;         // energy / identity: 0 exact symmetry, ~1 no better than the identity
  double consistency = 0;   // mean over coordinates of S_i <phi_i, phi_i o T>: 1 when the map agrees
  double coordinate_score = 1;  // median over the negated coordinates i of
                                // sum_q w_q (s_i(q) + s_i(T q))^2 / sum_q w_q 4 s_i(q)^2
  double fixed = 0;         // share of the query vertices the map fixes (area-weighted)
  double fixed_region = -1; // reported refined symmetries, when several: the share of the queries
                            // in a region the map leaves in place (FixedRegion); -1: not measured
  double retention = 0;     // mean over the eigenbasis of the share of phi_k o T in phi_k's own
                            // eigenspace: 1 for an isometry (it commutes with the Laplacian)
  double distortion = -1;   // refined maps: geodesic distortion (see max_distortion); -1: not measured
  int orientation = 0;      // refined maps: -1 a reflection (reverses orientation), +1 a rotation
                            // (keeps it), the sign of orientation_measure; 0: not compared
  double orientation_measure = 0;  // correlation of the orientation features moved by the map
                                   // with their rotation-predicted values (-1 to 1)
  bool collapse_stopped = false;  // refined with the collapse stop (rescue_collapse_stop)
  bool kept = false;        // reported as a symmetry
  Eigen::VectorXi query_map;       // the images of the queries under the candidate's map
  Eigen::MatrixXd functional_map;  // refined candidates: C (K x K) of their map; else empty
};

// How far a reported symmetry passed each gate, as a share of the gate's threshold, named by its
// option: (threshold - value) / threshold for a max-, (value - threshold) / threshold for a min-
// gate (max-retention-gap: the retention against the best's less the gap); "next-candidate":
// how far its ranking value is ahead of the next candidate's, as a share of its own (negative
// where that candidate's is higher but it failed a gate). Below 0.1: a small change of the mesh
// (or another build's rounding) may change the answer.
using GateMargins = std::vector<std::pair<std::string, double>>;

struct DetectionResult {
  std::vector<EigenfunctionTest> eigenfunctions;
  std::vector<CouplingTest> couplings;
  std::vector<std::vector<int>> groups;
  std::vector<Candidate> candidates;   // distinct sequences, best score first
  std::vector<int> symmetries;         // indices into candidates of the kept ones, best first
  // The gates applied: refined maps' retention (min_retention), and then their distortion
  // (max_distortion) where it was measured, else the coordinate score (max_coordinate_score).
  bool refined = false, measured = false;
  std::vector<GateMargins> margins;    // per symmetry, in the order of `symmetries`
  // With a group search (max_group_order, and an agreement): every element found, of which
  // `symmetries` holds the first max_symmetries.
  SymmetryGroup group;
  bool group_searched = false;
  // ... and the candidates the sign sequences' steps picked, which `symmetries` lists first (each
  // part in the reported order); the others were found by the group search only.
  std::vector<int> sign_picks;
};

// The geodesic distortion of a map given on the queries (image[r] = T(queries[r])); see
// GeodesicDistortion, whose sample vertices must then be queries.
using QueryMapDistortion = std::function<double(const Eigen::VectorXi& image)>;
// The share of the queries in a region that a map given on them leaves in place; see FixedRegion.
using QueryMapFixedRegion = std::function<double(const Eigen::VectorXi& image)>;
// The share of the queries where two maps given on them agree within the radius, or with `wide`
// twice it (FixedRegion::agreement; the first map's images queries), on every stride-th query.
using QueryMapAgreement = std::function<double(const Eigen::VectorXi& a, const Eigen::VectorXi& b, int stride, bool wide)>;

// Runs sections 4.1 and 4.2 (negative eigenfunctions, coupling, groups), makes candidates from
// the groups, their compositions, low-dimensional seeds and (optionally) the exhaustive search,
// refines every candidate's signs against the map it induces, and ranks them by score. The best
// candidates' maps are then refined in the eigenbasis, their signs read back from the refined
// maps, and scored again: a partial symmetry's map collapses towards the identity there (it
// fixes much), a true symmetry's sharpens. When no refined map passes the gates, the
// refinement runs once more with its collapse stop (DetectionOptions::rescue_collapse_stop);
// the result then holds that pass's candidates.
// signature: #V x d; weights: per-vertex areas (sum 1); queries: the vertices the sums run over.
// eigenbasis (#V x K, A-orthonormal) and eigenvalues (K): non-constant eigenpairs, ascending,
// repeated ones included, for the map refinement and the retention check; empty to skip both.
// distortion: measures refined maps that pass the other gates, which are then gated by it
// (empty: by coordinate score); refined maps are ranked by retention, and the symmetries
// picked from them reported in the order of DetectionOptions::fixed_share_penalty.
// orientation: the orientation features at the rows of the eigenbasis; with them refined maps
// are pulled towards reflections (see DetectionOptions::orientation_functions).
// fixed_region: measures the picked refined symmetries when there are several, for their order
// (empty: the share of queries they fix stands in for it).
// agreement and seeds: the symmetry group's search (DetectionOptions::max_group_order): maps are
// told apart by where they send the queries (agreement), which a rotation's eigenfunctions in
// repeated eigenspaces do not show in the signature; seeds (images of the queries, as
// query_map) are start maps refined besides the candidates' (feature_seeds.h). Empty agreement:
// no group search.
DetectionResult detect_symmetries(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                                  const std::vector<int>& queries, const DetectionOptions& options,
                                  const Eigen::MatrixXd& eigenbasis = {}, const Eigen::VectorXd& eigenvalues = {},
                                  const QueryMapDistortion& distortion = {},
                                  const OrientationFeatures* orientation = nullptr,
                                  const QueryMapFixedRegion& fixed_region = {},
                                  const QueryMapAgreement& agreement = {},
                                  const std::vector<Eigen::VectorXi>& seeds = {});

// A deterministic subsample of at most `count` of the vertices 0..n-1 (evenly strided).
std::vector<int> sample_vertices(int n, int count);

}  // namespace gisym

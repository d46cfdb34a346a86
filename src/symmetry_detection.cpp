#include "gisym/symmetry_detection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <tuple>

#include "gisym/parallel.h"

namespace gisym {
namespace {

// `ahead` (how far a value is on the passing side of a threshold) as a share of `scale` (the
// threshold), or `ahead` itself where the threshold is 0.
double relative_margin(double ahead, double scale) { return scale > 0 ? ahead / scale : ahead; }

bool is_identity(const SignSequence& s) {
  return std::all_of(s.begin(), s.end(), [](int v) { return v > 0; });
}

SignSequence compose(const SignSequence& a, const SignSequence& b) {
  SignSequence c(a.size());
  for (size_t i = 0; i < a.size(); ++i) c[i] = a[i] * b[i];
  return c;
}

SignSequence from_mask(unsigned long mask, int d) {
  SignSequence s(static_cast<size_t>(d), 1);
  for (int i = 0; i < d; ++i)
    if (mask & (1ul << i)) s[static_cast<size_t>(i)] = -1;
  return s;
}

std::vector<int> subsample(const std::vector<int>& items, int count) {
  std::vector<int> out;
  for (const int k : sample_vertices(static_cast<int>(items.size()), count)) out.push_back(items[static_cast<size_t>(k)]);
  return out;
}

// The samples every score sums over: the signature (every vertex) and two query sets, all the
// queries (for scores) and a coarse subsample of them (for the many maps sign refinement needs).
struct QuerySamples {
  const Eigen::MatrixXd& s;
  const Eigen::VectorXd& w;
  const std::vector<int>& queries;
  std::vector<int> coarse_positions;  // positions in `queries` of ...
  std::vector<int> coarse;            // ... a subsample of the queries
  std::vector<int> rest_positions;    // positions in `queries` of the others

  QuerySamples(const Eigen::MatrixXd& s_, const Eigen::VectorXd& w_, const std::vector<int>& q_, int coarse_count)
      : s(s_), w(w_), queries(q_), coarse_positions(sample_vertices(static_cast<int>(q_.size()), coarse_count)),
        coarse(subsample(q_, coarse_count)) {
    std::vector<bool> in_coarse(queries.size(), false);
    for (const int r : coarse_positions) in_coarse[static_cast<size_t>(r)] = true;
    for (size_t r = 0; r < queries.size(); ++r)
      if (!in_coarse[r]) rest_positions.push_back(static_cast<int>(r));
  }

  // Per coordinate c, <s_c, s_c o T> / <s_c, s_c> over `on`: +1 if T keeps eigenfunction c,
  // -1 if it negates it, near 0 if it does neither.
  Eigen::VectorXd correlations(const Eigen::VectorXi& map, const std::vector<int>& on) const {
    Eigen::VectorXd num = Eigen::VectorXd::Zero(s.cols()), den = Eigen::VectorXd::Zero(s.cols());
    for (size_t r = 0; r < on.size(); ++r) {
      const int q = on[r], t = map[static_cast<Eigen::Index>(r)];
      num += w[q] * s.row(q).transpose().cwiseProduct(s.row(t).transpose());
      den += w[q] * s.row(q).transpose().cwiseAbs2();
    }
    return num.cwiseQuotient(den);
  }
  // The sign sequence a map reads as: - where it negates a coordinate (correlations over `on`).
  SignSequence signs_of(const Eigen::VectorXi& map, const std::vector<int>& on) const {
    const Eigen::VectorXd corr = correlations(map, on);
    SignSequence signs(static_cast<size_t>(s.cols()));
    for (size_t i = 0; i < signs.size(); ++i) signs[i] = corr[static_cast<Eigen::Index>(i)] < 0 ? -1 : 1;
    return signs;
  }
};

// Whether two candidates' maps nearly agree: their images differ, in signature space, by less
// than a fifth of how far either map moves the points (sequences that differ only in
// unreliable, small coordinates give the same symmetry twice).
bool same_map(const QuerySamples& q, const Candidate& a, const Candidate& b) {
  const Eigen::VectorXi& ta = a.query_map;
  const Eigen::VectorXi& tb = b.query_map;
  double between = 0, moved_a = 0, moved_b = 0;
  for (size_t r = 0; r < q.queries.size(); ++r) {
    const int v = q.queries[r];
    const Eigen::Index k = static_cast<Eigen::Index>(r);
    between += q.w[v] * (q.s.row(ta[k]) - q.s.row(tb[k])).squaredNorm();
    moved_a += q.w[v] * (q.s.row(ta[k]) - q.s.row(v)).squaredNorm();
    moved_b += q.w[v] * (q.s.row(tb[k]) - q.s.row(v)).squaredNorm();
  }
  return between < 0.2 * std::min(moved_a, moved_b);
}

// Whether two maps are one symmetry: they agree (images closer to each other, in signature
// space, than half of how far the first moves the point) on most of the queries' area. A map
// that agrees with a better one on most of the shape is a worse version of it (one limb mapped
// differently, say), not another symmetry; distinct symmetries agree only near fixed sets.
bool same_symmetry(const QuerySamples& q, const Candidate& a, const Candidate& b) {
  double agree = 0, total = 0;
  for (size_t r = 0; r < q.queries.size(); ++r) {
    const int v = q.queries[r];
    const Eigen::Index k = static_cast<Eigen::Index>(r);
    total += q.w[v];
    if ((q.s.row(a.query_map[k]) - q.s.row(b.query_map[k])).squaredNorm() <
        0.25 * (q.s.row(a.query_map[k]) - q.s.row(v)).squaredNorm())
      agree += q.w[v];
  }
  return agree > 0.5 * total;
}

// Section 3's scores of a map of the queries: E(S), the normalised score, the sign consistency,
// the fixed share, the retention and the coordinate score.
struct MapScores {
  const QuerySamples& q;
  const Eigen::MatrixXd& basis;
  const Eigen::VectorXd& basis_evals;

  // The scores of the map `map` (the images of the queries) read as the sequence `signs`.
  Candidate score(const SignSequence& signs, const std::string& source, const Eigen::VectorXi& map) const {
    const std::vector<int>& queries = q.queries;
    Candidate c;
    c.signs = signs;
    c.source = source;
    c.query_map = map;
    const RowMatrix signed_rows = signed_queries(q.s, queries, signs);
    c.energy = 0;
    for (size_t r = 0; r < queries.size(); ++r) {
      const Eigen::Index k = static_cast<Eigen::Index>(r);
      c.energy += q.w[queries[r]] * (signed_rows.row(k) - q.s.row(map[k])).squaredNorm();
    }
    c.identity = identity_energy(q.s, q.w, queries, signs);
    c.score = c.identity > 0 ? c.energy / c.identity : 1.0;
    const Eigen::VectorXd corr = q.correlations(map, queries);
    double agree = 0;
    for (size_t i = 0; i < signs.size(); ++i) agree += signs[i] * corr[static_cast<Eigen::Index>(i)];
    c.consistency = agree / static_cast<double>(signs.size());
    double fixed = 0, total = 0;
    for (size_t r = 0; r < queries.size(); ++r) {
      total += q.w[queries[r]];
      if (map[static_cast<Eigen::Index>(r)] == queries[r]) fixed += q.w[queries[r]];
    }
    c.fixed = fixed / total;
    c.retention = retention(map);
    c.coordinate_score = coordinate_score(signs, map);
    return c;
  }

  // C_jk = <phi_j, phi_k o T> over the queries; for each k, the share of column k's energy on
  // the j whose eigenvalue is within 10% of lambda_k; the mean over k.
  double retention(const Eigen::VectorXi& map) const {
    const Eigen::Index K = basis.cols();
    if (K == 0) return 0;
    const Eigen::VectorXd weights = q.w(q.queries);
    const Eigen::MatrixXd C = basis(q.queries, Eigen::all).transpose() * weights.asDiagonal() * basis(map, Eigen::all);
    double sum = 0;
    for (Eigen::Index k = 0; k < K; ++k) {
      double own = 0, all = 0;
      for (Eigen::Index j = 0; j < K; ++j) {
        const double c2 = C(j, k) * C(j, k);
        all += c2;
        if (std::abs(basis_evals[j] - basis_evals[k]) <= 0.1 * basis_evals[k]) own += c2;
      }
      sum += all > 0 ? own / all : 0;
    }
    return sum / static_cast<double>(K);
  }

  // The median, over the coordinates the signs negate, of |s_c + s_c o T|^2 / |2 s_c|^2: 0 where
  // T negates them exactly, 1 where it keeps them.
  double coordinate_score(const SignSequence& signs, const Eigen::VectorXi& map) const {
    std::vector<double> per;
    for (size_t i = 0; i < signs.size(); ++i) {
      if (signs[i] > 0) continue;
      double num = 0, den = 0;
      for (size_t r = 0; r < q.queries.size(); ++r) {
        const int v = q.queries[r];
        const double a = q.s(v, static_cast<Eigen::Index>(i)), b = q.s(map[static_cast<Eigen::Index>(r)], static_cast<Eigen::Index>(i));
        num += q.w[v] * (a + b) * (a + b);
        den += q.w[v] * 4 * a * a;
      }
      per.push_back(num / den);
    }
    std::sort(per.begin(), per.end());
    return per.empty() ? 1.0 : per[per.size() / 2];
  }
};

// Section 4's maps: the map each sign sequence induces on the queries (the nearest neighbour of
// the signed signature), and sign refinement. Found in two parts: on the coarse queries (all
// that sign refinement needs), and on the others when a score needs them all; sign refinement
// meets the same sequences again and again, and most end up scored.
class SignSequenceMaps {
 public:
  SignSequenceMaps(const QuerySamples& q, const MapScores& scores) : q_(q), scores_(scores), rows_(q.s) {}

  // The sequence's induced map, scored.
  Candidate evaluate(const SignSequence& signs, const std::string& source) const {
    return scores_.score(signs, source, induced_map(signs, true));
  }

  // Alternates "map from the signs" and "signs from the map" (on the coarse queries) until the
  // signs are a fixed point: an exact symmetry's sequence is one, and a sequence that is right on
  // the robust low coordinates pulls the others into place.
  SignSequence refine(SignSequence signs, int iterations) const {
    for (int it = 0; it < iterations; ++it) {
      const SignSequence next = q_.signs_of(induced_map(signs, false)(q_.coarse_positions), q_.coarse);
      if (next == signs || is_identity(next)) break;
      signs = next;
    }
    return signs;
  }

 private:
  struct InducedMap {
    Eigen::VectorXi image;  // image[r] = T(queries[r]), where found
    bool coarse = false, rest = false;
  };

  // The map the signs induce on the coarse queries (all: false) or on every query (true), as
  // images of the queries (positions in `queries`; only the coarse ones' are set when all is
  // false). Nearest neighbours exact: all pairs, faster than a kd-tree in d dimensions and for
  // the far-off queries of wrong sequences. Called from parallel tasks: the cache is locked
  // while it is read or written, not while a part is found (a part found twice is the same).
  Eigen::VectorXi induced_map(const SignSequence& signs, bool all) const {
    InducedMap m;
    {
      const std::lock_guard<std::mutex> lock(induced_mutex_);
      const auto cached = induced_.find(signs);
      if (cached != induced_.end()) m = cached->second;
    }
    if (m.image.size() == 0) m.image.setZero(static_cast<Eigen::Index>(q_.queries.size()));
    const auto find = [&](const std::vector<int>& positions) {
      std::vector<int> on;
      for (const int r : positions) on.push_back(q_.queries[static_cast<size_t>(r)]);
      Eigen::VectorXi nearest;
      Eigen::VectorXd d2;
      all_pairs_nearest(signed_queries(q_.s, on, signs), rows_, nearest, d2);
      m.image(positions) = nearest;
    };
    const bool found = !m.coarse || (all && !m.rest);
    if (!m.coarse) find(q_.coarse_positions), m.coarse = true;
    if (all && !m.rest) find(q_.rest_positions), m.rest = true;
    if (found) {
      const std::lock_guard<std::mutex> lock(induced_mutex_);
      InducedMap& stored = induced_[signs];
      if (!stored.coarse || (m.rest && !stored.rest)) stored = m;
    }
    return m.image;
  }

  const QuerySamples& q_;
  const MapScores& scores_;
  const RowMatrix rows_;  // the signature, row-major
  mutable std::mutex induced_mutex_;
  mutable std::map<SignSequence, InducedMap> induced_;
};

// A candidate's map refined in the eigenbasis (the functional map's rounds on the coarse
// queries, then every query mapped among the queries), scored as a functional map and, with
// orientation features, classified as a reflection or a rotation.
struct EigenbasisRefinement {
  const QuerySamples& q;
  const MapScores& scores;
  const OrientationFeatures* orientation;

  // The images of the coarse queries under the candidate's map: where its refinement starts.
  Eigen::VectorXi coarse_start(const Candidate& c) const {
    Eigen::VectorXi start(static_cast<Eigen::Index>(q.coarse.size()));
    for (size_t r = 0; r < q.coarse.size(); ++r) start[static_cast<Eigen::Index>(r)] = c.query_map[q.coarse_positions[r]];
    return start;
  }

  // The refined map, of orientation `sign` (-1 reverses, +1 preserves, 0 not compared), its
  // signs read back from the refined map.
  Candidate refined(const Candidate& c, const MapRefinementOptions& options, int sign) const {
    const Orientation oriented{orientation, sign};
    RefinedMap r = refine_map_on(scores.basis, q.w, q.coarse, coarse_start(c), options, oriented);
    r.image = r.collapsed ? Eigen::Map<const Eigen::VectorXi>(q.queries.data(), static_cast<Eigen::Index>(q.queries.size()))
                          : map_among(scores.basis, r.C, q.queries, oriented);
    Candidate out = scores.score(q.signs_of(r.image, q.queries), c.source + "+zoomout", r.image);
    out.score = functional_score(r.C, r.image);
    if (orientation) {
      out.orientation_measure = orientation_measure(r.C, r.image);
      out.orientation = out.orientation_measure < 0 ? -1 : 1;
    }
    out.functional_map = std::move(r.C);
    return out;
  }

  // How the map carries the orientation features, measured on the queries: the correlation of
  // g o T with g G(C, +1) (orientation_transform), -1 for a reflection, +1 for a rotation. The
  // refinement's orientation term only pulls towards its sign: a map the eigenfunctions fix
  // clearly (an egg's half-turn) stays what it is.
  double orientation_measure(const Eigen::MatrixXd& C, const Eigen::VectorXi& map) const {
    // One product for all the queries (a row times a matrix is a slow matrix-vector product).
    const Eigen::MatrixXd carried = orientation->values(q.queries, Eigen::all) * orientation_transform(C, orientation->functions, 1);
    double cross = 0, moved = 0, predicted = 0;
    for (size_t r = 0; r < q.queries.size(); ++r) {
      const int v = q.queries[r];
      const Eigen::Index k = static_cast<Eigen::Index>(r);
      const auto image = orientation->values.row(map[k]);
      cross += q.w[v] * image.dot(carried.row(k));
      moved += q.w[v] * image.squaredNorm();
      predicted += q.w[v] * carried.row(k).squaredNorm();
    }
    return moved > 0 && predicted > 0 ? cross / std::sqrt(moved * predicted) : 0.0;
  }

  // The paper's normalised score with the sign flips generalised to the functional map C:
  // sum_q w_q |Phi(q) C - Phi(T q)|^2 / sum_q w_q |Phi(q) C - Phi(q)|^2, each coordinate weighted by
  // 1 / lambda as in the signature. 0 for an exact symmetry, about 1 for a map no better than the
  // identity; unlike E(S), it does not penalise eigenfunctions that T mixes rather than negates.
  // A C within rounding of the identity (a map that collapsed to it) has no such ratio: 1.
  double functional_score(const Eigen::MatrixXd& C, const Eigen::VectorXi& map) const {
    const Eigen::MatrixXd& basis = scores.basis;
    const Eigen::ArrayXd inv = scores.basis_evals.array().inverse();
    const Eigen::MatrixXd moved = basis(q.queries, Eigen::all) * C;  // one product, as above
    double num = 0, den = 0, scale = 0;
    for (size_t r = 0; r < q.queries.size(); ++r) {
      const int v = q.queries[r];
      const Eigen::Index k = static_cast<Eigen::Index>(r);
      num += q.w[v] * ((moved.row(k) - basis.row(map[k])).array().square() * inv.transpose()).sum();
      den += q.w[v] * ((moved.row(k) - basis.row(v)).array().square() * inv.transpose()).sum();
      scale += q.w[v] * (basis.row(v).array().square() * inv.transpose()).sum();
    }
    return den > 1e-12 * scale ? num / den : 1.0;
  }
};

// Ranks every non-identity sign sequence over the first `dims` coordinates by score, the sums
// over `queries` and the neighbours among `points` (subsamples: this is a coarse screening),
// returning the best `count` extended with + to every coordinate.
std::vector<SignSequence> best_sequences(const Eigen::MatrixXd& s, const Eigen::VectorXd& w,
                                         const std::vector<int>& queries, const std::vector<int>& points, int dims,
                                         int count, bool by_score) {
  RowMatrix data(static_cast<Eigen::Index>(points.size()), dims);
  for (size_t r = 0; r < points.size(); ++r) data.row(static_cast<Eigen::Index>(r)) = s.row(points[r]).head(dims);
  const Eigen::MatrixXd head = s.leftCols(dims);
  std::vector<std::pair<double, unsigned long>> ranked((1ul << dims) - 1);
  parallel_tasks(static_cast<long>(ranked.size()), [&](long k) {  // each search too small to share
    const unsigned long mask = static_cast<unsigned long>(k) + 1;
    const SignSequence signs = from_mask(mask, dims);
    Eigen::VectorXi nearest;
    Eigen::VectorXd d2;
    all_pairs_nearest(signed_queries(head, queries, signs), data, nearest, d2);
    double e = 0;
    for (size_t r = 0; r < queries.size(); ++r) e += w[queries[r]] * d2[static_cast<Eigen::Index>(r)];
    const double id = identity_energy(head, w, queries, signs);
    ranked[static_cast<size_t>(k)] = {by_score ? e / id : e, mask};
  });
  std::stable_sort(ranked.begin(), ranked.end());
  std::vector<SignSequence> best;
  for (size_t k = 0; k < ranked.size() && static_cast<int>(k) < count; ++k) {
    SignSequence full(static_cast<size_t>(s.cols()), 1);
    const SignSequence part = from_mask(ranked[k].second, dims);
    std::copy(part.begin(), part.end(), full.begin());
    best.push_back(full);
  }
  return best;
}

// The candidate sign sequences, each scored once (the identity left out).
class CandidatePool {
 public:
  using Sequences = std::vector<std::pair<SignSequence, std::string>>;  // signs and source
  CandidatePool(const SignSequenceMaps& maps, int refine_iterations) : maps_(maps), refine_iterations_(refine_iterations) {}
  // Each of `sequences` and, after it, its sign refinement (SignSequenceMaps::refine; source
  // + "+refined"), in this order: a sequence met again keeps its first source. The refinements,
  // then the scores, are computed in parallel tasks.
  void add_refined(const Sequences& sequences) {
    Sequences all(2 * sequences.size());
    parallel_tasks(static_cast<long>(sequences.size()), [&](long k) {
      const auto& [signs, source] = sequences[static_cast<size_t>(k)];
      all[2 * k] = {signs, source};
      all[2 * k + 1] = {maps_.refine(signs, refine_iterations_), source + "+refined"};
    });
    std::vector<size_t> fresh;  // first occurrences of sequences not yet in the pool
    std::set<SignSequence> met;
    for (size_t k = 0; k < all.size(); ++k)
      if (!is_identity(all[k].first) && !pool_.count(all[k].first) && met.insert(all[k].first).second) fresh.push_back(k);
    std::vector<Candidate> scored(fresh.size());
    parallel_tasks(static_cast<long>(fresh.size()), [&](long j) {
      const auto& [signs, source] = all[fresh[static_cast<size_t>(j)]];
      scored[static_cast<size_t>(j)] = maps_.evaluate(signs, source);
    });
    for (size_t j = 0; j < fresh.size(); ++j) pool_.emplace(all[fresh[j]].first, std::move(scored[j]));
  }
  std::vector<Candidate> list() const {
    std::vector<Candidate> out;
    for (const auto& [signs, c] : pool_) out.push_back(c);
    return out;
  }

 private:
  const SignSequenceMaps& maps_;
  const int refine_iterations_;
  std::map<SignSequence, Candidate> pool_;
};

// Sections 4.1-4.2's candidates (a sequence per coupling group, the compositions of two groups),
// the seeds (the exhaustive search over the first few, most stable coordinates) and, when asked,
// section 4's exhaustive search over all 2^d sequences on a subsample; each with its sign refinement.
void add_candidates(CandidatePool& pool, const std::vector<std::vector<int>>& groups, const Eigen::MatrixXd& signature,
                    const Eigen::VectorXd& weights, const std::vector<int>& queries, const DetectionOptions& options) {
  const int d = static_cast<int>(signature.cols());
  CandidatePool::Sequences sequences;
  std::vector<SignSequence> group_sequences;
  for (const auto& g : groups) {
    SignSequence signs(static_cast<size_t>(d), 1);
    for (const int c : g) signs[static_cast<size_t>(c)] = -1;
    group_sequences.push_back(signs);
    sequences.emplace_back(signs, "paper-group");
  }
  for (size_t a = 0; a < group_sequences.size(); ++a)
    for (size_t b = a + 1; b < group_sequences.size(); ++b)
      sequences.emplace_back(compose(group_sequences[a], group_sequences[b]), "paper-composition");
  const int seed_dims = std::min(options.seed_dims, d);
  if (seed_dims > 0)
    for (const auto& signs : best_sequences(signature, weights, subsample(queries, 250), sample_vertices(static_cast<int>(signature.rows()), 2000), seed_dims, options.seed_count,
                                            options.rank_by_score))
      sequences.emplace_back(signs, "seed");
  if (options.exhaustive)
    for (const auto& signs : best_sequences(signature, weights, subsample(queries, options.exhaustive_samples),
                                            sample_vertices(static_cast<int>(signature.rows()), 4 * options.exhaustive_samples), d,
                                            options.seed_count, options.rank_by_score))
      sequences.emplace_back(signs, "exhaustive");
  pool.add_refined(sequences);
}

// The gates a candidate must pass to be a symmetry, and the ranking of candidates.
struct Gates {
  const DetectionOptions& options;
  bool refining;  // maps refined in the eigenbasis
  bool measured;  // ... and their geodesic distortion measured

  // The score and retention gates: a map close to commuting with the Laplacian, as an isometry does.
  bool commutes(const Candidate& c) const {
    if (c.score > options.max_score) return false;
    return !refining || (c.functional_map.size() > 0 && c.retention >= options.min_retention);
  }
  // Every gate but the last (distortion or coordinate score): only candidates that pass these
  // are worth a distortion, which costs shortest-path fields.
  bool passes_other_gates(const Candidate& c) const { return commutes(c) && c.fixed <= options.max_fixed_share; }
  bool eligible(const Candidate& c) const {
    if (!passes_other_gates(c)) return false;
    if (measured) return c.distortion >= 0 && c.distortion <= options.max_distortion;
    return c.coordinate_score <= options.max_coordinate_score;
  }
  // A candidate worth composing with others: a partial symmetry (one that fixes a region, say
  // swaps the arms only) composed with another (the legs only) can give the global one.
  bool composable(const Candidate& c) const { return c.score <= options.max_score && !is_identity(c.signs); }
  // Eligible candidates first. Refined maps: the highest retention first (the closest to
  // commuting with the Laplacian); their scores are near 0 for every good one, too close to tell
  // a symmetry of the whole shape from one of its smooth part. Not the lowest distortion: maps
  // that swap the arms but fix much of the rest can measure lower (docs/method.md, "Defaults").
  bool better(const Candidate& a, const Candidate& b) const {
    if (eligible(a) != eligible(b)) return eligible(a);
    const bool ra = a.functional_map.size() > 0, rb = b.functional_map.size() > 0;
    if (ra != rb) return ra;
    if (ra && a.retention != b.retention) return a.retention > b.retention;
    return options.rank_by_score ? a.score < b.score : a.energy < b.energy;
  }
  std::vector<Candidate> ranked(std::vector<Candidate> list) const {
    std::stable_sort(list.begin(), list.end(), [&](const Candidate& a, const Candidate& b) { return better(a, b); });
    return list;
  }
  // The key the picked symmetries are reported in: refined ones by retention less the
  // fixed-share penalty (DetectionOptions::fixed_share_penalty), unrefined ones by score.
  double report_key(const Candidate& c) const {
    if (!refining) return -c.score;
    return c.retention - options.fixed_share_penalty * (c.fixed_region >= 0 ? c.fixed_region : c.fixed);
  }
};

// The first `count` candidates of `list` (ranked) whose maps differ from every earlier one's
// (same_map; with `symmetries`, same_symmetry), and that pass `filter`.
template <typename Filter>
std::vector<int> distinct(const QuerySamples& samples, const std::vector<Candidate>& list, int count, Filter filter,
                          bool symmetries = false) {
  std::vector<int> picked;
  for (size_t k = 0; k < list.size() && static_cast<int>(picked.size()) < count; ++k) {
    if (!filter(list[k])) continue;
    bool repeat = false;
    for (const int p : picked) {
      const Candidate& earlier = list[static_cast<size_t>(p)];
      repeat = repeat || (symmetries ? same_symmetry(samples, earlier, list[k]) : same_map(samples, earlier, list[k]));
    }
    if (!repeat) picked.push_back(static_cast<int>(k));
  }
  return picked;
}

// The candidates' maps refined in the eigenbasis, each from each first round
// (refinement.first, then DetectionOptions::refine_restart), remembered by first round and start
// map: sequences that induce the same start map (compositions often do) are refined once.
class CandidateRefinement {
 public:
  CandidateRefinement(const EigenbasisRefinement& eigenbasis, const Gates& gates, const QueryMapDistortion& distortion)
      : eigenbasis_(eigenbasis), gates_(gates), distortion_(distortion) {}

  void clear() {
    refined.clear();
    done_.clear();
  }
  // Appends each candidate's refined maps to `refined`, in order; the refinements not done before
  // run in parallel (tasks of uneven cost: some are refined twice, below).
  void refine(const std::vector<Candidate>& candidates, const MapRefinementOptions& refinement) {
    std::vector<int> starts{refinement.first};
    const int restart = gates_.options.refine_restart;
    if (restart > 0 && restart != refinement.first) starts.push_back(restart);
    std::vector<Key> keys;  // per candidate and start
    std::vector<std::pair<Key, const Candidate*>> new_refinements;
    for (const Candidate& c : candidates) {
      const Eigen::VectorXi start = eigenbasis_.coarse_start(c);
      const std::vector<int> start_map(start.data(), start.data() + start.size());
      for (const int first : starts) {
        Key key(first, c.orientation, start_map);
        const bool queued = std::any_of(new_refinements.begin(), new_refinements.end(),
                                        [&](const auto& job) { return job.first == key; });
        if (!queued && !done_.count(key)) new_refinements.emplace_back(key, &c);
        keys.push_back(std::move(key));
      }
    }
    std::vector<Candidate> done(new_refinements.size());
    parallel_tasks(static_cast<long>(new_refinements.size()), [&](long j) {
      const auto& [key, candidate] = new_refinements[static_cast<size_t>(j)];
      done[static_cast<size_t>(j)] = refined_from(*candidate, refinement, std::get<0>(key));
    });
    for (size_t j = 0; j < done.size(); ++j) done_.emplace(new_refinements[j].first, std::move(done[j]));
    for (size_t k = 0; k < keys.size(); ++k) {
      refined.push_back(done_.at(keys[k]));
      refined.back().source = candidates[k / starts.size()].source + refined.back().source;
    }
  }

  std::vector<Candidate> refined;  // in the order refine() appended them

 private:
  using Key = std::tuple<int, int, std::vector<int>>;  // first round, orientation, start map

  // A refined map, its distortion measured if it passes the other gates.
  Candidate measure(Candidate r) const {
    if (gates_.measured && gates_.passes_other_gates(r)) r.distortion = distortion_(r.query_map);
    return r;
  }
  // One candidate refined from `first` functions. A map that commutes with the Laplacian is
  // refined again from its own map, with the orientation features as a reflection carries them,
  // and replaced by the result if that is an eligible reflection: such a map may still fix much
  // of the shape or distort it (a mixture of the mirror with a half-turn of the torso, or with
  // the identity on a region), and the term pulls the mirror out of it. Only from such maps: from
  // every refined map, a shape with no symmetry got a reflection that passes every gate. Not
  // from a candidate known to keep orientation (orientation +1: a composition of two reflections
  // in the group's search), which would become another element.
  Candidate refined_from(const Candidate& candidate, const MapRefinementOptions& refinement, int first) const {
    Candidate unnamed = candidate;
    unnamed.source.clear();
    MapRefinementOptions rounds = refinement;
    rounds.first = first;
    rounds.identity_stop = gates_.options.identity_stop;
    Candidate r = measure(eigenbasis_.refined(unnamed, rounds, 0));
    r.collapse_stopped = rounds.collapse_stop > 0;
    if (eigenbasis_.orientation && candidate.orientation <= 0 && gates_.commutes(r)) {
      Candidate pulled = measure(eigenbasis_.refined(r, rounds, -1));
      pulled.collapse_stopped = r.collapse_stopped;
      if (gates_.eligible(pulled) && pulled.orientation < 0) r = std::move(pulled);
    }
    return r;
  }

  const EigenbasisRefinement& eigenbasis_;
  const Gates& gates_;
  const QueryMapDistortion& distortion_;
  std::map<Key, Candidate> done_;
};

// The retention the max_retention_gap counts from: the first ranked candidate's.
double best_retention(const DetectionResult& result, const Gates& gates) {
  return gates.refining && !result.candidates.empty() ? result.candidates.front().retention : 0.0;
}

// The best distinct candidates refined, the compositions of the good ones (the paper's Female:
// left-right, front-back and their composition; those of partial ones may be symmetries too),
// then the symmetries picked into `result`: refined ones within max_retention_gap of the first's
// retention only, left out before the max_symmetries are picked, not after, so that they take no
// place.
void refine_compose_pick(CandidatePool& pool, CandidateRefinement& refinement, const SignSequenceMaps& maps,
                         const QuerySamples& samples, const Gates& gates,
                         const MapRefinementOptions& rounds, DetectionResult& result) {
  const DetectionOptions& options = gates.options;
  refinement.clear();
  if (gates.refining) {
    const std::vector<Candidate> list = gates.ranked(pool.list());
    std::vector<Candidate> distinct_best;
    for (const int k : distinct(samples, list, options.refine_candidates, [](const Candidate&) { return true; }))
      distinct_best.push_back(list[static_cast<size_t>(k)]);
    refinement.refine(distinct_best, rounds);
  }
  auto current = [&]() { return gates.ranked(gates.refining ? refinement.refined : pool.list()); };
  const std::vector<Candidate> list = current();
  std::vector<SignSequence> good;
  for (const int p : distinct(samples, list, options.max_symmetries, [&](const Candidate& c) { return gates.composable(c); }))
    good.push_back(list[static_cast<size_t>(p)].signs);
  std::vector<Candidate> compositions;
  CandidatePool::Sequences pool_compositions;  // unrefined maps: compositions join the pool
  for (size_t a = 0; a < good.size(); ++a)
    for (size_t b = a + 1; b < good.size(); ++b) {
      const SignSequence signs = compose(good[a], good[b]);
      if (is_identity(signs)) continue;
      if (!gates.refining) pool_compositions.emplace_back(signs, "composition");
      else compositions.push_back(maps.evaluate(signs, "composition"));
    }
  pool.add_refined(pool_compositions);
  if (gates.refining) refinement.refine(compositions, rounds);
  result.candidates = current();
  const double best = best_retention(result, gates);
  result.symmetries = distinct(samples, result.candidates, options.max_symmetries, [&](const Candidate& c) {
    return gates.eligible(c) && (!gates.refining || c.retention >= best - options.max_retention_gap);
  }, true);
}

// Two maps are one element of the group where they agree within this many agreement radii on at
// least this share of the queries' area (QueryMapAgreement); a map is the identity where it
// agrees with it so. Distinct elements agree on at most a third, two maps of one on nine tenths
// (docs/method.md, "The symmetry group").
constexpr bool wide_agreement = true;  // within twice the radius
constexpr double same_element = 0.5;
// A reflection fixes a curve: it moves a band of the queries (this share at least) by less than
// the agreement's radius; a rotation moves only the queries near its poles so little.
constexpr double fixed_curve_share = 0.03;

// The symmetry group (symmetry_group.h). Its elements: the eligible refined candidates within the
// retention gap of the best, the maps refined from the seeds and from the compositions of the
// elements found, each kept when it passes the gates and agrees with no element found before (nor
// with the identity); then elements left out until the rest is closed under composition and each
// has a finite order (a symmetry of a compact shape has one).
class GroupSearch {
 public:
  GroupSearch(const QuerySamples& q, const MapScores& scores, const Gates& gates, CandidateRefinement& refinement,
              const MapRefinementOptions& rounds, const QueryMapAgreement& agreement)
      : q_(q), scores_(scores), gates_(gates), refinement_(refinement), rounds_(rounds), agreement_(agreement),
        position_(static_cast<size_t>(q.s.rows()), -1),
        identity_(Eigen::Map<const Eigen::VectorXi>(q.queries.data(), static_cast<Eigen::Index>(q.queries.size()))) {
    for (size_t r = 0; r < q.queries.size(); ++r) position_[static_cast<size_t>(q.queries[r])] = static_cast<int>(r);
  }

  struct Element {
    Candidate map;
    int candidate = -1;   // its index among the candidates it came from; -1: found here
    bool strong = false;  // the best symmetry picked before, a seed's map, or a composition of two strong ones
  };
  // The elements found from `candidates` (ranked; those at `picked`, the symmetries picked
  // before, first) and `seeds`, in the order found.
  std::vector<Element> elements(const std::vector<Candidate>& candidates, const std::vector<int>& picked,
                                const std::vector<Eigen::VectorXi>& seeds) {
    const int most = std::max(gates_.options.max_group_order - 1, 0);
    // The seeds, those that agree with an earlier one or with the identity left out.
    std::vector<Candidate> starts;
    for (const Eigen::VectorXi& seed : seeds) {
      if (agreement_(identity_, seed, 1, wide_agreement) >= same_element ||
          std::any_of(starts.begin(), starts.end(), [&](const Candidate& c) {
            return agreement_(c.query_map, seed, 1, wide_agreement) >= same_element;
          }))
        continue;
      starts.push_back(scores_.score(q_.signs_of(seed, q_.queries), "feature", seed));
    }
    const std::vector<Candidate> from_seeds = refined(starts);
    // The retention gap counts from the best eligible map's.
    for (const auto* list : {&candidates, &from_seeds})
      for (const Candidate& c : *list)
        if (c.functional_map.size() > 0 && gates_.eligible(c)) lowest_retention_ = std::max(lowest_retention_, c.retention);
    lowest_retention_ -= gates_.options.max_retention_gap;
    // The symmetries picked before passed the gates and their own retention gap; the first is
    // the paper's answer.
    for (const int k : picked)
      if (match(candidates[static_cast<size_t>(k)].query_map) == -2)
        elements_.push_back({candidates[static_cast<size_t>(k)], k, k == picked.front()});
    for (size_t k = 0; k < candidates.size(); ++k) consider(candidates[k], most, static_cast<int>(k));
    for (const Candidate& c : from_seeds) consider(c, most, -1, true);
    // Compositions: each round composes the pairs with an element found in the last one.
    for (size_t old = 0; static_cast<int>(elements_.size()) < most;) {
      const size_t n = elements_.size();
      std::vector<Candidate> products;
      std::vector<bool> strong_products;
      for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) {
          if (std::max(i, j) < old) continue;
          const Eigen::VectorXi p = compose(elements_[i].map.query_map, elements_[j].map.query_map);
          if (match(p) != -2) continue;
          const bool repeat = std::any_of(products.begin(), products.end(), [&](const Candidate& c) {
            return agreement_(c.query_map, p, 1, wide_agreement) >= same_element;
          });
          if (repeat) continue;
          products.push_back(scores_.score(q_.signs_of(p, q_.queries), "group-composition", p));
          products.back().orientation = elements_[i].map.orientation * elements_[j].map.orientation;
          strong_products.push_back(elements_[i].strong && elements_[j].strong);
        }
      old = n;
      if (products.empty()) break;
      // A product refined into another map (one that does not agree with it) is not that product.
      const std::vector<Candidate> refined_products = refined(products);
      for (size_t k = 0; k < refined_products.size(); ++k)
        if (agreement_(products[k].query_map, refined_products[k].query_map, 1, wide_agreement) >= same_element)
          consider(refined_products[k], most, -1, strong_products[k]);
      if (elements_.size() == n) break;
    }
    std::vector<Element> kept = std::move(elements_);
    // A composition of two symmetries is one, and reverses orientation when just one of them
    // does: while some composition is none of the elements, or of the other orientation, one
    // element in such a composition is left out: a weak one before a strong one (the paper's
    // answer, the seeds' maps and their compositions: the others are often mixtures of a
    // symmetry with the identity on a region or a half-turn of a torso, which compose with each
    // other), then the one in the most such compositions, then the last in the reported order
    // (Gates::report_key). Then the elements whose powers never reach the identity.
    for (;;) {
      std::vector<const Candidate*> maps;
      for (const Element& e : kept) maps.push_back(&e.map);
      const SymmetryGroup g = group(maps);
      std::vector<int> missing(kept.size(), 0);
      const auto orientation = [&](int k) { return k == -1 ? 1 : g.orientation[static_cast<size_t>(k)]; };
      for (size_t i = 0; i < kept.size(); ++i)
        for (size_t j = 0; j < kept.size(); ++j) {
          const int k = g.product[i][j];
          if (k == -2 || orientation(k) != g.orientation[i] * g.orientation[j]) ++missing[i], ++missing[j];
        }
      const auto worse = [&](size_t i, size_t j) {  // whether element i is left out before j
        if (kept[i].strong != kept[j].strong) return !kept[i].strong;
        if (missing[i] != missing[j]) return missing[i] > missing[j];
        return gates_.report_key(kept[i].map) < gates_.report_key(kept[j].map);
      };
      size_t worst = kept.size();
      for (size_t i = 0; i < kept.size(); ++i)
        if (missing[i] > 0 && (worst == kept.size() || worse(i, worst))) worst = i;
      if (worst < kept.size()) {
        kept.erase(kept.begin() + static_cast<long>(worst));
        continue;
      }
      std::vector<Element> ordered;
      for (size_t i = 0; i < kept.size(); ++i)
        if (g.orders[i] > 0) ordered.push_back(kept[i]);
      if (ordered.size() == kept.size()) break;
      kept = std::move(ordered);
    }
    return kept;
  }

  // The group of `elements` (in that order): products, orders, name.
  SymmetryGroup group(const std::vector<const Candidate*>& elements) const {
    SymmetryGroup g;
    const size_t n = elements.size();
    g.product.assign(n, std::vector<int>(n, -2));
    g.match.assign(n, std::vector<double>(n, 0.0));
    for (size_t i = 0; i < n; ++i) {
      g.orientation.push_back(elements[i]->orientation < 0 ? -1 : 1);
      g.fixes_curve.push_back(agreement_(identity_, elements[i]->query_map, 1, false) >= fixed_curve_share);
      for (size_t j = 0; j < n; ++j)
        g.product[i][j] = match(compose(elements[i]->query_map, elements[j]->query_map), n,
                                [&](size_t e) -> const Eigen::VectorXi& { return elements[e]->query_map; }, &g.match[i][j]);
    }
    classify_group(g);
    return g;
  }

 private:
  // Adds c to the elements when it is one (candidate: its index, or -1).
  void consider(const Candidate& c, int most, int candidate = -1, bool strong = false) {
    if (static_cast<int>(elements_.size()) >= most || c.functional_map.size() == 0 || !gates_.eligible(c) ||
        c.retention < lowest_retention_)
      return;
    for (Eigen::Index r = 0; r < c.query_map.size(); ++r)
      if (position_[static_cast<size_t>(c.query_map[r])] < 0) return;
    if (match(c.query_map) == -2) elements_.push_back({c, candidate, strong});
  }
  // Each candidate's refinements (one per first round), the better by the gates' ranking.
  std::vector<Candidate> refined(const std::vector<Candidate>& starts) {
    const size_t before = refinement_.refined.size();
    refinement_.refine(starts, rounds_);
    const size_t per = starts.empty() ? 0 : (refinement_.refined.size() - before) / starts.size();
    std::vector<Candidate> out;
    for (size_t k = 0; k < starts.size() && per > 0; ++k) {
      const Candidate* best = &refinement_.refined[before + k * per];
      for (size_t j = 1; j < per; ++j) {
        const Candidate& c = refinement_.refined[before + k * per + j];
        if (gates_.better(c, *best)) best = &c;
      }
      out.push_back(*best);
    }
    return out;
  }
  // (a o b) on the queries; b's images are queries.
  Eigen::VectorXi compose(const Eigen::VectorXi& a, const Eigen::VectorXi& b) const {
    Eigen::VectorXi out(b.size());
    for (Eigen::Index r = 0; r < b.size(); ++r) out[r] = a[position_[static_cast<size_t>(b[r])]];
    return out;
  }
  int match(const Eigen::VectorXi& map) const {
    return match(map, elements_.size(), [&](size_t e) -> const Eigen::VectorXi& { return elements_[e].map.query_map; }, nullptr);
  }
  // The element e < count, its map map_of(e), that `map` is (-1: the identity; -2: none), and
  // how well they agree.
  template <typename MapOf>
  int match(const Eigen::VectorXi& map, size_t count, const MapOf& map_of, double* share) const {
    const double identity = agreement_(identity_, map, 1, wide_agreement);
    if (share) *share = identity;
    if (identity >= same_element) return -1;
    // The element that agrees best on a few queries, then checked on all.
    int best = -2;
    double best_quick = 0;
    for (size_t e = 0; e < count; ++e) {
      const double quick = agreement_(map_of(e), map, 8, wide_agreement);
      if (quick > best_quick) best_quick = quick, best = static_cast<int>(e);
    }
    if (best < 0) return -2;
    const double agree = agreement_(map_of(static_cast<size_t>(best)), map, 1, wide_agreement);
    if (share) *share = std::max(identity, agree);
    return agree >= same_element ? best : -2;
  }

  const QuerySamples& q_;
  const MapScores& scores_;
  const Gates& gates_;
  CandidateRefinement& refinement_;
  const MapRefinementOptions& rounds_;
  const QueryMapAgreement& agreement_;
  std::vector<int> position_;  // per point, its position among the queries (-1: not one)
  Eigen::VectorXi identity_;   // the identity's map of the queries
  std::vector<Element> elements_;
  double lowest_retention_ = 0;  // of an element: the best eligible map's less the retention gap
};

// How close each reported symmetry came to the gates it passed, and to the next candidate: the
// one reported after it, else the best one not reported that is another symmetry than every
// reported one.
std::vector<GateMargins> gate_margins(const DetectionResult& result, const QuerySamples& samples, const Gates& gates) {
  const DetectionOptions& options = gates.options;
  int runner_up = -1;
  for (size_t k = 0; k < result.candidates.size() && runner_up < 0 && !result.symmetries.empty(); ++k) {
    const Candidate& c = result.candidates[k];
    bool other = !c.kept && !is_identity(c.signs);
    for (const int s : result.symmetries) other = other && !same_symmetry(samples, result.candidates[static_cast<size_t>(s)], c);
    if (other) runner_up = static_cast<int>(k);
  }
  const auto key = [&](int k) { return gates.report_key(result.candidates[static_cast<size_t>(k)]); };
  std::vector<GateMargins> margins;
  for (size_t r = 0; r < result.symmetries.size(); ++r) {
    const int k = result.symmetries[r];
    const Candidate& c = result.candidates[static_cast<size_t>(k)];
    GateMargins m;
    m.emplace_back("max-score", relative_margin(options.max_score - c.score, options.max_score));
    m.emplace_back("max-fixed-share", relative_margin(options.max_fixed_share - c.fixed, options.max_fixed_share));
    if (gates.refining) {
      m.emplace_back("min-retention", relative_margin(c.retention - options.min_retention, options.min_retention));
      const double lowest = best_retention(result, gates) - options.max_retention_gap;
      m.emplace_back("max-retention-gap", relative_margin(c.retention - lowest, lowest));
    }
    if (gates.measured) m.emplace_back("max-distortion", relative_margin(options.max_distortion - c.distortion, options.max_distortion));
    else m.emplace_back("max-coordinate-score", relative_margin(options.max_coordinate_score - c.coordinate_score,
                                                                options.max_coordinate_score));
    const int next = r + 1 < result.symmetries.size() ? result.symmetries[r + 1] : runner_up;
    if (next >= 0) m.emplace_back("next-candidate", relative_margin(key(k) - key(next), std::abs(key(k))));
    margins.push_back(std::move(m));
  }
  return margins;
}

}  // namespace

std::vector<int> sample_vertices(int n, int count) {
  std::vector<int> out;
  if (count >= n) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (int k = 0; k < count; ++k) out.push_back(static_cast<int>((static_cast<long long>(k) * n) / count));
  return out;
}

DetectionResult detect_symmetries(const Eigen::MatrixXd& signature, const Eigen::VectorXd& weights,
                                  const std::vector<int>& queries, const DetectionOptions& options,
                                  const Eigen::MatrixXd& eigenbasis, const Eigen::VectorXd& eigenvalues,
                                  const QueryMapDistortion& distortion, const OrientationFeatures* orientation,
                                  const QueryMapFixedRegion& fixed_region, const QueryMapAgreement& agreement,
                                  const std::vector<Eigen::VectorXi>& seeds) {
  DetectionResult result;
  if (orientation && orientation->functions < 2) orientation = nullptr;
  const QuerySamples samples(signature, weights, queries, 1000);
  const MapScores scores{samples, eigenbasis, eigenvalues};
  const SignSequenceMaps maps(samples, scores);

  // Sections 4.1 and 4.2 (on the coarse queries): potentially negative eigenfunctions, coupling, groups.
  result.eigenfunctions = negative_eigenfunctions(signature, weights, samples.coarse, options.negative_threshold);
  std::vector<int> negative;
  for (const auto& t : result.eigenfunctions)
    if (t.negative) negative.push_back(t.coordinate);
  result.couplings =
      couple_eigenfunctions(signature, weights, samples.coarse, negative, options.coupling_threshold);
  result.groups = coupling_groups(negative, result.couplings);

  // The candidates.
  CandidatePool pool(maps, options.refine_iterations);
  add_candidates(pool, result.groups, signature, weights, queries, options);

  // Their maps refined, gated and picked.
  const bool refining = options.refine_candidates > 0 && eigenbasis.cols() > 0;
  const Gates gates{options, refining, refining && static_cast<bool>(distortion)};
  result.refined = gates.refining;
  result.measured = gates.measured;
  const EigenbasisRefinement eigenbasis_refinement{samples, scores, orientation};
  CandidateRefinement refinement(eigenbasis_refinement, gates, distortion);
  refine_compose_pick(pool, refinement, maps, samples, gates, options.refinement, result);
  // Nothing passed: once more, the refinement's basis growing only until a map starts to
  // collapse to the identity (DetectionOptions::rescue_collapse_stop).
  if (refining && result.symmetries.empty() && options.rescue_collapse_stop > 0) {
    MapRefinementOptions stopped = options.refinement;
    stopped.collapse_stop = options.rescue_collapse_stop;
    refine_compose_pick(pool, refinement, maps, samples, gates, stopped, result);
  }

  // The symmetry group: every element found becomes a symmetry, of which max_symmetries are kept
  // below, after their ordering: those picked above first (the paper's symmetries keep their
  // places), then the others.
  std::set<int> picked_first;
  const bool group_search = refining && agreement && options.max_group_order > 1;
  std::unique_ptr<GroupSearch> group;
  if (group_search) {
    // The paper's answer first: the picked symmetry first in the reported order (below).
    std::vector<int> picked = result.symmetries;
    if (fixed_region && picked.size() > 1)
      for (const int k : picked) {
        Candidate& c = result.candidates[static_cast<size_t>(k)];
        c.fixed_region = fixed_region(c.query_map);
      }
    const auto key = [&](int k) { return gates.report_key(result.candidates[static_cast<size_t>(k)]); };
    std::stable_sort(picked.begin(), picked.end(), [&](int a, int b) { return key(a) > key(b); });
    group = std::make_unique<GroupSearch>(samples, scores, gates, refinement, options.refinement, agreement);
    std::vector<GroupSearch::Element> elements = group->elements(result.candidates, picked, seeds);
    picked_first.insert(result.symmetries.begin(), result.symmetries.end());
    result.sign_picks = result.symmetries;
    result.symmetries.clear();
    for (GroupSearch::Element& e : elements) {
      result.symmetries.push_back(e.candidate >= 0 ? e.candidate : static_cast<int>(result.candidates.size()));
      if (e.candidate < 0) result.candidates.push_back(std::move(e.map));
    }
    result.group_searched = true;
  }
  // The picked symmetries in their reported order (Gates::report_key). Only their order: which
  // candidates are refined, composed and picked stays with retention alone (docs/method.md,
  // "Defaults").
  if (refining) {
    if (fixed_region && result.symmetries.size() > 1)
      for (const int k : result.symmetries) {
        Candidate& c = result.candidates[static_cast<size_t>(k)];
        c.fixed_region = fixed_region(c.query_map);
      }
    const auto key = [&](int k) { return gates.report_key(result.candidates[static_cast<size_t>(k)]); };
    std::stable_sort(result.symmetries.begin(), result.symmetries.end(), [&](int a, int b) {
      const bool first_a = picked_first.count(a) > 0, first_b = picked_first.count(b) > 0;
      return first_a != first_b ? first_a : key(a) > key(b);
    });
  }
  if (group) {
    std::vector<const Candidate*> ordered;
    for (const int k : result.symmetries) ordered.push_back(&result.candidates[static_cast<size_t>(k)]);
    result.group = group->group(ordered);
    result.group.elements = result.symmetries;
    if (static_cast<int>(result.symmetries.size()) > options.max_symmetries) result.symmetries.resize(static_cast<size_t>(options.max_symmetries));
  }
  for (const int k : result.symmetries) result.candidates[static_cast<size_t>(k)].kept = true;
  // A fixed region is reported for the symmetries reported among several only (the group search
  // measured the symmetries picked before it).
  for (Candidate& c : result.candidates)
    if (!c.kept || result.symmetries.size() < 2) c.fixed_region = -1;
  result.margins = gate_margins(result, samples, gates);
  if (refining)  // the unrefined pool too, for the report
    for (const Candidate& c : gates.ranked(pool.list())) result.candidates.push_back(c);
  return result;
}

}  // namespace gisym

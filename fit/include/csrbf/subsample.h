// Prioritized point subsampling (Kitago & Gopi 2006 §4, eq. 9, §4.1).
//
// Every point p_i carries the removal cost
//
//   c_i = N_i * S_i / K_i,   S_i = sum_j phi(|p_j - p_i| / sigma),
//   N_i = #{ j : |p_j - p_i| < sigma },   K_i = epsilon + max(|k1|, |k2|)_i,
//
// over the points still present, phi the Wendland C2 (1-r)^4 (4r+1); both sums
// include the point itself. The point with the largest c is removed; only its
// neighbours within sigma change, and they change incrementally (N_j -= 1,
// S_j -= phi(|p_j - p_m| / sigma)), nothing is recomputed from scratch. Costs
// therefore only fall, and so does the cost of each successive removal.
//
// Arithmetic: S_i is an exact 64-bit integer in units of 2^-k, k = 62 -
// bit_width(n) (46 on the bunny, 30 at 2^32 points): each term is
// q(r) = (int64) (phi(r) * 2^k + 0.5) (phi evaluated in double as
// KernelValue does, with r = sqrt(|p_j - p_i|^2) * (1 / sigma)), so
// 0 <= q <= 2^k, and S_i <= N_i * 2^k <= n * 2^k < 2^62: no overflow, no
// fallback. Integer sums do not depend on the order of their terms, and a
// removal subtracts exactly the q it added, so after any removals S_i equals
// its recomputation from scratch over the live points, bit for bit (double
// sums drifted in the last places). The cost is then, in double,
// c_i = N_i * (S_i * 2^-k) / K_i. Rounding phi to 2^-k moves S_i by at most
// N_i * 2^-(k+1) (S_i >= 1: below 1e-12 relative on the bunny); the removal
// order and kept set on the bunny are those of the double sums at all eight
// settings compared (subsample_bench --order-hash's and more), only cost
// bits in the last places differ.
//
// Nesting: for a fixed alpha (or sigma) and epsilon the run is deterministic
// (ties in c break towards the smaller input index), so the result at a smaller target is the result at a larger target continued:
// every kept set is a subset of the kept set at every larger target. The
// removal order, reversed, is a strictly nested level-of-detail sequence: the
// kept points, then removal_order.back(), then the one before, ...
//
// Module csrbf_fit_subsample (encoder side). Scale-invariant: sigma comes from
// RecommendedSupportSize (support_size.h) and epsilon is relative to the
// median curvature, so scaling the input by s (and the curvatures by 1/s)
// keeps the same removal order up to floating-point ties.
// Memory: about 100 bytes per point besides the input and the result, plus
// 4 * (mean N_i) per point for stored neighbour lists up to
// max_neighbour_list_bytes; automatic alpha runs twice, serially, and the
// lists of the runs over every point (at most four radii, within
// max_neighbour_list_bytes in all) are kept until the call returns (in the
// SubsampleCache when there is one), for the later runs to start from.
// Time: about 0.8 microseconds of CPU per removal on the bunny at alpha = 1
// (to 10%: 32,352 removals in 24-28 ms of CPU, RecommendedSupportSize and
// the neighbour search included, repeated calls on a shared machine; about
// 40-46 ms for a first call, whose fresh pages the kernel must fault in);
// automatic alpha about 2.5x that (its probe run included), less with a
// SubsampleCache shared by several calls (below). BENCHMARKS.md, Timings,
// and "Subsampling adaptive input" for the encoder's path per model. On adaptively sampled input (density varying 100:1) removals
// visit hundreds of neighbours; decrowding (crowded_neighbours) keeps the
// rate near the bunny's (BENCHMARKS.md, "Subsampling adaptive input").
// density_exponent > 0 adds an exact 10th-nearest-neighbour search of the
// input (read off the stored lists where they hold 10 points, else a grid
// search). sigma_rec is RecommendedSupportSize's, bit for bit, from the
// same grid search instead of its kd-tree.
// Thread-safety: reentrant.
#ifndef CSRBF_SUBSAMPLE_H_
#define CSRBF_SUBSAMPLE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

struct SubsampleOptions {
  // sigma = alpha * RecommendedSupportSize(points) (the paper's subsampling
  // support size factor). Ignored when `sigma` > 0.
  // 0 = automatic (the default): alpha = sqrt(M_1 / (0.9 * target)), M_1 the
  // minimal-density count at alpha = 1 (one extra run), clamped to [0.5, 4],
  // so that the minimal density lands just under the target; 1 without a
  // target. Removing past the minimal density (isolated points) costs PSNR
  // sharply, a support larger than needed smooths detail away. On the bunny
  // this picks 1.58 / 1.0 / 0.71 at 2k / 5k / 10k points, each within 0.4 dB
  // of the best fixed alpha measured. Nesting (above) holds for one alpha;
  // automatic alpha depends on the target, so for a level-of-detail sequence
  // run once at the smallest target and take the levels from removal_order.
  double alpha = 0;
  // Explicit support radius in input units; 0 = use alpha.
  double sigma = 0;
  // epsilon = epsilon_relative * median over the input of max(|k1|, |k2|).
  // A larger value weakens the curvature term (K tends to a constant, pure
  // density). Default by measurement on the bunny (subsample_bench
  // --psnr-table, PSNR at 2k/5k/10k points over eps_rel 1..1e6 and alpha
  // 0.7..3): PSNR rises as the curvature term weakens (eps_rel = 1 loses 1 to
  // 3 dB) and is flat from about 100 on; 100 keeps a mild curvature preference
  // (K varies by 6% at the 99th percentile) within 0.25 dB of pure density.
  double epsilon_relative = 100.0;
  // The median curvature epsilon_relative multiplies is taken as at least
  // flat_curvature / D, D the bounding-box diagonal of the points (2 / D:
  // the curvature of the sphere around the bounding box, flat at the
  // model's scale). Why: where most of the surface is planar (a CAD part's
  // faces) the median is the curvature estimator's rounding noise (MPU:
  // 2.6e-10 on builtin:cad, diagonal 1), so epsilon fell to nearly 0 and the
  // cost became lexicographic in curvature: every flat point went before
  // any point near an edge, and the faces beside the edges, where the
  // dense edge lines crowd every support, were emptied (builtin:cad at 2k
  // points: 35% of the input points within 0.005 D of an edge kept, 4%
  // elsewhere, 0.4% from 0.01 to 0.02 D, where 31% of the squared error
  // was). The encoder's file was then behind a uniform random subset
  // (BENCHMARKS.md, Corpus). In the corpus only cad and alligator (whose
  // MPU curvatures are all below 1e-21) have a median under 2 / D (open
  // 2.4, adaptive 4.7, the other models 11 to 52): every other run is
  // unchanged.
  // 0 = the median alone.
  double flat_curvature = 2.0;
  // Explicit epsilon in 1/length of the input; 0 = use epsilon_relative. The
  // paper's "epsilon = 1" on a model in metres is epsilon_absolute = 1.
  double epsilon_absolute = 0;
  // Stop when this many points remain (0 = no count target).
  uint32_t target_points = 0;
  // Stop when ceil(target_ratio * n) points remain (0 = no ratio target).
  // At most one of target_points and target_ratio may be set.
  double target_ratio = 0;
  // true: a point whose support holds only itself (N_i = 1) is never removed;
  // the run ends when no other point is left (the paper's minimal density),
  // even before the target. false: such points stay removable (they then have
  // c = 1 / K_i), so any target is reached; requires a target.
  bool min_density = true;
  // Neighbour lists are stored (fast) when their estimated size is at most
  // this, else neighbours are enumerated from a grid at each use (about 3x
  // slower per removal, O(n) memory): large alpha on large inputs (alpha 3.7
  // at a 1% target holds ~230 neighbours per point: 9 GB at 10M points).
  uint64_t max_neighbour_list_bytes = uint64_t{1} << 30;
  // Two levels, used when alpha > 2, or alpha > 1 and the lists at sigma
  // would exceed max_neighbour_list_bytes (never with an explicit sigma):
  // first the run at alpha = 1 down to its minimal density M_1 (the
  // automatic-alpha probe, reused), then eq. 9 at sigma over those M_1
  // survivors, costs computed afresh on them; the survivors are far fewer
  // (M_1 ~ n / 8 on scans), so the second level's lists are ~8x smaller.
  // Above alpha = 4 there are more levels: alpha = 1, 4, 16, ... below
  // alpha, each run to its minimal density over the previous level's
  // survivors, then eq. 9 at sigma over the last survivors; a level's
  // supports then hold a bounded number of the previous level's survivors
  // whatever alpha is, so every level costs O(its points) (one jump from 1
  // to alpha ~ 160 held ~40,000 per support on 2M points). A level whose
  // minimal density is already at or under the target is left out. Removal
  // order and costs are the levels' in order (second_level_begin: where the
  // last level, the one at sigma, starts); costs fall within each level,
  // not across a boundary. When M_1 <= the target, one level at sigma.
  // Nesting holds for fixed options as for one level. On the bunny at the
  // encoder's settings (subsample_bench --two-level-table, forced by a 3 MB
  // budget) PSNR differs from one level by +0.47, +0.28, -0.37, -0.49 dB at
  // 360, 1000, 2000, 3000 points (alpha 3.73, 2.24, 1.58, 1.29), and it is
  // 3-8x faster: hence above alpha 2, and wherever one level would not fit
  // (at 10M points to 1%, ~9 GB of lists).
  // false: one level (grid enumeration when over budget).
  bool two_level = true;
  // Decrowding, for inputs whose sampling density varies widely (an
  // adaptive mesh): one removal visits every neighbour of the removed point,
  // and the densest parts go first, so with a support sized for the typical
  // spacing a 100:1 density range made removals 4 to 8x slower than on the
  // bunny (the generated blob of BENCHMARKS.md, at alpha 1 and at the
  // encoder's settings).
  // When the neighbour lists of a run (a level, with two_level) would be
  // crowded, i.e. the visit-weighted mean count sum N_i^2 / sum N_i over
  // a fixed sample of 1,024 points exceeds this, the run is preceded by
  // decrowding levels: eq. 9 at sigma / 2, sigma / 4, ... (down to the
  // radius where the visit-weighted count, falling about 4x per halving,
  // is at most 24), smallest first, each over the previous one's survivors
  // and each until every remaining point has at most 4 neighbours at its
  // radius; then the run at sigma over the survivors. Only crowded parts
  // lose points to it (a point with at most 4 neighbours at sigma / 2,
  // about 16 at sigma, is never removed by it), and every level's lists
  // hold about a scan's count. The result differs from the paper's run
  // there: on the generated adaptive blob (tools/common/adaptive_blob.h,
  // 62,000 points) the encoder's PSNR moved by +0.17, -0.03 and -0.36 dB at
  // 2k, 5k and 10k points with the paper's cost (BENCHMARKS.md,
  // "Subsampling adaptive input"). Runs that are not crowded are unchanged
  // bit for bit: every shared model at 2k, 5k, 10k points and 10% with the
  // encoder's settings stays below the threshold
  // (tests/fit_curvature/subsample_crowding_test.cc); explicit alphas of 2
  // and more on the small, unevenly meshed models (cow, spot, teapot: 150
  // to 250 at alpha 2) are decrowded. 0 = never decrowd (eq. 9 exactly as
  // the paper, at any cost).
  uint32_t crowded_neighbours = 128;
  // The cost of eq. 9 divided by a weight from the input's own sampling
  // density: c_i = N_i S_i / (K_i w_i), w_i = (rho_i / median rho)^(2 e),
  // rho_i = 1 / d_i^2, d_i the distance from p_i to its 10th nearest other
  // input point, e this exponent (w_i fixed, like K_i). The greedy equalizes
  // c, and N_i S_i grows as the square of the kept density, so the kept
  // density follows rho^e: 0 is the paper's cost (the kept points spread
  // evenly whatever the input's density), 1 keeps the input's own density
  // variation (as a random subset does, but evenly spread within it).
  // Why: an adaptive mesh put its vertices where the detail is, and the
  // quality figures (the paper's PSNR, the exact forward error) average
  // over the input points, i.e. weight by the input's density.
  double density_exponent = 0;
  // With automatic alpha (alpha = 0, sigma = 0), min_density and a target:
  // when the run stops at the minimal density above the target, widen alpha
  // by 1.05 * sqrt(kept / target) (the minimal-density count falls as
  // 1 / alpha^2, past the automatic range's 4 if need be) and run again, up
  // to 4 times, reusing the levels already run; the result may still stop
  // above the target (stop_reason says so). The encoder sets it, so that a
  // count asked for is met. false: one run at the automatic alpha.
  bool meet_target = false;
  // Called during the run with an estimate of the fraction done (removals
  // so far against the removals the target needs), 0..1, non-decreasing,
  // every 16,384 removals; may be empty. Called from the calling thread.
  std::function<void(double)> progress;
};

struct SubsampleResult {
  enum class StopReason {
    kTargetReached,   // the target count or ratio was reached
    kMinimalDensity,  // every remaining point is alone in its support
  };
  std::vector<uint32_t> kept;           // indices into the input, ascending
  std::vector<uint32_t> removal_order;  // removed indices, first removed first
  std::vector<double> removal_cost;     // c of each removal; non-increasing
                                        // within each level
  // removal_order[second_level_begin..] were removed at sigma over the
  // previous level's survivors (SubsampleOptions::two_level, or the
  // decrowding levels of crowded_neighbours, which come first);
  // removal_order.size() when the run had one level.
  size_t second_level_begin = 0;
  StopReason stop_reason = StopReason::kTargetReached;
  double alpha = 0;    // sigma / RecommendedSupportSize (0 with an explicit sigma)
  double sigma = 0;    // the support radius used, input units
  double epsilon = 0;  // the epsilon used, 1/length of the input
  // Median of N_i over the input before any removal (calibration of sigma_rec);
  // at alpha = 1 for a two-level run.
  uint32_t median_initial_count = 0;
};

// What Subsample calls on the same points can share: the work that depends
// on the points alone and not on the curvatures or the options (the support
// size, every point's 10th-neighbour distance for density_exponent, and the
// neighbour lists with their initial sums of the runs over every point, at
// most four radii, the automatic-alpha probe's at alpha = 1 first: a run at
// one of those radii starts from them, a run at a smaller radius filters the
// narrowest wider ones instead of searching again; and which radii were
// crowded, so that their decrowding starts without a grid). The encoder
// subsamples its input once per candidate density exponent
// (EncodeOptions::density_exponent) and EncodeToTarget once per probe; each
// call after the first skips that work.
// Results are the same with or without a cache, bit for bit
// (tests/fit_curvature/subsample_cache_test.cc). A call on other points
// (compared byte for byte with a copy the cache keeps) empties it first.
// Memory: about 76 + 4 * (mean N_i, ~16 on scans at alpha 1) bytes per
// point and radius kept, until it is destroyed. One call at a time (not
// thread-safe).
class SubsampleCache {
 public:
  SubsampleCache();
  ~SubsampleCache();
  SubsampleCache(SubsampleCache&&) noexcept;
  SubsampleCache& operator=(SubsampleCache&&) noexcept;
  SubsampleCache(const SubsampleCache&) = delete;
  SubsampleCache& operator=(const SubsampleCache&) = delete;

  struct Data;  // internal (fit/subsample/subsample.cc)

 private:
  friend Result<SubsampleResult> Subsample(std::span<const Vec3> points,
                                           std::span<const double> max_abs_curvature,
                                           const SubsampleOptions& options,
                                           SubsampleCache* cache);
  std::unique_ptr<Data> data_;
};

// Subsamples `points` with max(|k1|, |k2|) per point in `max_abs_curvature`
// (MaxAbsCurvatures() of curvature.h; same length, finite, >= 0), reusing
// and filling `cache` when it is not null (SubsampleCache).
// Errors: kInvalidArgument (length mismatch, fewer than 2 points, more than
// 2^32 - 2, non-finite input, negative alpha or sigma, epsilon not > 0, both
// targets set, target_ratio outside [0, 1], no target with min_density =
// false) and RecommendedSupportSize's errors.
Result<SubsampleResult> Subsample(std::span<const Vec3> points,
                                  std::span<const double> max_abs_curvature,
                                  const SubsampleOptions& options,
                                  SubsampleCache* cache = nullptr);

}  // namespace csrbf

#endif  // CSRBF_SUBSAMPLE_H_

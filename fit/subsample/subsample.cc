// Prioritized subsampling, eq. 9 (subsample.h; algorithms.md §1 step 4).
//
// Neighbour lists within sigma are found once on the original points through a
// uniform grid (self excluded, it is counted separately), and the initial sums
// with them; removal walks the removed point's list, skips the entries no
// longer in the winner tree and updates the others. The sums are 64-bit
// fixed point (subsample.h, "Arithmetic"): integer addition is exact and
// order-free, so the lists need no order, and each neighbour's sum loses
// exactly the term it gained (PhiFixed from the same operands): after any
// removals S_i equals its recomputation over the live points, bit for bit.
// Every speed-up here (grid, slot order, fused sums, threshold test) keeps
// the run bit for bit: tests/fit_curvature/subsample_reference_test.cc checks
// it against a kd-tree + ordered-set implementation on the bunny.
#include "csrbf/subsample.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "csrbf/header.h"
#include "csrbf/psnr.h"
#include "csrbf/support_size.h"
#include "fit/neighbours/support_size_rule.h"
#include "fit/subsample/fixed_radius_neighbours.h"
#include "fit/subsample/tenth_neighbour.h"
#include "fit/subsample/wendland_c2.h"
#include "fit/subsample/winner_tree.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using subsample_internal::PhiFixed;
using subsample_internal::WinnerTree;

// The setup of one run over every input point at one sigma (RunCore): the
// slot order, the positions in it, the stored neighbour lists and the
// initial fixed-point sums, all of which depend on the points and sigma
// alone, not on the curvatures.
struct ListsSetup {
  double sigma = 0;
  std::vector<uint32_t> item;  // slot -> input index
  std::vector<Vec3> pos;       // slot -> position
  std::vector<int64_t> sums;   // slot -> initial S_i (fixed point)
  subsample_internal::NeighbourLists lists;
  subsample_internal::NeighbourSample sample;  // SampleNeighbours at sigma
};

// The setup at a smaller sigma from a wider one (same points): its lists
// filtered by the same exact radius test as the grid search
// (RadiusThreshold), its sums recomputed from the same operands, in the
// wider setup's slot order (which does not change the run: subsample.h,
// "Arithmetic", and RunCore's slot order).
ListsSetup Narrow(const ListsSetup& wide, double sigma) {
  const uint32_t n = static_cast<uint32_t>(wide.item.size());
  const double inv_sigma = 1.0 / sigma;
  const double d2_max = subsample_internal::RadiusThreshold(inv_sigma);
  const double scale = std::ldexp(1.0, subsample_internal::FixedFracBits(n));
  ListsSetup out;
  out.sigma = sigma;
  out.item = wide.item;
  out.pos = wide.pos;
  // Each pair's term once, added to both ends, as FindNeighbours does (the
  // relation and the term are symmetric, integer addition is order-free).
  out.sums.assign(n, PhiFixed(0.0, scale));  // the point itself
  out.lists.start.resize(static_cast<size_t>(n) + 1);
  out.lists.indices.reserve(wide.lists.indices.size());
  for (uint32_t s = 0; s < n; ++s) {
    out.lists.start[s] = out.lists.indices.size();
    const Vec3 ps = wide.pos[s];
    int64_t acc = out.sums[s];
    for (uint64_t e = wide.lists.start[s]; e < wide.lists.start[s + 1]; ++e) {
      const uint32_t t = wide.lists.indices[e];
      const double d2 = SquaredDistance(ps, wide.pos[t]);
      if (!(d2 <= d2_max)) continue;
      out.lists.indices.push_back(t);
      if (t < s) continue;
      const int64_t q = PhiFixed(std::sqrt(d2) * inv_sigma, scale);
      acc += q;
      out.sums[t] += q;
    }
    out.sums[s] = acc;
  }
  out.lists.start[n] = out.lists.indices.size();
  std::vector<uint32_t> slot(n);
  for (uint32_t s = 0; s < n; ++s) slot[out.item[s]] = s;
  out.sample = subsample_internal::SampleCounts(n, [&](uint32_t i) {
    return static_cast<uint32_t>(out.lists.start[slot[i] + 1] - out.lists.start[slot[i]]);
  });
  return out;
}

// What runs over every input point leave for later runs on the same points
// (SubsampleCache): setups (ListsSetup) by sigma, and the crowding samples
// of the sigmas whose runs were decrowded instead (RunCore's `crowded`).
// At most kMaxSetups setups, the first ones made (the probe's first), with
// at most a budget of list bytes in all; what it holds depends on the
// points alone, so a run is the same whether or not it finds its setup.
struct SetupStore {
  static constexpr size_t kMaxSetups = 4;
  std::vector<std::unique_ptr<ListsSetup>> setups;
  std::vector<std::pair<double, subsample_internal::NeighbourSample>> crowded;
  uint64_t list_bytes = 0;
  // A grid over every point at grid_sigma with its sample, built to
  // estimate the lists' size (SubsampleOptions::two_level), for the run at
  // that sigma to take instead of building it again; not kept across calls.
  std::optional<subsample_internal::NeighbourGrid> grid;
  double grid_sigma = 0;
  subsample_internal::NeighbourSample grid_sample;

  const ListsSetup* At(double sigma) const {
    for (const auto& u : setups) {
      if (u->sigma == sigma) return u.get();
    }
    return nullptr;
  }
  // The narrowest stored setup wider than sigma, or null.
  const ListsSetup* Wider(double sigma) const {
    const ListsSetup* best = nullptr;
    for (const auto& u : setups) {
      if (u->sigma > sigma && (best == nullptr || u->sigma < best->sigma)) best = u.get();
    }
    return best;
  }
  const subsample_internal::NeighbourSample* CrowdedAt(double sigma) const {
    for (const auto& [s, sample] : crowded) {
      if (s == sigma) return &sample;
    }
    return nullptr;
  }
  bool HasRoom(uint64_t bytes, uint64_t budget) const {
    return setups.size() < kMaxSetups && list_bytes + bytes <= budget;
  }
};

}  // namespace

struct SubsampleCache::Data {
  std::vector<Vec3> points;  // the points it holds work for
  double support_size = 0;   // RecommendedSupportSize(points); 0 = not yet
  std::vector<double> tenth_d2;  // TenthNeighbourSquaredDistances(points, 1)
  SetupStore setups;         // of runs over every point (the probe's first)
};

SubsampleCache::SubsampleCache() = default;
SubsampleCache::~SubsampleCache() = default;
SubsampleCache::SubsampleCache(SubsampleCache&&) noexcept = default;
SubsampleCache& SubsampleCache::operator=(SubsampleCache&&) noexcept = default;

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

Status CheckInput(std::span<const Vec3> points, std::span<const double> curvature,
                  const SubsampleOptions& o) {
  auto bad = [](const std::string& m) { return Status(ErrorCode::kInvalidArgument, "subsample: " + m); };
  if (points.size() != curvature.size()) {
    return bad(std::to_string(points.size()) + " points but " + std::to_string(curvature.size()) +
               " curvatures");
  }
  if (points.size() < 2 || points.size() >= WinnerTree::kNone) {
    return bad("need between 2 and 2^32 - 2 points, got " + std::to_string(points.size()));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(curvature[i]) || curvature[i] < 0) {
      return bad("non-finite point or negative/non-finite curvature at index " +
                 std::to_string(i));
    }
  }
  if (!(o.sigma >= 0) || !std::isfinite(o.sigma) || !(o.alpha >= 0) || !std::isfinite(o.alpha)) {
    return bad("alpha and sigma must be finite and >= 0");
  }

  if (!(o.epsilon_absolute >= 0) || !std::isfinite(o.epsilon_absolute) ||
      (o.epsilon_absolute == 0 && !(o.epsilon_relative > 0)) || !std::isfinite(o.epsilon_relative)) {
    return bad("epsilon_relative (or epsilon_absolute) must be finite and > 0");
  }
  if (!(o.target_ratio >= 0 && o.target_ratio <= 1)) return bad("target_ratio must be in [0, 1]");
  if (!(o.flat_curvature >= 0) || !std::isfinite(o.flat_curvature)) {
    return bad("flat_curvature must be finite and >= 0");
  }
  if (!(o.density_exponent >= 0 && o.density_exponent <= 4)) {
    return bad("density_exponent must be in [0, 4]");
  }
  if (o.target_points != 0 && o.target_ratio != 0) {
    return bad("set at most one of target_points and target_ratio");
  }
  if (!o.min_density && o.target_points == 0 && o.target_ratio == 0) {
    return bad("min_density = false needs a target, or every point would go");
  }
  return Status::Ok();
}

// Estimated bytes of stored neighbour lists at this radius.
double ListBytes(uint32_t points, double mean_neighbours) {
  return 4.0 * mean_neighbours * points;
}

// One greedy run of eq. 9 with result->sigma and result->epsilon already set.
//
// Internally the points are numbered by slot (cell order, NeighbourGrid), so
// that a removal's neighbours, their positions, sums and lists lie close in
// memory; the winner tree breaks ties by the input index and the sums are
// exact integers, so the result is the same as in input order, bit for bit.
// `tick` (may be empty) is called after every kTickRemovals removals.
constexpr uint64_t kTickRemovals = uint64_t{1} << 14;
// `alone` (0 = none): a point whose N_i falls to `alone` or below is kept
// for good (the paper's minimal density is alone = 1).
// With `crowded` > 0, first samples the neighbour counts and returns false,
// doing nothing else but filling *crowding (may be null) with the sample,
// when their visit-weighted mean exceeds `crowded`
// (SubsampleOptions::crowded_neighbours); true when it ran.
// `store` (may be null): setups of these points (SetupStore). One at this
// sigma is started from instead of searching, else the narrowest wider one,
// narrowed (Narrow); a crowding sample at this sigma answers the crowding
// test without a grid; a search's setup (or crowding sample) is added when
// there is room. The run is the same either way: the setup is what the
// search would compute.
bool RunCore(std::span<const Vec3> points, std::span<const double> max_abs_curvature,
             uint64_t target, uint32_t alone, uint64_t max_list_bytes, double crowded,
             SubsampleResult* result, const std::function<void()>& tick,
             subsample_internal::NeighbourSample* crowding = nullptr,
             SetupStore* store = nullptr) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  // Neighbours (self excluded): stored lists when they fit the budget (the
  // fast path), else enumerated from the grid at each use, so memory stays
  // O(n) at any alpha. The list size is estimated from a strided sample.
  const double sigma = result->sigma;
  const double inv_sigma = 1.0 / sigma;
  // Fixed-point sums: subsample.h, "Arithmetic".
  const int frac_bits = subsample_internal::FixedFracBits(n);
  const double scale = std::ldexp(1.0, frac_bits);
  const double unscale = std::ldexp(1.0, -frac_bits);
  const ListsSetup* setup = nullptr;
  ListsSetup narrowed;
  if (store != nullptr && sigma > 0) {
    if (const subsample_internal::NeighbourSample* known = store->CrowdedAt(sigma);
        known != nullptr && crowded > 0 && known->visit_weighted > crowded) {
      if (crowding) *crowding = *known;
      return false;
    }
    setup = store->At(sigma);
    if (setup == nullptr) {
      if (const ListsSetup* wide = store->Wider(sigma)) {
        narrowed = Narrow(*wide, sigma);
        setup = &narrowed;
      }
    }
  }
  const bool reuse = setup != nullptr;
  std::optional<subsample_internal::NeighbourGrid> grid;
  subsample_internal::NeighbourSample sample;
  if (reuse) {
    sample = setup->sample;
  } else if (store != nullptr && store->grid && store->grid_sigma == sigma) {
    grid = std::move(store->grid);
    store->grid.reset();
    sample = store->grid_sample;
  } else {
    grid.emplace(points, sigma);
    sample = subsample_internal::SampleNeighbours(*grid);
  }
  if (crowded > 0 && sample.visit_weighted > crowded) {
    if (crowding) *crowding = sample;
    if (store != nullptr && !reuse) store->crowded.emplace_back(sigma, sample);
    return false;
  }
  const double mean_neighbours = sample.mean;
  const bool stored =
      reuse || ListBytes(n, mean_neighbours) <= static_cast<double>(max_list_bytes);
  // What a removal reads and writes of each neighbour, in one place (slot
  // order): one cache line instead of four arrays.
  struct PointState {
    Vec3 p;
    int64_t sum;     // S_i over the live points, in units of 2^-frac_bits
    double k;        // K_i
    uint32_t count;  // N_i over the live points; 0 once removed
  };
  std::vector<PointState> state(n);
  subsample_internal::NeighbourLists own_lists;
  std::vector<uint32_t> own_item;  // slot -> input index
  const subsample_internal::NeighbourLists* lists = &own_lists;
  const uint32_t* item = nullptr;
  if (reuse) {
    lists = &setup->lists;
    item = setup->item.data();
    for (uint32_t s = 0; s < n; ++s) {
      state[s].p = setup->pos[s];
      state[s].sum = setup->sums[s];
      state[s].k = result->epsilon + max_abs_curvature[item[s]];
    }
  } else {
    for (uint32_t s = 0; s < n; ++s) {
      state[s].p = grid->sorted_point(s);
      state[s].k = result->epsilon + max_abs_curvature[grid->item(s)];
    }
    if (stored) {
      // Also the initial S_i, in place (PointState::sum).
      static_assert(sizeof(PointState) % sizeof(int64_t) == 0 &&
                    offsetof(PointState, sum) % sizeof(int64_t) == 0);
      own_lists = subsample_internal::FindNeighbours(
          *grid, mean_neighbours, &state[0].sum, sizeof(PointState) / sizeof(int64_t), frac_bits);
      own_item = grid->ReleaseItems();
      grid.reset();  // not needed any more: its memory goes back before the run
      const uint64_t bytes = 4 * own_lists.indices.size();
      if (store != nullptr && store->HasRoom(bytes, max_list_bytes)) {
        // Kept for later runs (the lists move, nothing is copied twice).
        auto kept = std::make_unique<ListsSetup>();
        kept->sigma = sigma;
        kept->sample = sample;
        kept->lists = std::move(own_lists);
        kept->item = std::move(own_item);
        kept->pos.resize(n);
        kept->sums.resize(n);
        for (uint32_t s = 0; s < n; ++s) {
          kept->pos[s] = state[s].p;
          kept->sums[s] = state[s].sum;
        }
        lists = &kept->lists;
        item = kept->item.data();
        store->list_bytes += bytes;
        store->setups.push_back(std::move(kept));
      }
    } else {
      own_item.resize(n);
      for (uint32_t s = 0; s < n; ++s) own_item[s] = grid->item(s);
    }
    if (item == nullptr) item = own_item.data();
  }
  auto for_each = [&](uint32_t s, auto&& f) {
    if (stored) {
      const uint32_t* nb = lists->indices.data() + lists->start[s];
      const uint32_t* end = lists->indices.data() + lists->start[s + 1];
      for (; nb != end; ++nb) f(*nb);
    } else {
      grid->ForEach(item[s], [&](uint32_t j) { f(grid->slot(j)); });
    }
  };
  uint32_t max_count = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (stored) {
      // sum: from FindNeighbours.
      state[s].count = static_cast<uint32_t>(lists->start[s + 1] - lists->start[s]) + 1;
    } else {
      int64_t acc = PhiFixed(0.0, scale);  // the point itself
      uint32_t c = 1;
      const Vec3 ps = state[s].p;
      for_each(s, [&](uint32_t t) {
        acc += PhiFixed(std::sqrt(SquaredDistance(ps, state[t].p)) * inv_sigma, scale);
        ++c;
      });
      state[s].sum = acc;
      state[s].count = c;
    }
    max_count = std::max(max_count, state[s].count);
  }
  {
    // The median (element n / 2 in ascending order) by a histogram.
    std::vector<uint32_t> histogram(static_cast<size_t>(max_count) + 1);
    for (uint32_t s = 0; s < n; ++s) ++histogram[state[s].count];
    uint64_t below = 0;
    uint32_t c = 0;
    while (below + histogram[c] <= n / 2) below += histogram[c++];
    result->median_initial_count = c;
  }
  // c_i = N_i * (S_i * 2^-frac_bits) / K_i (subsample.h, "Arithmetic").
  auto cost = [&](const PointState& st) {
    return static_cast<double>(st.count) * (static_cast<double>(st.sum) * unscale) / st.k;
  };
  WinnerTree heap(
      n,
      [&](size_t s) {
        const PointState& st = state[s];
        if (st.count <= alone) return -1.0;  // alone: never removed
        return cost(st);
      },
      item);
  uint64_t live = n;
  result->removal_order.reserve(target < n ? n - target : 0);
  result->removal_cost.reserve(target < n ? n - target : 0);
  result->stop_reason = SubsampleResult::StopReason::kTargetReached;
  while (live > target) {
    const uint32_t m = heap.Top();
    if (m == WinnerTree::kNone) {
      result->stop_reason = SubsampleResult::StopReason::kMinimalDensity;
      break;
    }
    result->removal_order.push_back(item[m]);
    result->removal_cost.push_back(heap.key(m));
    heap.Erase(m);
    state[m].count = 0;
    --live;
    if (tick && (n - live) % kTickRemovals == 0) tick();
    const Vec3 pm = state[m].p;
    if (stored) {
      // Issue every neighbour's cache misses at once (record and tree key)
      // rather than one per dependent step of the update loop.
      const uint32_t* nb = lists->indices.data() + lists->start[m];
      const uint32_t* end = lists->indices.data() + lists->start[m + 1];
      for (; nb != end; ++nb) {
        __builtin_prefetch(&state[*nb]);
        heap.Prefetch(*nb);
      }
      // The next removal is usually the runner-up now on top (unless one of
      // the updates below lowers it): fetch its list during the updates.
      const uint32_t next = heap.Top();
      if (next != WinnerTree::kNone) {
        __builtin_prefetch(lists->indices.data() + lists->start[next]);
        __builtin_prefetch(&state[next]);
      }
    }
    for_each(m, [&](uint32_t t) {
      // Not in the tree: removed, or alone for good (count <= alone).
      if (!heap.contains(t)) return;
      PointState& st = state[t];
      // Same operands as at initialization (SquaredDistance is symmetric):
      // the exact term leaves.
      st.sum -= PhiFixed(std::sqrt(SquaredDistance(st.p, pm)) * inv_sigma, scale);
      --st.count;
      if (st.count <= alone) {
        heap.Erase(t);  // alone in its support: kept for good
      } else {
        heap.Decrease(t, cost(st));
      }
    });
  }
  result->kept.reserve(live);
  for (uint32_t s = 0; s < n; ++s) {
    if (state[s].count != 0) result->kept.push_back(item[s]);
  }
  std::sort(result->kept.begin(), result->kept.end());
  return true;
}

// SubsampleOptions::crowded_neighbours: the decrowding levels' radii are
// sigma / 2, sigma / 4, ... (a quarter of the neighbours each), down to the
// first whose visit-weighted count is at most kDecrowdedNeighbours (a scan's
// at alpha 1 is about 16); at most kMaxDecrowdLevels of them, so a
// pathological input (everything in one spot) still ends.
constexpr double kDecrowdedNeighbours = 24;
constexpr int kMaxDecrowdLevels = 16;
// A decrowding level keeps for good a point left with this many neighbours
// (or fewer) at its radius: at twice the radius that is about 4x as many,
// so the next level up starts with about 16 to 20 neighbours per point
// where it was crowded, a scan's density, and points already that sparse
// are never touched by a decrowding level.
constexpr uint32_t kDecrowdAlone = 4;

// The points (and curvatures) of `subset`, input indices.
void Gather(std::span<const Vec3> points, std::span<const double> curvature,
            std::span<const uint32_t> subset, std::vector<Vec3>* sub_points,
            std::vector<double>* sub_curvature) {
  sub_points->resize(subset.size());
  sub_curvature->resize(subset.size());
  for (size_t t = 0; t < subset.size(); ++t) {
    (*sub_points)[t] = points[subset[t]];
    (*sub_curvature)[t] = curvature[subset[t]];
  }
}

// One run of eq. 9 at result->sigma (RunCore), decrowded first when the
// neighbour lists at sigma are crowded (SubsampleOptions::crowded_neighbours;
// 0 = never): then eq. 9 at the decrowding radii, smallest first, each over
// the previous one's survivors and each to its kDecrowdAlone density, and
// the run at sigma over the last survivors. result->removal_order holds the
// decrowding removals first; returns how many there are (where the run at
// sigma starts). `store`: RunCore's, for the runs over every point (the one
// at sigma, or the first decrowding level).
size_t RunLevel(std::span<const Vec3> points, std::span<const double> max_abs_curvature,
                uint64_t target, uint32_t alone, uint64_t max_list_bytes, double crowded,
                SubsampleResult* result, const std::function<void()>& tick,
                SetupStore* store = nullptr) {
  subsample_internal::NeighbourSample crowding;
  if (RunCore(points, max_abs_curvature, target, alone, max_list_bytes, crowded, result, tick,
              &crowding, store)) {
    return 0;
  }
  // The visit-weighted count falls about 4x per halving of the radius (the
  // points lie on a surface): enough halvings to bring it to
  // kDecrowdedNeighbours.
  const double sigma = result->sigma;
  const uint32_t median_initial_count = crowding.median + 1;  // self included
  std::vector<double> radii;
  for (double r = sigma / 2, c = crowding.visit_weighted / 4;; r /= 2, c /= 4) {
    radii.push_back(r);
    if (radii.size() >= kMaxDecrowdLevels || !(c > kDecrowdedNeighbours)) break;
  }
  std::vector<uint32_t> alive(points.size());  // input indices, ascending
  for (uint32_t i = 0; i < alive.size(); ++i) alive[i] = i;
  std::vector<Vec3> sub_points;
  std::vector<double> sub_curvature;
  std::vector<uint32_t> order;
  std::vector<double> costs;
  auto run = [&](double radius, uint64_t level_target, uint32_t level_alone) {
    Gather(points, max_abs_curvature, alive, &sub_points, &sub_curvature);
    SubsampleResult r;
    r.sigma = radius;
    r.epsilon = result->epsilon;
    // The first level runs over every point: the store's.
    RunCore(sub_points, sub_curvature, level_target, level_alone, max_list_bytes, 0, &r, tick,
            nullptr, alive.size() == points.size() ? store : nullptr);
    for (uint32_t i : r.removal_order) order.push_back(alive[i]);
    costs.insert(costs.end(), r.removal_cost.begin(), r.removal_cost.end());
    for (uint32_t& i : r.kept) i = alive[i];
    alive = std::move(r.kept);
    return r.stop_reason;
  };
  for (size_t k = radii.size(); k-- > 0;) {
    if (alive.size() <= target) break;
    run(radii[k], target, kDecrowdAlone);
  }
  const size_t begin = order.size();
  result->stop_reason = SubsampleResult::StopReason::kTargetReached;
  if (alive.size() > target) result->stop_reason = run(sigma, target, alone);
  result->removal_order = std::move(order);
  result->removal_cost = std::move(costs);
  result->kept = std::move(alive);
  result->median_initial_count = median_initial_count;
  return begin;
}

// The squared 10th-neighbour distance of every point whose list in the
// store's narrowest setup (Wider(0)) holds at least kSupportSizeNeighbour others, -1
// for the others (TenthNeighbourSquaredDistances' `known`; empty without a
// setup). A list holds every point closer than its sigma, so its 10th
// smallest squared distance (SquaredDistance of the same two points) is
// the point's, the double an exact search finds.
std::vector<double> TenthFromLists(const SetupStore& store) {
  const ListsSetup* setup = store.Wider(0);
  if (setup == nullptr) return {};
  const size_t n = setup->item.size();
  std::vector<double> known(n, -1.0);
  std::vector<double> d2;
  for (size_t s = 0; s < n; ++s) {
    const uint64_t begin = setup->lists.start[s], end = setup->lists.start[s + 1];
    if (end - begin < kSupportSizeNeighbour) continue;
    d2.clear();
    for (uint64_t e = begin; e < end; ++e) {
      d2.push_back(SquaredDistance(setup->pos[s], setup->pos[setup->lists.indices[e]]));
    }
    std::nth_element(d2.begin(), d2.begin() + (kSupportSizeNeighbour - 1), d2.end());
    known[setup->item[s]] = d2[kSupportSizeNeighbour - 1];
  }
  return known;
}

// Auto alpha (SubsampleOptions::alpha = 0): the minimal-density count falls
// about as 1 / alpha^2, and removing past it (isolated points) costs PSNR
// sharply, while a support much larger than needed smooths away detail. So
// alpha is chosen so that the minimal density lands just under the target:
// alpha = sqrt(M_1 / (0.9 T)), M_1 the minimal-density count at alpha = 1.
constexpr double kAutoAlphaMargin = 0.9;
constexpr double kAutoAlphaMin = 0.5, kAutoAlphaMax = 4.0;
// Several levels above this alpha (subsample.h, SubsampleOptions::two_level).
constexpr double kTwoLevelAlpha = 2.0;
// Successive levels' alphas differ by at most this factor: the survivors of
// a level are at its minimal density (no two closer than its sigma), so the
// next level's supports hold at most a constant number of them (about
// (2 * 4)^2 on a surface) and each level costs O(its points). A single jump
// from alpha 1 to alpha A holds about A^2 survivors per support instead: the
// encoder's widened alpha for 10 of 2M points (A ~ 160) made that 40,000
// neighbours per point. 4 = kAutoAlphaMax, so every automatic alpha runs on
// two levels exactly as before.
constexpr double kLevelRatio = 4.0;
// SubsampleOptions::meet_target: how much wider than the minimal-density
// estimate each retry goes, and how many retries.
constexpr double kWidenMargin = 1.05;
constexpr int kMaxWidenings = 4;

// One level of a multi-level run: the run at one alpha to its minimal
// density over the previous level's survivors (all points for the first).
struct Level {
  std::vector<uint32_t> kept;           // input indices, ascending
  std::vector<uint32_t> removal_order;  // input indices
  std::vector<double> removal_cost;
  uint32_t median_initial_count = 0;
};

// The alphas of a multi-level run to `alpha` (> 1): 1, kLevelRatio,
// kLevelRatio^2, ... while below alpha (the levels run to their minimal
// density), then alpha itself (the level that runs to the target).
std::vector<double> LevelAlphas(double alpha) {
  std::vector<double> a = {1.0};
  for (double x = kLevelRatio; x < alpha; x *= kLevelRatio) a.push_back(x);
  a.push_back(alpha);
  return a;
}


// SubsampleOptions::density_exponent: the input's own sampling density at
// each point, rho_i = 1 / d_i^2 with d_i the distance to its
// kSupportSizeNeighbour-th nearest other point (area per point ~ d_i^2),
// relative to the median, raised to 2 * exponent. Equalizing
// N_i S_i / (K_i w_i) over the kept points (N_i S_i grows as the square of
// the kept density) then keeps a density proportional to rho^exponent.
// `d2`: TenthNeighbourSquaredDistances(points, 1).
std::vector<double> DensityWeights(std::span<const double> d2, double exponent) {
  const size_t n = d2.size();
  // Coincident groups (d = 0) and a flat median fall back to the median or 1.
  double median = Median({d2.begin(), d2.end()});
  if (!(median > 0)) median = 1;
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) {
    const double rel = d2[i] > 0 ? median / d2[i] : 1.0;  // rho_i / median rho
    w[i] = std::pow(rel, 2 * exponent);
  }
  return w;
}

Result<SubsampleResult> SubsampleUnguarded(std::span<const Vec3> points,
                                           std::span<const double> max_abs_curvature,
                                           const SubsampleOptions& options,
                                           SubsampleCache::Data* cache) {
  CSRBF_RETURN_IF_ERROR(CheckInput(points, max_abs_curvature, options));
  const uint32_t n = static_cast<uint32_t>(points.size());
  if (cache != nullptr &&
      (cache->points.size() != points.size() ||
       std::memcmp(cache->points.data(), points.data(), points.size_bytes()) != 0)) {
    *cache = SubsampleCache::Data{};  // other points: start afresh
    cache->points.assign(points.begin(), points.end());
  }
  uint64_t target = 0;
  if (options.target_points != 0) target = options.target_points;
  if (options.target_ratio != 0) {
    target = static_cast<uint64_t>(std::ceil(options.target_ratio * static_cast<double>(n)));
  }
  double epsilon = 0;
  if (options.epsilon_absolute > 0) {
    epsilon = options.epsilon_absolute;
  } else {
    // Relative to the model's own curvature scale, so that epsilon means the
    // same on every model and in every unit (issue "fit").
    // SubsampleOptions::flat_curvature: at least the curvature of a surface
    // flat at the model's scale.
    double median = Median({max_abs_curvature.begin(), max_abs_curvature.end()});
    const double diagonal = BoundingBoxDiagonal(points);
    if (diagonal > 0) median = std::max(median, options.flat_curvature / diagonal);
    epsilon = options.epsilon_relative * median;
    // A flat input (median 0): any positive constant gives the same order.
    if (!(epsilon > 0)) epsilon = 1.0;
  }
  // Every point's 10th-neighbour distance, for the density weights.
  std::vector<double> own_d2;
  std::vector<double>* tenth_d2 = cache != nullptr ? &cache->tenth_d2 : &own_d2;
  if (options.density_exponent != 0 && tenth_d2->empty()) {
    *tenth_d2 = subsample_internal::TenthNeighbourSquaredDistances(
        points, 1, cache != nullptr ? TenthFromLists(cache->setups) : std::vector<double>{});
  }
  // sigma_rec as RecommendedSupportSize computes it, bit for bit, from the
  // grid's exact 10th-neighbour search (the same doubles as its kd-tree's,
  // faster), or from the distances above when they are there.
  double rec = 0;
  if (!(options.sigma > 0)) {
    if (cache != nullptr && cache->support_size > 0) {
      rec = cache->support_size;
    } else {
      CSRBF_ASSIGN_OR_RETURN(
          rec, support_internal::SupportSizeFrom(points, [&](std::span<const Vec3> p, size_t stride) {
            if (tenth_d2->size() != p.size()) {
              return subsample_internal::TenthNeighbourSquaredDistances(p, stride);
            }
            std::vector<double> strided;
            for (size_t i = 0; i < p.size(); i += stride) strided.push_back((*tenth_d2)[i]);
            return strided;
          }));
      if (cache != nullptr) cache->support_size = rec;
    }
  }
  // SubsampleOptions::density_exponent: K_i becomes K_i * w_i. RunCore
  // adds epsilon to the curvature it is given, so it is given
  // (epsilon + k_i) * w_i - epsilon.
  std::vector<double> weighted_curvature;
  if (options.density_exponent != 0) {
    const std::vector<double> w = DensityWeights(*tenth_d2, options.density_exponent);
    weighted_curvature.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      weighted_curvature[i] = (epsilon + max_abs_curvature[i]) * w[i] - epsilon;
    }
    max_abs_curvature = weighted_curvature;
  }
  const uint32_t alone = options.min_density ? 1 : 0;
  const double crowded = static_cast<double>(options.crowded_neighbours);
  // SubsampleOptions::progress: removals so far against the removals to the
  // target (to about the alpha = 1 minimal density, n / 8, without one).
  uint64_t removals = 0;
  const double expected_removals =
      std::max(1.0, static_cast<double>(n) - static_cast<double>(target > 0 ? target : n / 8));
  std::function<void()> tick;
  if (options.progress) {
    tick = [&] {
      removals += kTickRemovals;
      options.progress(std::min(1.0, static_cast<double>(removals) / expected_removals));
    };
  }
  // levels[k]: the run at LevelAlphas()[k] to minimal density over
  // levels[k - 1]'s survivors. Level 0 (alpha = 1 over every point) is also
  // the probe of automatic alpha. Levels depend on their alpha only, so the
  // retries of meet_target reuse them.
  std::vector<Level> levels;
  // Setups of runs over every point: the cache's, or this call's own.
  SetupStore own_store;
  SetupStore* const store = cache != nullptr ? &cache->setups : &own_store;
  auto level = [&](size_t k, double alpha) -> const Level& {
    if (k < levels.size()) return levels[k];
    SubsampleResult run;
    run.sigma = alpha * rec;
    run.epsilon = epsilon;
    if (k == 0) {
      // Its setup depends on the points alone: kept in the cache for the
      // next call's level 0 (another density exponent, another target).
      RunLevel(points, max_abs_curvature, /*target=*/0, /*alone=*/1,
               options.max_neighbour_list_bytes, crowded, &run, tick,
               store);
    } else {
      const std::vector<uint32_t>& survivors = levels[k - 1].kept;
      std::vector<Vec3> sub_points;
      std::vector<double> sub_curvature;
      Gather(points, max_abs_curvature, survivors, &sub_points, &sub_curvature);
      RunLevel(sub_points, sub_curvature, 0, 1, options.max_neighbour_list_bytes, crowded, &run,
               tick);
      for (uint32_t& i : run.kept) i = survivors[i];
      for (uint32_t& i : run.removal_order) i = survivors[i];
    }
    levels.push_back(Level{std::move(run.kept), std::move(run.removal_order),
                           std::move(run.removal_cost), run.median_initial_count});
    return levels.back();
  };

  // One run at `alpha` (or options.sigma) to the target.
  auto run_at = [&](double alpha) {
    SubsampleResult result;
    result.epsilon = epsilon;
    if (options.sigma > 0) {
      result.sigma = options.sigma;
      result.alpha = 0;
    } else {
      result.alpha = alpha;
      result.sigma = alpha * rec;
    }
    // SubsampleOptions::two_level: above kTwoLevelAlpha, or when the lists
    // at sigma would not fit the budget, first the levels below alpha to
    // their minimal densities, then eq. 9 at sigma over the last level's
    // survivors with costs computed afresh there.
    size_t below = 0;  // levels run before the one at sigma
    if (options.two_level && !(options.sigma > 0) && result.alpha > 1.0 &&
        (result.alpha > kTwoLevelAlpha || [&] {
          if (const ListsSetup* kept = store->At(result.sigma)) {
            return ListBytes(n, kept->sample.mean);
          }
          // The run at sigma takes this grid if it runs on one level.
          store->grid.emplace(points, result.sigma);
          store->grid_sigma = result.sigma;
          store->grid_sample = subsample_internal::SampleNeighbours(*store->grid);
          return ListBytes(n, store->grid_sample.mean);
        }() > static_cast<double>(options.max_neighbour_list_bytes))) {
      const std::vector<double> alphas = LevelAlphas(result.alpha);
      // A level whose minimal density is already at or under the target is
      // not used: the level at sigma starts from the one before it.
      while (below + 1 < alphas.size() && level(below, alphas[below]).kept.size() > target) ++below;
    }
    if (below > 0) store->grid.reset();  // the run at sigma is over survivors
    if (below == 0) {
      // Its lists may be a kept setup's (SetupStore), narrowed below alpha 1.
      const size_t decrowding =
          RunLevel(points, max_abs_curvature, target, alone, options.max_neighbour_list_bytes,
                   crowded, &result, tick, store);
      result.second_level_begin = decrowding > 0 ? decrowding : result.removal_order.size();
      return result;
    }
    const std::vector<uint32_t>& survivors = levels[below - 1].kept;
    std::vector<Vec3> sub_points;
    std::vector<double> sub_curvature;
    Gather(points, max_abs_curvature, survivors, &sub_points, &sub_curvature);
    SubsampleResult last;
    last.sigma = result.sigma;
    last.epsilon = result.epsilon;
    const size_t last_begin = RunLevel(sub_points, sub_curvature, target, alone,
                                       options.max_neighbour_list_bytes, crowded, &last, tick);
    for (size_t k = 0; k < below; ++k) {
      result.removal_order.insert(result.removal_order.end(), levels[k].removal_order.begin(),
                                  levels[k].removal_order.end());
      result.removal_cost.insert(result.removal_cost.end(), levels[k].removal_cost.begin(),
                                 levels[k].removal_cost.end());
    }
    result.second_level_begin = result.removal_order.size() + last_begin;
    for (size_t t = 0; t < last.removal_order.size(); ++t) {
      result.removal_order.push_back(survivors[last.removal_order[t]]);
      result.removal_cost.push_back(last.removal_cost[t]);
    }
    result.kept.reserve(last.kept.size());
    for (uint32_t t : last.kept) result.kept.push_back(survivors[t]);
    result.stop_reason = last.stop_reason;
    result.median_initial_count = levels[0].median_initial_count;
    return result;
  };

  const bool automatic = !(options.sigma > 0) && !(options.alpha > 0);
  double alpha = options.alpha;
  if (automatic) {
    if (target == 0 || target >= n) {
      alpha = 1.0;
    } else {
      const double m1 = static_cast<double>(level(0, 1.0).kept.size());
      alpha = std::clamp(std::sqrt(m1 / (kAutoAlphaMargin * static_cast<double>(target))),
                         kAutoAlphaMin, kAutoAlphaMax);
    }
  }
  SubsampleResult result = run_at(alpha);
  // SubsampleOptions::meet_target: the minimal-density count falls as
  // 1 / alpha^2, so widen by the square root of the overshoot.
  for (int retry = 0; retry < kMaxWidenings && automatic && options.meet_target && target > 0 &&
                      result.kept.size() > target &&
                      result.stop_reason == SubsampleResult::StopReason::kMinimalDensity;
       ++retry) {
    alpha = result.alpha *
            std::sqrt(static_cast<double>(result.kept.size()) / static_cast<double>(target)) *
            kWidenMargin;
    result = run_at(alpha);
  }
  store->grid.reset();
  return result;
}

}  // namespace

Result<SubsampleResult> Subsample(std::span<const Vec3> points,
                                  std::span<const double> max_abs_curvature,
                                  const SubsampleOptions& options, SubsampleCache* cache) {
  return GuardApi("Subsample", [&] {
    if (cache != nullptr && cache->data_ == nullptr) {
      cache->data_ = std::make_unique<SubsampleCache::Data>();
    }
    return SubsampleUnguarded(points, max_abs_curvature, options,
                              cache != nullptr ? cache->data_.get() : nullptr);
  });
}

}  // namespace csrbf

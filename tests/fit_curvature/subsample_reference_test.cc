// The subsampler against a plain reference implementation of subsample.h's
// contract on the real bunny: kd-tree radius search, neighbour terms summed
// as the fixed-point integers of subsample.h ("Arithmetic"), an ordered set
// as the priority queue (largest c first, ties to the smaller input index),
// the removed point's term taken out of each live neighbour. The whole
// removal order, every cost bit and the kept set must agree: the grid, the
// slot order, the winner tree and the threshold test are speed-ups that may
// not change the run. Also checks that every removal's cost equals its
// recomputation from scratch over the points live at that moment (the
// incremental sums are exact), and the two properties on the bunny:
// costs only fall, and the result at each target is a subset of the result
// at every larger target.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/kernel.h"
#include "csrbf/ply.h"
#include "csrbf/subsample.h"
#include "csrbf/support_size.h"
#include "fit/neighbours/kd_tree.h"

namespace csrbf {
namespace {

struct Model {
  std::vector<Vec3> points;
  std::vector<double> kmax;
};

const Model* LoadBunny() {
  static const Model* bunny = []() -> const Model* {
    auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
    if (!cloud.ok() || cloud->normals.size() != cloud->positions.size()) return nullptr;
    MpuOptions o;
    o.threads = 2;
    auto k = EstimateCurvatures(cloud->positions, cloud->normals, o);
    if (!k.ok()) return nullptr;
    return new Model{cloud->positions, MaxAbsCurvatures(*k)};
  }();
  return bunny;
}

// subsample.h, "Arithmetic": phi in units of 2^-k, k = 62 - bit_width(n).
struct Fixed {
  explicit Fixed(size_t n) : k(62 - std::bit_width(n)), scale(std::ldexp(1.0, k)) {}
  int64_t Term(double r) const { return static_cast<int64_t>(KernelValue(Kernel::kC2, r) * scale + 0.5); }
  double Cost(uint32_t count, int64_t sum, double k_i) const {
    return static_cast<double>(count) * (static_cast<double>(sum) * std::ldexp(1.0, -k)) / k_i;
  }
  int k;
  double scale;
};

std::vector<std::vector<uint32_t>> Neighbours(const std::vector<Vec3>& p, double sigma) {
  const double inv_sigma = 1.0 / sigma;
  const KdTree index(p, 16);
  std::vector<std::vector<uint32_t>> nb(p.size());
  std::vector<std::pair<uint32_t, double>> found;
  for (size_t i = 0; i < p.size(); ++i) {
    index.Radius(p[i], (1.01 * sigma) * (1.01 * sigma), &found);
    for (const auto& [j, d2] : found) {
      if (j != i && std::sqrt(SquaredDistance(p[i], p[j])) * inv_sigma < 1.0) nb[i].push_back(j);
    }
    std::sort(nb[i].begin(), nb[i].end());
  }
  return nb;
}

struct Reference {
  std::vector<uint32_t> order, kept;
  std::vector<double> cost;
};

// Eq. 9 run by the book at the given sigma and epsilon, to `target` points.
Reference RunReference(const std::vector<Vec3>& p, const std::vector<double>& kmax,
                       double sigma, double epsilon, size_t target, bool min_density) {
  const size_t n = p.size();
  const double inv_sigma = 1.0 / sigma;
  const Fixed fx(n);
  const std::vector<std::vector<uint32_t>> nb = Neighbours(p, sigma);
  std::vector<int64_t> sum(n);
  std::vector<double> key(n);
  std::vector<uint32_t> count(n);
  for (size_t i = 0; i < n; ++i) {
    int64_t s = fx.Term(0.0);
    for (uint32_t j : nb[i]) s += fx.Term(std::sqrt(SquaredDistance(p[i], p[j])) * inv_sigma);
    sum[i] = s;
    count[i] = static_cast<uint32_t>(nb[i].size() + 1);
    key[i] = fx.Cost(count[i], sum[i], epsilon + kmax[i]);
  }
  // Largest key first, then the smaller index.
  auto before = [](const std::pair<double, uint32_t>& a, const std::pair<double, uint32_t>& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  };
  std::set<std::pair<double, uint32_t>, decltype(before)> queue(before);
  std::vector<uint8_t> queued(n, 0), alive(n, 1);
  for (uint32_t i = 0; i < n; ++i) {
    if (!min_density || count[i] > 1) {
      queue.insert({key[i], i});
      queued[i] = 1;
    }
  }
  Reference out;
  size_t live = n;
  while (live > target && !queue.empty()) {
    const auto [c, m] = *queue.begin();
    queue.erase(queue.begin());
    queued[m] = 0;
    alive[m] = 0;
    --live;
    out.order.push_back(m);
    out.cost.push_back(c);
    for (uint32_t t : nb[m]) {
      if (!alive[t]) continue;
      sum[t] -= fx.Term(std::sqrt(SquaredDistance(p[t], p[m])) * inv_sigma);
      --count[t];
      if (!queued[t]) continue;
      queue.erase({key[t], t});
      key[t] = fx.Cost(count[t], sum[t], epsilon + kmax[t]);
      if (min_density && count[t] == 1) {
        queued[t] = 0;
      } else {
        queue.insert({key[t], t});
      }
    }
  }
  for (uint32_t i = 0; i < n; ++i) {
    if (alive[i]) out.kept.push_back(i);
  }
  return out;
}

void ExpectSameRun(const SubsampleResult& r, const Reference& ref) {
  ASSERT_EQ(r.removal_order.size(), ref.order.size());
  for (size_t t = 0; t < ref.order.size(); ++t) {
    ASSERT_EQ(r.removal_order[t], ref.order[t]) << "removal " << t;
    ASSERT_EQ(std::memcmp(&r.removal_cost[t], &ref.cost[t], sizeof(double)), 0)
        << "removal " << t << ": " << r.removal_cost[t] << " vs " << ref.cost[t];
  }
  EXPECT_EQ(r.kept, ref.kept);
}

// Every removal's cost, recomputed from scratch: N and S over the points
// still present when it was removed (the subsampler's own order), in the
// fixed-point arithmetic. Exact integer sums make the incremental run equal
// this bit for bit; the earlier double sums drifted in the last places.
void ExpectCostsAreFromScratch(const std::vector<Vec3>& p, const std::vector<double>& kmax,
                               const SubsampleResult& r) {
  const double inv_sigma = 1.0 / r.sigma;
  const Fixed fx(p.size());
  const std::vector<std::vector<uint32_t>> nb = Neighbours(p, r.sigma);
  std::vector<uint8_t> alive(p.size(), 1);
  size_t exact = 0;
  for (size_t t = 0; t < r.removal_order.size(); ++t) {
    const uint32_t m = r.removal_order[t];
    int64_t s = fx.Term(0.0);
    uint32_t c = 1;
    for (uint32_t j : nb[m]) {
      if (!alive[j]) continue;
      s += fx.Term(std::sqrt(SquaredDistance(p[m], p[j])) * inv_sigma);
      ++c;
    }
    const double cost = fx.Cost(c, s, r.epsilon + kmax[m]);
    ASSERT_EQ(std::memcmp(&cost, &r.removal_cost[t], sizeof(double)), 0)
        << "removal " << t << " (point " << m << "): " << r.removal_cost[t] << " vs " << cost;
    alive[m] = 0;
    ++exact;
  }
  EXPECT_EQ(exact, r.removal_order.size());
}

TEST(SubsampleReferenceTest, BunnyTenPercentAtAlphaOneIsTheReferenceRun) {
  const Model* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  SubsampleOptions o;
  o.alpha = 1;
  o.target_ratio = 0.1;
  o.min_density = false;
  auto r = Subsample(b->points, b->kmax, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->second_level_begin, r->removal_order.size());
  ExpectSameRun(*r, RunReference(b->points, b->kmax, r->sigma, r->epsilon,
                                 (b->points.size() + 9) / 10, false));
  ExpectCostsAreFromScratch(b->points, b->kmax, *r);
}

TEST(SubsampleReferenceTest, BunnyEncoderSettingsAreTheReferenceRun) {
  // Automatic alpha at 10% (the encoder's default): the probe run at
  // alpha = 1, then one level at the chosen sigma, paper's minimal density.
  const Model* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  SubsampleOptions o;
  o.target_ratio = 0.1;
  auto r = Subsample(b->points, b->kmax, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_GT(r->alpha, 1.0);
  ASSERT_EQ(r->second_level_begin, r->removal_order.size());
  ExpectSameRun(*r, RunReference(b->points, b->kmax, r->sigma, r->epsilon,
                                 (b->points.size() + 9) / 10, true));
}

// SubsampleOptions::density_exponent's K_i * w_i, less epsilon (what the
// subsampler hands its runs), from a kd-tree's 10th neighbours.
std::vector<double> DensityWeighted(const std::vector<Vec3>& p, const std::vector<double>& kmax,
                                    double epsilon, double exponent) {
  constexpr size_t k = kSupportSizeNeighbour + 1;
  const KdTree index(p, 16);
  uint32_t idx[k];
  double d2[k];
  std::vector<double> tenth(p.size());
  for (size_t i = 0; i < p.size(); ++i) tenth[i] = d2[index.Knn(p[i], k, idx, d2) - 1];
  std::vector<double> sorted = tenth;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(p.size() / 2),
                   sorted.end());
  const double median = sorted[p.size() / 2];
  std::vector<double> out(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const double rel = tenth[i] > 0 ? median / tenth[i] : 1.0;
    out[i] = (epsilon + kmax[i]) * std::pow(rel, 2 * exponent) - epsilon;
  }
  return out;
}

TEST(SubsampleReferenceTest, BunnyRunsFromKeptListsAreTheReferenceRun) {
  // The encoder's order of calls on one cache (the paper's cost, then
  // density exponent 0.5) at targets whose alpha is below 1 (the probe's
  // lists narrowed, within one call and across calls, and the 10th
  // neighbours read off them) and between 1 and 2 (the size estimate's grid
  // handed to the run, and the second call's lists narrowed from the
  // first's): each run at its sigma is the reference run.
  const Model* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  for (uint32_t target : {10000u, 2000u}) {
    SubsampleCache cache;
    for (double exponent : {0.0, 0.5}) {
      SubsampleOptions o;
      o.target_points = target;
      o.density_exponent = exponent;
      auto r = Subsample(b->points, b->kmax, o, &cache);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      ASSERT_EQ(r->second_level_begin, r->removal_order.size());
      EXPECT_EQ(r->alpha < 1.0, target == 10000u) << r->alpha;
      const std::vector<double> k =
          exponent > 0 ? DensityWeighted(b->points, b->kmax, r->epsilon, exponent) : b->kmax;
      ExpectSameRun(*r, RunReference(b->points, k, r->sigma, r->epsilon, target, true));
    }
  }
}

TEST(SubsampleReferenceTest, BunnyCostsFallAndTargetsNest) {
  const Model* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  std::vector<std::vector<uint32_t>> kept;
  for (uint32_t target : {8000u, 3595u, 2000u, 1000u}) {
    SubsampleOptions o;
    o.alpha = 1.5;
    o.target_points = target;
    o.min_density = false;
    auto r = Subsample(b->points, b->kmax, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->kept.size(), target);
    for (size_t t = 1; t < r->removal_cost.size(); ++t) {
      ASSERT_LE(r->removal_cost[t], r->removal_cost[t - 1]) << "removal " << t;
    }
    kept.push_back(r->kept);
  }
  for (size_t a = 1; a < kept.size(); ++a) {
    EXPECT_TRUE(std::includes(kept[a - 1].begin(), kept[a - 1].end(), kept[a].begin(),
                              kept[a].end()))
        << kept[a].size() << " points are not a subset of " << kept[a - 1].size();
  }
}

}  // namespace
}  // namespace csrbf

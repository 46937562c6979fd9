#include "csrbf/subsample.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csrbf/support_size.h"
#include "tests/fit_curvature/shapes.h"

namespace csrbf {
namespace {

std::vector<double> MaxAbs(const testing::Shape& s) {
  std::vector<double> k;
  for (const auto& c : s.curvatures) k.push_back(MaxAbsCurvature(c));
  return k;
}

double C2(double r) { return r < 1 ? std::pow(1 - r, 4) * (4 * r + 1) : 0.0; }

TEST(SupportSizeTest, SquareGridIsFourThirdsOfTwoSpacings) {
  // On a square grid of spacing h the 10th nearest neighbour is at 2h
  // (4 at h, 4 at sqrt(2) h, 4 at 2h), so sigma_rec = 8/3 h away from the rim.
  const double h = 0.01;
  std::vector<Vec3> grid;
  for (int i = 0; i < 300; ++i)
    for (int j = 0; j < 300; ++j) grid.push_back({i * h, j * h, 0.5});
  auto s = RecommendedSupportSize(grid);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(*s, 8.0 / 3.0 * h, 0.01 * h);
  for (Vec3& p : grid) p = 1000.0 * p;
  auto s2 = RecommendedSupportSize(grid);
  ASSERT_TRUE(s2.ok());
  EXPECT_NEAR(*s2 / 1000.0, *s, 1e-12);
}

TEST(SupportSizeTest, RejectsTooFewOrCoincidentPoints) {
  std::vector<Vec3> few(10, Vec3{0, 0, 0});
  EXPECT_EQ(RecommendedSupportSize(few).status().code(), ErrorCode::kInvalidArgument);
  std::vector<Vec3> same(50, Vec3{1, 1, 1});
  EXPECT_EQ(RecommendedSupportSize(same).status().code(), ErrorCode::kInvalidArgument);
}

TEST(SubsampleTest, CostsOnlyFallAndTargetIsMet) {
  const auto s = testing::Sphere(1, 5000, testing::TestSeed(11));
  SubsampleOptions o;
  o.target_points = 1000;
  auto r = Subsample(s.points, MaxAbs(s), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->stop_reason, SubsampleResult::StopReason::kTargetReached);
  EXPECT_EQ(r->kept.size(), 1000u);
  EXPECT_EQ(r->removal_order.size(), 4000u);
  ASSERT_EQ(r->removal_cost.size(), 4000u);
  for (size_t t = 1; t < r->removal_cost.size(); ++t) {
    ASSERT_LE(r->removal_cost[t], r->removal_cost[t - 1]) << "removal " << t;
  }
  EXPECT_TRUE(std::is_sorted(r->kept.begin(), r->kept.end()));
  // kept and removed partition the input.
  std::vector<uint32_t> all = r->kept;
  all.insert(all.end(), r->removal_order.begin(), r->removal_order.end());
  std::sort(all.begin(), all.end());
  for (uint32_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], i);
}

TEST(SubsampleTest, SmallerTargetsAreNestedSubsets) {
  const auto s = testing::Torus(3, 1, 8000, testing::TestSeed(12));
  const auto k = MaxAbs(s);
  std::vector<std::vector<uint32_t>> kept;
  std::vector<uint32_t> longest_order;
  for (uint32_t target : {4000u, 2000u, 1000u, 500u}) {
    SubsampleOptions o;
    o.alpha = 1.5;
    o.target_points = target;
    o.min_density = false;
    auto r = Subsample(s.points, k, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->kept.size(), target);
    kept.push_back(r->kept);
    longest_order = r->removal_order;
  }
  for (size_t a = 1; a < kept.size(); ++a) {
    EXPECT_TRUE(std::includes(kept[a - 1].begin(), kept[a - 1].end(), kept[a].begin(),
                              kept[a].end()))
        << "the result at target " << kept[a].size() << " is not a subset of "
        << kept[a - 1].size();
  }
  // The reverse removal order refines the coarsest set into each finer one.
  std::vector<uint32_t> rebuilt = kept.back();
  for (size_t t = longest_order.size(); t-- > 8000 - 1000;) rebuilt.push_back(longest_order[t]);
  std::sort(rebuilt.begin(), rebuilt.end());
  EXPECT_EQ(rebuilt, kept[2]);
}

// Brute force: at every step the removed point must have the largest c of
// eq. 9 recomputed from scratch over the live points.
TEST(SubsampleTest, IncrementalCostsMatchBruteForce) {
  const auto s = testing::Cylinder(1, 3, 600, testing::TestSeed(13));
  std::vector<double> k = MaxAbs(s);
  for (size_t i = 0; i < k.size(); ++i) k[i] *= 1 + 0.5 * std::sin(3 * s.points[i].z);
  SubsampleOptions o;
  o.alpha = 1.7;
  o.epsilon_relative = 0.3;
  auto r = Subsample(s.points, k, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->stop_reason, SubsampleResult::StopReason::kMinimalDensity);
  const double sigma = r->sigma;
  std::vector<bool> alive(s.points.size(), true);
  auto cost = [&](size_t i, int* n_out) {
    double sum = 0;
    int n = 0;
    for (size_t j = 0; j < s.points.size(); ++j) {
      if (!alive[j]) continue;
      const double d = std::sqrt(SquaredDistance(s.points[i], s.points[j]));
      if (d < sigma) {
        ++n;
        sum += C2(d / sigma);
      }
    }
    *n_out = n;
    return n * sum / (r->epsilon + k[i]);
  };
  for (size_t t = 0; t < r->removal_order.size(); ++t) {
    const uint32_t m = r->removal_order[t];
    int nm;
    const double cm = cost(m, &nm);
    ASSERT_GE(nm, 2) << "removed an isolated point at step " << t;
    ASSERT_NEAR(cm, r->removal_cost[t], 1e-9 * cm) << "step " << t;
    for (size_t i = 0; i < s.points.size(); ++i) {
      if (!alive[i]) continue;
      int ni;
      const double ci = cost(i, &ni);
      if (ni >= 2) {
        ASSERT_LE(ci, cm * (1 + 1e-9)) << "step " << t << ": point " << i;
      }
    }
    alive[m] = false;
  }
  // Minimal density: every kept point is alone within sigma.
  for (uint32_t a : r->kept) {
    for (uint32_t b : r->kept) {
      if (a != b) {
        ASSERT_GE(std::sqrt(SquaredDistance(s.points[a], s.points[b])), sigma);
      }
    }
  }
}

TEST(SubsampleTest, MinimalDensityCountScalesAsOneOverAlphaSquared) {
  const auto s = testing::Sphere(1, 20000, testing::TestSeed(14));
  const auto k = MaxAbs(s);
  std::vector<size_t> kept;
  for (double alpha : {1.0, 2.0}) {
    SubsampleOptions o;
    o.alpha = alpha;
    auto r = Subsample(s.points, k, o);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->stop_reason, SubsampleResult::StopReason::kMinimalDensity);
    kept.push_back(r->kept.size());
  }
  const double ratio = static_cast<double>(kept[0]) / kept[1];
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

TEST(SubsampleTest, HigherCurvatureKeepsMorePoints) {
  const auto s = testing::Sphere(1, 10000, testing::TestSeed(15));
  std::vector<double> k(s.points.size());
  for (size_t i = 0; i < k.size(); ++i) k[i] = s.points[i].z > 0 ? 10.0 : 1.0;
  SubsampleOptions o;
  o.alpha = 1;
  o.epsilon_relative = 0.1;
  o.target_ratio = 0.2;
  auto r = Subsample(s.points, k, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kept.size(), 2000u);
  size_t upper = 0;
  for (uint32_t i : r->kept) upper += s.points[i].z > 0;
  EXPECT_GT(upper, 1300u) << "kept " << upper << " of 2000 in the high-curvature half";
}

TEST(SubsampleTest, ScalingByAThousandKeepsTheSameSet) {
  auto s = testing::Torus(3, 1, 6000, testing::TestSeed(16));
  std::vector<double> k = MaxAbs(s);
  for (size_t i = 0; i < k.size(); ++i) k[i] *= 1 + 0.3 * std::cos(5 * s.points[i].x);
  SubsampleOptions o;
  o.target_points = 1500;
  auto a = Subsample(s.points, k, o);
  for (Vec3& p : s.points) p = 1000.0 * p;
  for (double& v : k) v /= 1000.0;
  auto b = Subsample(s.points, k, o);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->sigma / 1000.0, a->sigma, 1e-12 * a->sigma);
  EXPECT_EQ(a->kept, b->kept);
}

TEST(SubsampleTest, AutomaticAlphaPutsMinimalDensityJustUnderTheTarget) {
  const auto s = testing::Sphere(1, 20000, testing::TestSeed(18));
  const auto k = MaxAbs(s);
  for (uint32_t target : {1000u, 3000u}) {
    SubsampleOptions o;  // alpha = 0: automatic
    o.target_points = target;
    auto r = Subsample(s.points, k, o);
    ASSERT_TRUE(r.ok());
    EXPECT_GT(r->alpha, 0.5);
    EXPECT_EQ(r->kept.size(), target);
    // At the chosen alpha the paper's rule reaches the target on its own...
    o.alpha = r->alpha;
    o.target_points = 0;
    auto m = Subsample(s.points, k, o);
    ASSERT_TRUE(m.ok());
    EXPECT_LE(m->kept.size(), target);
    // ... and not by a wide margin (the support is not needlessly large).
    EXPECT_GE(m->kept.size(), target / 2);
  }
}

TEST(SubsampleTest, GridModeMatchesStoredLists) {
  // max_neighbour_list_bytes = 0 forces the O(n)-memory path.
  const auto s = testing::Torus(3, 1, 5000, testing::TestSeed(19));
  const auto k = MaxAbs(s);
  SubsampleOptions o;
  o.alpha = 2;
  o.epsilon_relative = 0.5;
  o.target_points = 600;
  o.two_level = false;  // else the budget would switch to two levels
  auto a = Subsample(s.points, k, o);
  o.max_neighbour_list_bytes = 0;
  auto b = Subsample(s.points, k, o);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->removal_order, b->removal_order);
  ASSERT_EQ(a->removal_cost.size(), b->removal_cost.size());
  for (size_t t = 0; t < a->removal_cost.size(); ++t) {
    ASSERT_NEAR(a->removal_cost[t], b->removal_cost[t], 1e-12 * a->removal_cost[t]);
  }
}

// A budget between the alpha = 1 lists and the lists at the chosen alpha
// forces the two-level schedule (SubsampleOptions::two_level).
TEST(SubsampleTest, TwoLevelsAreTheAlphaOneRunThenEq9OnItsSurvivors) {
  const auto s = testing::Torus(3, 1, 12000, testing::TestSeed(20));
  std::vector<double> k = MaxAbs(s);
  for (size_t i = 0; i < k.size(); ++i) k[i] *= 1 + 0.4 * std::sin(4 * s.points[i].x);
  SubsampleOptions o;
  o.epsilon_relative = 0.5;
  o.target_points = 250;
  o.max_neighbour_list_bytes = 1200000;  // alpha 1 (~13 per point) fits, alpha ~3 not
  auto r = Subsample(s.points, k, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->alpha, 2.0);
  ASSERT_LT(r->second_level_begin, r->removal_order.size()) << "ran one level";
  EXPECT_EQ(r->kept.size(), 250u);
  // Level one is the alpha = 1 run to its minimal density.
  SubsampleOptions o1 = o;
  o1.alpha = 1;
  o1.target_points = 0;
  auto one = Subsample(s.points, k, o1);
  ASSERT_TRUE(one.ok());
  ASSERT_EQ(one->stop_reason, SubsampleResult::StopReason::kMinimalDensity);
  ASSERT_EQ(r->second_level_begin, one->removal_order.size());
  EXPECT_TRUE(std::equal(one->removal_order.begin(), one->removal_order.end(),
                         r->removal_order.begin()));
  // Level two is eq. 9 at sigma over the survivors, costs from scratch there.
  std::vector<Vec3> sub;
  std::vector<double> sub_k;
  for (uint32_t i : one->kept) {
    sub.push_back(s.points[i]);
    sub_k.push_back(k[i]);
  }
  SubsampleOptions o2 = o;
  o2.sigma = r->sigma;
  o2.epsilon_absolute = r->epsilon;
  auto two = Subsample(sub, sub_k, o2);
  ASSERT_TRUE(two.ok());
  ASSERT_EQ(two->removal_order.size(), r->removal_order.size() - r->second_level_begin);
  for (size_t t = 0; t < two->removal_order.size(); ++t) {
    ASSERT_EQ(one->kept[two->removal_order[t]], r->removal_order[r->second_level_begin + t]);
    ASSERT_EQ(two->removal_cost[t], r->removal_cost[r->second_level_begin + t]);
  }
  // Costs fall within each level; kept and removed partition the input.
  for (size_t t = 1; t < r->removal_cost.size(); ++t) {
    if (t == r->second_level_begin) continue;
    ASSERT_LE(r->removal_cost[t], r->removal_cost[t - 1]) << "removal " << t;
  }
  std::vector<uint32_t> all = r->kept;
  all.insert(all.end(), r->removal_order.begin(), r->removal_order.end());
  std::sort(all.begin(), all.end());
  for (uint32_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], i);
  // With the schedule off, the same options run one level.
  o.two_level = false;
  auto flat = Subsample(s.points, k, o);
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->second_level_begin, flat->removal_order.size());
  EXPECT_DOUBLE_EQ(flat->alpha, r->alpha);
}

TEST(SubsampleTest, TwoLevelSmallerTargetsAreNestedSubsets) {
  const auto s = testing::Torus(3, 1, 10000, testing::TestSeed(22));
  const auto k = MaxAbs(s);
  std::vector<std::vector<uint32_t>> kept;
  for (uint32_t target : {800u, 400u, 200u}) {
    SubsampleOptions o;
    o.alpha = 3;
    o.target_points = target;
    o.min_density = false;
    o.max_neighbour_list_bytes = 1000000;
    auto r = Subsample(s.points, k, o);
    ASSERT_TRUE(r.ok());
    ASSERT_LT(r->second_level_begin, r->removal_order.size());
    ASSERT_EQ(r->kept.size(), target);
    kept.push_back(r->kept);
  }
  for (size_t a = 1; a < kept.size(); ++a) {
    EXPECT_TRUE(std::includes(kept[a - 1].begin(), kept[a - 1].end(), kept[a].begin(),
                              kept[a].end()));
  }
}

// Above alpha 4 the levels are alpha = 1, 4, ... each to its minimal
// density over the previous survivors, then eq. 9 at sigma (subsample.h,
// SubsampleOptions::two_level): every level's supports hold few points.
TEST(SubsampleTest, WideAlphaRunsALevelAtEveryFactorOfFour) {
  const auto s = testing::Torus(3, 1, 12000, testing::TestSeed(23));
  const auto k = MaxAbs(s);
  SubsampleOptions o;
  o.alpha = 10;
  o.target_points = 20;
  auto r = Subsample(s.points, k, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->kept.size(), 20u);
  auto sub_run = [&](std::span<const uint32_t> subset, double sigma, uint32_t target) {
    std::vector<Vec3> sub;
    std::vector<double> sub_k;
    for (uint32_t i : subset) {
      sub.push_back(s.points[i]);
      sub_k.push_back(k[i]);
    }
    SubsampleOptions os;
    os.sigma = sigma;
    os.epsilon_absolute = r->epsilon;
    os.target_points = target;
    auto run = Subsample(sub, sub_k, os);
    EXPECT_TRUE(run.ok());
    for (uint32_t& i : run->kept) i = subset[i];
    for (uint32_t& i : run->removal_order) i = subset[i];
    return std::move(run).value();
  };
  std::vector<uint32_t> all(s.points.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  const double rec = r->sigma / 10;
  const SubsampleResult one = sub_run(all, 1.0 * rec, 0);
  const SubsampleResult four = sub_run(one.kept, 4.0 * rec, 0);
  ASSERT_GT(four.kept.size(), 20u) << "the alpha 4 level would be left out";
  const SubsampleResult last = sub_run(four.kept, r->sigma, 20);
  std::vector<uint32_t> order = one.removal_order;
  order.insert(order.end(), four.removal_order.begin(), four.removal_order.end());
  EXPECT_EQ(r->second_level_begin, order.size());
  order.insert(order.end(), last.removal_order.begin(), last.removal_order.end());
  EXPECT_EQ(r->removal_order, order);
  EXPECT_EQ(r->kept, last.kept);
}

// meet_target widens automatic alpha past its range until the count is met;
// without it the run stops at the minimal density above a tiny target.
TEST(SubsampleTest, MeetTargetWidensAlphaUntilTheCountIsMet) {
  const auto s = testing::Torus(3, 1, 12000, testing::TestSeed(24));
  const auto k = MaxAbs(s);
  SubsampleOptions o;
  o.target_points = 10;
  auto plain = Subsample(s.points, k, o);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->stop_reason, SubsampleResult::StopReason::kMinimalDensity);
  EXPECT_GT(plain->kept.size(), 10u);
  EXPECT_DOUBLE_EQ(plain->alpha, 4.0);
  o.meet_target = true;
  auto met = Subsample(s.points, k, o);
  ASSERT_TRUE(met.ok());
  EXPECT_EQ(met->kept.size(), 10u);
  EXPECT_EQ(met->stop_reason, SubsampleResult::StopReason::kTargetReached);
  EXPECT_GT(met->alpha, 4.0);
  // The same as asking for the widened alpha directly.
  SubsampleOptions direct;
  direct.target_points = 10;
  direct.alpha = met->alpha;
  auto d = Subsample(s.points, k, direct);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->kept, met->kept);
  EXPECT_EQ(d->removal_order, met->removal_order);
}

// SubsampleOptions::flat_curvature: on a planar input whose curvatures are
// an estimator's rounding noise, epsilon comes from the curvature of the
// sphere around the bounding box, not from the noise.
TEST(SubsampleTest, EpsilonOfAPlanarInputIsFlatAtTheModelsScale) {
  std::vector<Vec3> plane;
  std::vector<double> k;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      plane.push_back({i * 0.01, j * 0.01, 0});
      k.push_back(i == 50 ? 50.0 : 1e-12 * ((i + j) % 7));  // one curved line
    }
  const double diagonal = std::sqrt(2.0) * 0.99;
  SubsampleOptions o;
  o.target_points = 1000;
  auto floored = Subsample(plane, k, o);
  ASSERT_TRUE(floored.ok()) << floored.status().ToString();
  EXPECT_DOUBLE_EQ(floored->epsilon, o.epsilon_relative * 2 / diagonal);
  o.flat_curvature = 0;  // the median alone
  auto median = Subsample(plane, k, o);
  ASSERT_TRUE(median.ok()) << median.status().ToString();
  EXPECT_DOUBLE_EQ(median->epsilon, o.epsilon_relative * 3e-12);
  // Above the floor the median is used as before.
  for (double& v : k) v += 10;
  o.flat_curvature = 2;
  auto curved = Subsample(plane, k, o);
  ASSERT_TRUE(curved.ok()) << curved.status().ToString();
  EXPECT_DOUBLE_EQ(curved->epsilon, o.epsilon_relative * (10 + 3e-12));
}

TEST(SubsampleTest, RejectsBadOptions) {
  const auto s = testing::Sphere(1, 100, 17);
  const auto k = MaxAbs(s);
  SubsampleOptions o;
  o.target_points = 10;
  o.target_ratio = 0.5;
  EXPECT_EQ(Subsample(s.points, k, o).status().code(), ErrorCode::kInvalidArgument);
  o = {};
  o.min_density = false;
  EXPECT_EQ(Subsample(s.points, k, o).status().code(), ErrorCode::kInvalidArgument);
  o = {};
  o.alpha = -1;
  EXPECT_EQ(Subsample(s.points, k, o).status().code(), ErrorCode::kInvalidArgument);
  o = {};
  std::vector<double> short_k(k.begin(), k.end() - 1);
  EXPECT_EQ(Subsample(s.points, short_k, o).status().code(), ErrorCode::kInvalidArgument);
  std::vector<double> neg = k;
  neg[3] = -1;
  EXPECT_EQ(Subsample(s.points, neg, o).status().code(), ErrorCode::kInvalidArgument);
  o.flat_curvature = -1;
  EXPECT_EQ(Subsample(s.points, k, o).status().code(), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace csrbf

// RecommendedSupportSize (a kd-tree) and the subsampler's grid search of the
// same 10th-neighbour distances (or, for clustered input, its kd-tree
// fallback) must both give exactly an independent kd-tree search's
// distances over the same sampled queries, and their mean summed in the same
// order. And the exact radius threshold that the neighbour scans compare
// against.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "csrbf/ply.h"
#include "csrbf/support_size.h"
#include "fit/neighbours/kd_tree.h"
#include "fit/subsample/fixed_radius_neighbours.h"
#include "fit/subsample/tenth_neighbour.h"
#include "tests/fit_curvature/shapes.h"

namespace csrbf {
namespace {

size_t Stride(const std::vector<Vec3>& p) {
  return (p.size() + kSupportSizeMaxQueries - 1) / kSupportSizeMaxQueries;
}

std::vector<double> KdTreeSquaredDistances(const std::vector<Vec3>& p) {
  constexpr size_t k = kSupportSizeNeighbour + 1;
  const KdTree index(p, 16);
  uint32_t idx[k];
  double d2[k];
  std::vector<double> out;
  for (size_t i = 0; i < p.size(); i += Stride(p)) {
    const size_t found = index.Knn(p[i], k, idx, d2);
    out.push_back(d2[found - 1]);
  }
  return out;
}

double KdTreeReference(const std::vector<Vec3>& p) {
  double sum = 0;
  const std::vector<double> d2 = KdTreeSquaredDistances(p);
  for (double d : d2) sum += std::sqrt(d);
  return kSupportSizeFactor * (sum / static_cast<double>(d2.size()));
}

void ExpectExact(const std::vector<Vec3>& p, const char* what) {
  auto s = RecommendedSupportSize(p);
  ASSERT_TRUE(s.ok()) << what << ": " << s.status().ToString();
  EXPECT_EQ(*s, KdTreeReference(p)) << what;  // bit for bit, not near
  const std::vector<double> grid = subsample_internal::TenthNeighbourSquaredDistances(p, Stride(p));
  EXPECT_EQ(grid, KdTreeSquaredDistances(p)) << what;
}

TEST(SupportSizeGridTest, EqualsTheKdTreeOnShapes) {
  const uint64_t seed = testing::TestSeed(31);
  ExpectExact(testing::Sphere(1, 20000, seed).points, "sphere");
  ExpectExact(testing::Torus(3, 1, 30000, seed + 1).points, "torus");
  // Far more than kSupportSizeMaxQueries points: strided queries.
  ExpectExact(testing::Sphere(2, 70000, seed + 2).points, "large sphere");
  std::vector<Vec3> plane, line, dup;
  for (int i = 0; i < 150; ++i) {
    for (int j = 0; j < 150; ++j) plane.push_back({0.01 * i, 0.02 * j, 0.0});
  }
  ExpectExact(plane, "flat grid");
  for (int i = 0; i < 5000; ++i) line.push_back({0.0, 0.5 * i, 0.0});
  ExpectExact(line, "line");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 q{u(rng), u(rng), u(rng)};
    for (int c = 0; c < 1 + i % 4; ++c) dup.push_back(q);  // groups of up to 4 coincide
  }
  ExpectExact(dup, "duplicates");
}

TEST(SupportSizeGridTest, ClusterWithFarOutliersFallsBackToTheSameAnswer) {
  // The bounding box is set by the outliers, so the grid's cells are huge
  // and the cluster lands in one: the kd-tree answers.
  std::vector<Vec3> p = testing::Sphere(0.01, 20000, testing::TestSeed(32)).points;
  for (int i = 0; i < 12; ++i) p.push_back({1000.0 * (i % 2 ? 1 : -1), 50.0 * i, 7.0 * i});
  ExpectExact(p, "cluster and outliers");
  // Sparse regions: isolated points far apart need growing cubes.
  std::vector<Vec3> sparse = testing::Sphere(1, 5000, testing::TestSeed(33)).points;
  for (int i = 0; i < 40; ++i) sparse.push_back({3.0 + 0.7 * i, 0.3 * (i % 5), -2.0});
  ExpectExact(sparse, "sphere and a sparse line");
}

TEST(SupportSizeGridTest, EqualsTheKdTreeOnTheBunny) {
  auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
  if (!cloud.ok()) GTEST_SKIP() << "bunny.ply not available";
  ExpectExact(cloud->positions, "bunny");
}

TEST(RadiusThresholdTest, IsTheLargestSquaredDistanceInside) {
  std::mt19937_64 rng(testing::TestSeed(34));
  std::uniform_real_distribution<double> exponent(-30, 30);
  for (int trial = 0; trial < 2000; ++trial) {
    const double radius = std::pow(2.0, exponent(rng)) * (1 + 0.001 * (trial % 997));
    const double inv = 1.0 / radius;
    const double t = subsample_internal::RadiusThreshold(inv);
    ASSERT_LT(std::sqrt(t) * inv, 1.0) << radius;
    const double next = std::nextafter(t, std::numeric_limits<double>::infinity());
    ASSERT_FALSE(std::sqrt(next) * inv < 1.0) << radius;
  }
}

}  // namespace
}  // namespace csrbf

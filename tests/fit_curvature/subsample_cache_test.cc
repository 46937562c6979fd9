// SubsampleCache: a run with a cache is the run without one, bit for bit,
// whatever the cache already holds (other density exponents, other targets,
// other options, other points), on the encoder's settings where it is used:
// every shared model, the generated adaptive blob (decrowded) and a torus.
// And the 10th-neighbour distances behind the support size and the density
// weights are the kd-tree's, bit for bit.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/ply.h"
#include "csrbf/subsample.h"
#include "csrbf/support_size.h"
#include "fit/neighbours/kd_tree.h"
#include "fit/subsample/tenth_neighbour.h"
#include "tests/fit_curvature/same_run.h"
#include "tests/fit_curvature/shapes.h"
#include "tools/common/adaptive_blob.h"

namespace csrbf {
namespace {

using testing::ExpectSameRun;

struct Model {
  std::string name;
  std::vector<Vec3> points;
  std::vector<double> kmax;
};

Model WithCurvature(std::string name, std::vector<Vec3> points, const std::vector<Vec3>& normals) {
  MpuOptions o;
  o.threads = 2;
  auto k = EstimateCurvatures(points, normals, o);
  EXPECT_TRUE(k.ok()) << name << ": " << k.status().ToString();
  Model m{std::move(name), std::move(points), {}};
  if (k.ok()) m.kmax = MaxAbsCurvatures(*k);
  return m;
}

// The encoder's subsampling settings (codec/encode/selection.cc).
SubsampleOptions EncoderOptions(uint32_t target, double exponent) {
  SubsampleOptions o;
  o.target_points = target;
  o.min_density = true;
  o.meet_target = true;
  o.density_exponent = exponent;
  return o;
}

// One cache through every call on the model, in the encoder's order (the
// candidate exponents per target), then a small target (two levels: the
// first level's removals, which start from the cached setup, are in the
// result), a fixed alpha and a run without decrowding; each result against
// a fresh run without a cache.
void ExpectCacheChangesNothing(const Model& m, SubsampleCache* cache) {
  const uint32_t n = static_cast<uint32_t>(m.points.size());
  std::vector<SubsampleOptions> runs;
  for (uint32_t target : {2000u, 5000u, 10000u}) {
    if (target >= n * 8 / 10) continue;
    for (double exponent : {0.0, 0.5}) runs.push_back(EncoderOptions(target, exponent));
  }
  runs.push_back(EncoderOptions(n / 60, 0.5));
  SubsampleOptions fixed = EncoderOptions(n / 10, 0.5);
  fixed.alpha = 1.0;
  runs.push_back(fixed);
  SubsampleOptions paper = EncoderOptions(n / 5, 0);
  paper.crowded_neighbours = 0;
  runs.push_back(paper);
  for (const SubsampleOptions& o : runs) {
    const std::string what = m.name + " at " + std::to_string(o.target_points) + ", exponent " +
                             std::to_string(o.density_exponent) + ", alpha " +
                             std::to_string(o.alpha) + ", crowded " +
                             std::to_string(o.crowded_neighbours);
    auto with = Subsample(m.points, m.kmax, o, cache);
    auto without = Subsample(m.points, m.kmax, o);
    ASSERT_TRUE(with.ok() && without.ok()) << what;
    ExpectSameRun(*with, *without, what);
  }
}

TEST(SubsampleCache, SharedModelsAreUnchangedBitForBit) {
  SubsampleCache cache;  // one for all models: each new model empties it
  int models = 0;
  for (const char* name : {"bunny", "igea", "beetle-alt", "alligator", "cow", "spot", "teapot"}) {
    auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/" + name + ".ply");
    if (!cloud.ok() || cloud->normals.size() != cloud->positions.size()) continue;
    ++models;
    const Model m = WithCurvature(name, cloud->positions, cloud->normals);
    ASSERT_EQ(m.kmax.size(), m.points.size()) << name;
    ExpectCacheChangesNothing(m, &cache);
  }
  if (models == 0) GTEST_SKIP() << "no model in " << CSRBF_SHARED_DATA_DIR;
}

TEST(SubsampleCache, GeneratedShapesAreUnchangedBitForBit) {
  const shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(30000);
  const Model a = WithCurvature("adaptive blob", blob.positions, blob.normals);
  const testing::Shape torus = testing::Torus(3, 1, 20000, testing::TestSeed(5));
  const Model t = WithCurvature("torus", torus.points, torus.normals);
  ASSERT_EQ(a.kmax.size(), a.points.size());
  ASSERT_EQ(t.kmax.size(), t.points.size());
  SubsampleCache cache;
  ExpectCacheChangesNothing(a, &cache);
  ExpectCacheChangesNothing(t, &cache);
  // Back to the first points, and the same points in another buffer.
  const std::vector<Vec3> copy = a.points;
  const Model again{"adaptive blob, copied", copy, a.kmax};
  ExpectCacheChangesNothing(again, &cache);
  // A moved cache keeps working.
  SubsampleCache moved = std::move(cache);
  ExpectCacheChangesNothing(again, &moved);
}

// What a kd-tree's 11 nearest (the point itself included) give.
std::vector<double> KdTreeTenth(const std::vector<Vec3>& p, size_t stride) {
  constexpr size_t k = kSupportSizeNeighbour + 1;
  const KdTree index(p);
  uint32_t idx[k];
  double d2[k];
  std::vector<double> out;
  for (size_t i = 0; i < p.size(); i += stride) {
    const size_t found = index.Knn(p[i], k, idx, d2);
    out.push_back(found > 0 ? d2[found - 1] : 0.0);
  }
  return out;
}

TEST(TenthNeighbour, EqualsTheKdTreeBitForBit) {
  const uint64_t seed = testing::TestSeed(41);
  std::vector<std::vector<Vec3>> sets = {testing::Sphere(1, 20000, seed).points,
                                         testing::Torus(3, 1, 10000, seed + 1).points};
  // A dense cluster in a large box (the kd-tree answers), duplicates, and
  // fewer points than 11.
  std::vector<Vec3> cluster = testing::Sphere(1e-4, 5000, seed + 2).points;
  cluster.push_back({100, 100, 100});
  cluster.push_back({-100, 0, 0});
  sets.push_back(cluster);
  std::vector<Vec3> dup = testing::Sphere(1, 500, seed + 3).points;
  dup.insert(dup.end(), dup.begin(), dup.begin() + 200);
  sets.push_back(dup);
  // Density varying 100:1 (the crowded cells go on to finer grids).
  sets.push_back(shapes::MakeAdaptiveBlob(20000).positions);
  sets.push_back({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}});
  sets.push_back({{0.5, 0.5, 0.5}});
  for (size_t c = 0; c < sets.size(); ++c) {
    for (size_t stride : {size_t{1}, size_t{7}}) {
      const std::vector<double> got = subsample_internal::TenthNeighbourSquaredDistances(sets[c], stride);
      const std::vector<double> want = KdTreeTenth(sets[c], stride);
      ASSERT_EQ(got.size(), want.size()) << "set " << c;
      for (size_t q = 0; q < got.size(); ++q) {
        ASSERT_EQ(got[q], want[q]) << "set " << c << ", stride " << stride << ", query " << q;
      }
    }
  }
}

}  // namespace
}  // namespace csrbf

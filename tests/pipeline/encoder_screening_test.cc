// The encoder's input screening (codec/encode/outliers.h, orientation.h):
// gross outliers are found at every far distance and nothing else is (thin
// parts, flat and far-apart parts, the shared models); normals that point
// inward are found and flipped; and what Encode then writes and reports.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "codec/encode/orientation.h"
#include "codec/encode/outliers.h"
#include "csrbf/encoder.h"
#include "csrbf/psnr.h"
#include "tools/common/ply_input.h"

namespace csrbf {
namespace {

using encode_internal::FindGrossOutliers;
using encode_internal::kInvertedScore;
using encode_internal::OutwardScore;

constexpr double kPi = 3.14159265358979323846;

struct Cloud {
  std::vector<Vec3> p, n;
  void Add(const Vec3& point, const Vec3& normal) {
    p.push_back(point);
    n.push_back(normal);
  }
};

// Fibonacci sphere of radius r about c, outward normals.
void AddSphere(Cloud* c, int count, double r = 1, Vec3 center = {0, 0, 0}) {
  for (int i = 0; i < count; ++i) {
    const double z = 1 - (2.0 * i + 1) / count;
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    const double g = i * 0.6180339887498949;
    const double phi = 2 * kPi * (g - std::floor(g));
    const Vec3 u{rho * std::cos(phi), rho * std::sin(phi), z};
    c->Add(center + r * u, u);
  }
}

Cloud Sphere(int count) {
  Cloud c;
  AddSphere(&c, count);
  return c;
}

// Torus about z (ring 1, tube 0.35): closed and not convex.
Cloud Torus(int count) {
  Cloud c;
  for (int i = 0; i < count; ++i) {
    const double gu = i * 0.6180339887498949, gv = i * 0.7548776662466927;
    const double u = 2 * kPi * (gu - std::floor(gu)), v = 2 * kPi * (gv - std::floor(gv));
    const Vec3 nv{std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v)};
    const double rho = 1 + 0.35 * std::cos(v);
    c.Add({rho * std::cos(u), rho * std::sin(u), 0.35 * std::sin(v)}, nv);
  }
  return c;
}

std::vector<Vec3> Negated(std::vector<Vec3> v) {
  for (Vec3& x : v) x = -1.0 * x;
  return v;
}

std::string SharedData(const char* name) {
  return std::string(CSRBF_SHARED_DATA_DIR) + "/" + name;
}

// The shared models that are present, as csrbf-enc reads them.
std::vector<std::pair<std::string, tools::InputCloud>> SharedModels() {
  std::vector<std::pair<std::string, tools::InputCloud>> out;
  for (const char* name : {"bunny.ply", "igea.ply", "beetle-alt.ply", "alligator.ply", "cow.ply",
                           "spot.ply", "teapot.ply"}) {
    if (!std::filesystem::exists(SharedData(name))) continue;
    auto c = tools::LoadPointCloud(SharedData(name));
    EXPECT_TRUE(c.ok()) << name << ": " << c.status().ToString();
    if (c.ok()) out.emplace_back(name, std::move(c).value());
  }
  return out;
}

// A flat square grid of side*side points spaced 0.1 apart at z = 0.
Cloud Plate(int side) {
  Cloud c;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) c.Add({i * 0.1, j * 0.1, 0}, {0, 0, 1});
  return c;
}

TEST(GrossOutliers, OneStrayPointIsFoundAtEveryFarDistance) {
  for (double far : {5.0, 10.0, 100.0, 1e6, 1e30, 1e300}) {
    Cloud c = Sphere(3000);
    c.Add({far, 0.5 * far, -0.25 * far}, {0, 0, 1});
    const auto scan = FindGrossOutliers(c.p);
    ASSERT_EQ(scan.outliers.size(), 1u) << "at " << far;
    EXPECT_EQ(scan.outliers[0], 3000u);
    // Beyond the fences, which lie about 3.5 radii out.
    EXPECT_GT(scan.farthest, far - 4) << "at " << far;
    EXPECT_TRUE(std::isfinite(scan.farthest));
  }
  // Within the fences (quartile box +- 3 interquartile ranges, here 3.5 radii
  // from the centre) a point is not "gross": it costs the grid a bit or two
  // at most, and could be data.
  Cloud near = Sphere(3000);
  near.Add({2.5, 0, 0}, {1, 0, 0});
  EXPECT_TRUE(FindGrossOutliers(near.p).outliers.empty());
}

TEST(GrossOutliers, StrayClumpsAndSeveralPointsAreFound) {
  Cloud c = Sphere(3000);
  // A clump of 20 points (connected among themselves, not to the sphere),
  // two single points on opposite sides, one at the double range's edge.
  for (int i = 0; i < 20; ++i) c.Add({50 + 0.01 * i, 0, 0}, {1, 0, 0});
  c.Add({0, -40, 0}, {0, -1, 0});
  c.Add({0, 0, 1.7e308}, {0, 0, 1});
  const auto scan = FindGrossOutliers(c.p);
  EXPECT_EQ(scan.outliers.size(), 22u);
  for (uint32_t i : scan.outliers) EXPECT_GE(i, 3000u);
}

// Clean shapes with thin, flat and far-apart parts lose nothing.
TEST(GrossOutliers, CleanShapesWithThinFlatOrDistantPartsLoseNothing) {
  {
    // A sphere with a long thin spike (radius 0.02, five diameters long):
    // far outside the fences, but one chain with the sphere.
    Cloud c = Sphere(3000);
    for (int i = 0; i < 600; ++i) {
      const double t = 1 + 10.0 * i / 600, a = 2 * kPi * (i % 6) / 6;
      c.Add({t, 0.02 * std::cos(a), 0.02 * std::sin(a)}, {0, std::cos(a), std::sin(a)});
    }
    const auto scan = FindGrossOutliers(c.p);
    EXPECT_GT(scan.candidates, 0u) << "the spike should leave the fences";
    EXPECT_TRUE(scan.outliers.empty());
  }
  {
    // A flat plate (zero thickness: the isotropic scale keeps it inside).
    EXPECT_TRUE(FindGrossOutliers(Plate(60).p).outliers.empty());
  }
  {
    // Two objects far apart, 80% and 20%: the small one is a part, not
    // outliers (more than 1% of the input).
    Cloud c;
    AddSphere(&c, 2400);
    AddSphere(&c, 600, 1, {100, 0, 0});
    const auto scan = FindGrossOutliers(c.p);
    EXPECT_EQ(scan.candidates, 600u);
    EXPECT_TRUE(scan.outliers.empty());
  }
  {
    // A torus and a long thin rod (a handle): the rod's far end is out of
    // the fences and connected.
    Cloud c = Torus(4000);
    for (int i = 0; i < 800; ++i) c.Add({1.35 + 8.0 * i / 800, 0, 0}, {0, 0, 1});
    EXPECT_TRUE(FindGrossOutliers(c.p).outliers.empty());
  }
}

TEST(GrossOutliers, SharedModelsLoseNoPoint) {
  const auto models = SharedModels();
  if (models.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const auto& [name, c] : models) {
    const auto scan = FindGrossOutliers(c.positions);
    EXPECT_TRUE(scan.outliers.empty()) << name << ": " << scan.outliers.size();
    // Not even close: every point is inside the fences.
    EXPECT_EQ(scan.candidates, 0u) << name;
  }
}

TEST(GrossOutliers, EncodeLeavesThemOutAndSaysSo) {
  const Cloud clean = Sphere(3000);
  Cloud dirty = clean;
  dirty.Add({1e30, 0, 0}, {1, 0, 0});
  EncodeOptions o;
  EncodeReport rc, rd;
  auto a = Encode(clean.p, clean.n, o, &rc);
  auto b = Encode(dirty.p, dirty.n, o, &rd);
  ASSERT_TRUE(a.ok() && b.ok()) << b.status().ToString();
  EXPECT_EQ(*a, *b) << "the stray point changed the file";
  EXPECT_EQ(rd.input_points, 3001u);
  EXPECT_EQ(rd.outliers, 1u);
  EXPECT_TRUE(rd.outliers_removed);
  EXPECT_GT(rd.outlier_distance, 1e29);
  EXPECT_EQ(rd.points, 3000u);
  EXPECT_EQ(rd.psnr_db, rc.psnr_db);
  EXPECT_EQ(rc.outliers, 0u);
  EXPECT_FALSE(rc.outliers_removed);
}

TEST(GrossOutliers, KeptOutliersGiveAnHonestPsnr) {
  // Kept, a point 100 radii away sets the box and the grid; the PSNR's peak
  // stays the data's diagonal, so the figure shows the loss instead of
  // gaining 35 dB from the larger box.
  const Cloud clean = Sphere(3000);
  Cloud dirty = clean;
  dirty.Add({100, 50, 0}, {1, 0, 0});
  EncodeOptions o;
  o.remove_outliers = false;
  EncodeReport rc, rd;
  ASSERT_TRUE(Encode(clean.p, clean.n, o, &rc).ok());
  ASSERT_TRUE(Encode(dirty.p, dirty.n, o, &rd).ok());
  EXPECT_EQ(rd.outliers, 1u);
  EXPECT_FALSE(rd.outliers_removed);
  EXPECT_EQ(rd.points, 3001u);
  EXPECT_LT(rd.psnr_db, rc.psnr_db - 10) << "PSNR " << rd.psnr_db << " vs clean " << rc.psnr_db;
}

TEST(NormalOrientation, InvertedNormalsScoreNegativeOutwardPositive) {
  struct Case {
    const char* name;
    Cloud c;
  };
  Cloud half;  // an open hemisphere shell, z >= 0 (a scan from above)
  const Cloud full = Sphere(6000);
  for (size_t i = 0; i < full.p.size(); ++i)
    if (full.p[i].z >= 0) half.Add(full.p[i], full.n[i]);
  const Case cases[] = {{"sphere", Sphere(3000)}, {"torus", Torus(4000)}, {"hemisphere", half}};
  for (const Case& k : cases) {
    const double out = OutwardScore(k.c.p, k.c.n);
    const double in = OutwardScore(k.c.p, Negated(k.c.n));
    EXPECT_GT(out, 0.6) << k.name;
    EXPECT_LE(in, kInvertedScore) << k.name;
  }
  // A flat sheet has no outside: score 0 either way, nothing flipped.
  const Cloud plate = Plate(40);
  EXPECT_NEAR(OutwardScore(plate.p, plate.n), 0.0, 1e-12);
}

TEST(NormalOrientation, SharedModelsFaceOutAndFlippedOnesAreFound) {
  const auto models = SharedModels();
  if (models.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const auto& [name, c] : models) {
    const double out = OutwardScore(c.positions, c.normals);
    const double in = OutwardScore(c.positions, Negated(c.normals));
    EXPECT_GT(out, kInvertedScore) << name;
    // The alligator is flat (z = 0): no side to face, score 0.
    if (name == "alligator.ply") {
      EXPECT_NEAR(out, 0.0, 1e-9);
    } else {
      EXPECT_GT(out, 0.7) << name;
      EXPECT_LE(in, kInvertedScore) << name;
    }
  }
}

TEST(NormalOrientation, EncodeFlipsInvertedNormalsUnlessTold) {
  for (const Cloud& c : {Sphere(3000), Torus(4000)}) {
    const std::vector<Vec3> inward = Negated(c.n);
    EncodeOptions o;
    o.target_points = 1000;
    EncodeReport ro, ri;
    auto a = Encode(c.p, c.n, o, &ro);
    auto b = Encode(c.p, inward, o, &ri);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_FALSE(ro.normals_inverted);
    EXPECT_FALSE(ro.normals_flipped);
    EXPECT_TRUE(ri.normals_inverted);
    EXPECT_TRUE(ri.normals_flipped);
    EXPECT_LE(ri.normal_orientation, kInvertedScore);
    EXPECT_EQ(*a, *b) << "flipped back, the file is the outward one";
    o.fix_inverted_normals = false;
    EncodeReport rk;
    auto k = Encode(c.p, inward, o, &rk);
    ASSERT_TRUE(k.ok());
    EXPECT_TRUE(rk.normals_inverted);
    EXPECT_FALSE(rk.normals_flipped);
    EXPECT_NE(*k, *a);
  }
}

}  // namespace
}  // namespace csrbf

// Hostile geometry (issue 14): valid streams under header floats and shapes
// chosen to make the decoder's derived sizes overflow, its searches tie, or
// the evaluators' work explode. Every file is forged here
// (tests/common/forged_file.h). With CSRBF_WRITE_FUZZ_SEEDS=DIR set, the
// files are also written to DIR (seeds for fuzz/corpus/decode).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "csrbf/decoder.h"
#include "csrbf/mesh.h"
#include "tests/common/forged_file.h"

namespace csrbf {
namespace {

using testing::CubeCells;
using testing::ForgeFile;
using testing::ForgeHeader;
using testing::ForgeSpec;

void MaybeWriteSeed(const std::string& name, const Bytes& file) {
  const char* dir = std::getenv("CSRBF_WRITE_FUZZ_SEEDS");
  if (!dir) return;
  std::ofstream out(std::string(dir) + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
}

// n cells on a sphere of radius 2^(V-1) - 1 cells at V = 12, with their
// outward normals.
ForgeSpec SphereSpec(uint32_t n, const Header& h) {
  ForgeSpec s;
  s.header = h;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  std::vector<Cell> seen;
  for (uint32_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    const Vec3 d{r * std::cos(golden * i), r * std::sin(golden * i), z};
    const Cell c{uint32_t(2047.5 + 2000 * d.x), uint32_t(2047.5 + 2000 * d.y),
                 uint32_t(2047.5 + 2000 * d.z)};
    bool dup = false;
    for (size_t k = s.cells.size() > 64 ? s.cells.size() - 64 : 0; k < s.cells.size(); ++k)
      dup |= s.cells[k] == c;
    if (dup) continue;
    s.cells.push_back(c);
    s.normals.push_back(d);
  }
  return s;
}

// The two headers of issue 14 that hung every evaluator: refused by the
// spec §4.3 magnitude rule, at once.
TEST(HostileGeometry, HugeHeaderFloatsAreRejected) {
  const double big = 1.7e308;
  const Header a = ForgeHeader({-big, -big, -big}, {big, big, big}, big, 1.6e308);
  const Header b = ForgeHeader({0, 0, 0}, {1, 1, 1}, big, 1e308);
  int k = 0;
  for (const Header& h : {a, b}) {
    ForgeSpec s;
    s.header = h;
    s.cells = CubeCells(20);
    const Bytes file = ForgeFile(s);
    ASSERT_FALSE(file.empty());
    MaybeWriteSeed("huge-floats-" + std::to_string(k++), file);
    auto d = DecodeFile(file);
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.status().code(), ErrorCode::kCorrupt);
    EXPECT_NE(d.status().message().find("2^64"), std::string::npos) << d.status().ToString();
  }
}

// At the bound everything stays finite: decode, evaluate, mesh.
TEST(HostileGeometry, LargestValidFloatsDecodeAndEvaluate) {
  const Header h = ForgeHeader({-0x1p64, -0x1p64, -0x1p64}, {0x1p65, 0x1p65, 0x1p65}, 0x1p64,
                               0x1p63);
  const Bytes file = ForgeFile(SphereSpec(500, h));
  MaybeWriteSeed("largest-valid-floats", file);
  auto d = DecodeFile(file);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  for (const Vec3& c : d->centers) ASSERT_TRUE(std::isfinite(c.x + c.y + c.z));
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  std::vector<double> v(d->positions.size());
  std::vector<Vec3> g(d->positions.size());
  ASSERT_TRUE(f->EvaluateMany(d->positions, v, g).ok());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(std::isfinite(v[i])) << i;
  MeshOptions mo;
  mo.resolution = 16;
  MeshWork work;
  auto mesh = ExtractMesh(*f, d->positions, mo, &work);
  if (!mesh.ok()) {
    EXPECT_EQ(mesh.status().code(), ErrorCode::kLimitExceeded);
  }
  EXPECT_LE(work.center_tests, MeshLimitsFor(mo).center_tests + f->size());
}

// The smallest valid support (sigma two units of the smallest subnormal,
// delta one): 1.25 times it rounds back to itself, and the evaluator's
// cell-size loop spun on it.
TEST(HostileGeometry, SmallestSigmaEvaluates) {
  const Bytes file = ForgeFile(SphereSpec(300, ForgeHeader({-1, -1, -1}, {2, 2, 2}, 1e-323, 5e-324)));
  MaybeWriteSeed("smallest-sigma", file);
  auto d = DecodeFile(file);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  Vec3 g;
  EXPECT_EQ(f->ValueAndGradient(d->positions[0], &g), 0.0);  // no center within sigma
  EXPECT_EQ(g, Vec3{});
  MeshOptions mo;
  mo.resolution = 16;
  auto mesh = ExtractMesh(*f, d->positions, mo);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_TRUE(mesh->triangles.empty());
}

// A zero extent puts every point in one place; a huge bbox_min with a unit
// extent collapses the cells to a few doubles. Both decode (the normal
// predictor's neighbour rows used to be quadratic there: 50,000 points took
// 5 s, 1,000,000 about 35 minutes).
TEST(HostileGeometry, CoincidentPositionsDecode) {
  const uint32_t n = 60000;
  for (int variant = 0; variant < 2; ++variant) {
    const Header h = variant == 0 ? ForgeHeader({1, 2, 3}, {0, 0, 0}, 1, 0.5)
                                  : ForgeHeader({0x1p60, -0x1p60, 0x1p60}, {1, 1, 1}, 1, 0.5);
    ForgeSpec s;
    s.header = h;
    s.cells = CubeCells(n);
    const Bytes file = ForgeFile(s);
    ASSERT_FALSE(file.empty());
    if (variant == 0) MaybeWriteSeed("zero-extent", file);
    auto d = DecodeFile(file);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    EXPECT_EQ(d->positions.size(), n);
    EXPECT_EQ(d->positions[0], d->positions[n - 1]);
  }
}

// Issue 14: 1,100 optional chunks before the streams; every one is listed,
// by the decoder and by ListChunks (which stopped at 1,024).
TEST(HostileGeometry, ManyOptionalChunksAreAllListed) {
  ForgeSpec s;
  s.header = ForgeHeader({0, 0, 0}, {1, 1, 1}, 0.5, 0.05);
  s.cells = CubeCells(30);
  s.optional_chunks = 1100;
  const Bytes file = ForgeFile(s);
  MaybeWriteSeed("many-chunks", file);
  auto d = DecodeFile(file);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->chunks.size(), 1100u + 5u);  // HEAD, POSN, NORM, COEF, DONE (once)
  const ContainerSummary listing = ListChunks(file);
  EXPECT_TRUE(listing.problem.ok()) << listing.problem.ToString();
  EXPECT_EQ(listing.chunks.size(), 1105u);
  const ContainerSummary capped = ListChunks(file, 100);
  EXPECT_EQ(capped.problem.code(), ErrorCode::kLimitExceeded);  // never silent
}

// Sigma larger than the model: every evaluation tests all 2N centers. At
// the default limits of a resolution the mesh stops at its center tests
// (the limit follows R^2, not the file), one evaluation past it at most; a
// raised limit meshes a small case.
TEST(HostileGeometry, HugeSigmaMeshStopsAtItsWorkLimit) {
  // sigma just above the model's size: the mesh grid still follows the
  // model (it follows max(model, sigma)), and every evaluation tests all.
  // 20,000 points: each evaluation tests 40,000 centers, some 150 times what
  // a real scan's does.
  const Bytes file = ForgeFile(SphereSpec(20000, ForgeHeader({-1, -1, -1}, {2, 2, 2}, 2.5, 0.01)));
  MaybeWriteSeed("huge-sigma", file);
  auto d = DecodeFile(file);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok());
  const uint64_t all = 2 * d->positions.size();
  uint64_t one = 0;
  (void)f->Value(d->positions[0], &one);
  EXPECT_EQ(one, all);  // every center in reach
  MeshOptions mo;
  mo.resolution = 16;
  MeshWork work;
  auto mesh = ExtractMesh(*f, d->positions, mo, &work);
  const uint64_t limit = MeshLimitsFor(mo).center_tests;
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(mesh.status().message().find("center tests"), std::string::npos);
  EXPECT_GT(work.center_tests, limit);
  EXPECT_LE(work.center_tests, limit + all);
  std::printf("R = 16: stopped after %llu evaluations, %llu center tests (limit %llu)\n",
              (unsigned long long)work.evaluations, (unsigned long long)work.center_tests,
              (unsigned long long)limit);
  mo.resolution = 8;
  mo.max_center_tests = 0;
  EXPECT_EQ(ExtractMesh(*f, d->positions, mo).status().code(), ErrorCode::kLimitExceeded);
  mo.max_center_tests = 64 * MeshLimitsFor(mo).center_tests;
  mesh = ExtractMesh(*f, d->positions, mo, &work);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_FALSE(mesh->triangles.empty());
  EXPECT_GT(work.center_tests, MeshLimitsFor(MeshOptions{.resolution = 8}).center_tests);
  std::printf("R = 8, limit raised: meshed with %llu evaluations, %llu center tests\n",
              (unsigned long long)work.evaluations, (unsigned long long)work.center_tests);
  // Evaluation at points of the caller's: bounded per query the same way.
  std::vector<double> v(d->positions.size());
  EXPECT_EQ(f->EvaluateMany(d->positions, v, {}, 2, 100 * d->positions.size()).code(),
            ErrorCode::kLimitExceeded);
}

// Coefficients that cancel (partners on their centers, delta = 5e-324, lambda
// +1 and -1) leave only rounding noise: sign changes everywhere. It gave
// 5,000,000 triangles at resolution 128 from 9.8 KB; now the triangle limit
// of the resolution stops it; raised limits mesh a small case.
TEST(HostileGeometry, CancellingCoefficientsMeshStopsAtItsLimit) {
  const Bytes file = ForgeFile(SphereSpec(2000, ForgeHeader({-1, -1, -1}, {2, 2, 2}, 0.3, 5e-324)));
  MaybeWriteSeed("cancelling-coefficients", file);
  auto d = DecodeFile(file);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok());
  MeshOptions mo;
  mo.resolution = 48;
  MeshWork work;
  auto mesh = ExtractMesh(*f, d->positions, mo, &work);
  ASSERT_FALSE(mesh.ok());
  std::printf("%s; %llu cells, %llu evaluations, %llu center tests\n",
              mesh.status().ToString().c_str(), (unsigned long long)work.cells,
              (unsigned long long)work.evaluations, (unsigned long long)work.center_tests);
  EXPECT_EQ(mesh.status().code(), ErrorCode::kLimitExceeded) << mesh.status().ToString();
  EXPECT_NE(mesh.status().message().find("triangles"), std::string::npos);
  const MeshLimits limits = MeshLimitsFor(mo);
  EXPECT_LE(work.cells, limits.cells);
  EXPECT_LE(work.center_tests, limits.center_tests + 2 * d->positions.size());
  mo.resolution = 24;
  EXPECT_EQ(ExtractMesh(*f, d->positions, mo).status().code(), ErrorCode::kLimitExceeded);
  mo.max_triangles = 64 * MeshLimitsFor(mo).triangles;
  mo.max_cells = 64 * MeshLimitsFor(mo).cells;
  mo.max_center_tests = 64 * MeshLimitsFor(mo).center_tests;
  mesh = ExtractMesh(*f, d->positions, mo, &work);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_GT(mesh->triangles.size(), MeshLimitsFor(MeshOptions{.resolution = 24}).triangles);
}

}  // namespace
}  // namespace csrbf

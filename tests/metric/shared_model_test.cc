// The exact metric end to end on a shared scan (the bunny, with its faces):
// an encoded file measured by the encoder and again from the decoded file,
// with properties that hold whatever the figures are (the exact forward
// PSNR need not be below the paper's Taubin figure, so that is not asserted).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/exact_error.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

const PointCloud* Bunny() {
  static const PointCloud* cloud = [] () -> const PointCloud* {
    const std::string path = std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply";
    if (!std::filesystem::exists(path)) return nullptr;
    PlyReadOptions o;
    o.keep_triangles = true;
    auto c = ReadPlyFile(path, o);
    return c.ok() ? new PointCloud(std::move(c).value()) : nullptr;
  }();
  return cloud;
}

ExactErrorOptions QuickOptions() {
  ExactErrorOptions o;
  o.mesh_resolution = 128;  // the figures barely move with it (see exact_error.h)
  o.reverse_samples = 20000;
  return o;
}

void ExpectOrdered(const DistanceStats& s, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_GT(s.count, 0u);
  EXPECT_GE(s.mean, 0);
  EXPECT_LE(s.mean, s.rms * (1 + 1e-12));
  EXPECT_LE(s.rms, s.max);
  EXPECT_LE(s.p99, s.max);
  EXPECT_GE(s.psnr_db, s.rms_psnr_db - 1e-9);
  EXPECT_TRUE(std::isfinite(s.psnr_db));
}

struct Encoded {
  Bytes file;
  EncodeReport report;
};

// The exact error of the encoded file measured from the file alone, as
// csrbf-info does.
Result<ExactErrorReport> MeasureDecoded(const Encoded& e, const ReferenceSurface& reference,
                                        const ExactErrorOptions& o) {
  CSRBF_ASSIGN_OR_RETURN(DecodedFile decoded, DecodeFile(e.file));
  CSRBF_ASSIGN_OR_RETURN(Implicit f, decoded.MakeImplicit());
  return MeasureExactError(f, decoded.positions, reference, o);
}

const Encoded* BunnyAt2000() {
  static const Encoded* e = []() -> const Encoded* {
    const PointCloud* b = Bunny();
    if (!b) return nullptr;
    EncodeOptions o;
    o.target_points = 2000;
    o.measure_exact_error = true;
    o.exact_error = QuickOptions();
    o.input_triangles = b->triangles;
    auto* out = new Encoded;
    auto file = Encode(b->positions, b->normals, o, &out->report);
    EXPECT_TRUE(file.ok()) << file.status().ToString();
    if (file.ok()) out->file = std::move(file).value();
    return out;
  }();
  return e;
}

TEST(ExactErrorBunny, EncoderFiguresAreConsistent) {
  const Encoded* e = BunnyAt2000();
  if (!e) GTEST_SKIP() << "no " << CSRBF_SHARED_DATA_DIR << "/bunny.ply";
  const EncodeReport& rep = e->report;
  ASSERT_TRUE(rep.exact_measured) << rep.exact_error_status;
  const ExactErrorReport& x = rep.exact;
  EXPECT_EQ(x.input_points, Bunny()->positions.size());
  EXPECT_EQ(x.forward_points, x.input_points);  // below the default cap
  EXPECT_EQ(x.forward.count + x.forward_unreachable, x.forward_points);
  EXPECT_EQ(x.forward_with_penalty.count, x.forward_points);
  EXPECT_EQ(x.reverse.count, 20000u);
  EXPECT_STREQ(x.reverse_reference, "mesh");
  EXPECT_EQ(x.mesh_resolution, 128);
  EXPECT_GT(x.mesh_triangles, 100000u);
  EXPECT_NEAR(x.peak, 0.2502, 1e-3);  // the bunny's bounding-box diagonal
  ExpectOrdered(x.forward, "forward");
  ExpectOrdered(x.reverse, "reverse");
  ExpectOrdered(x.forward_mesh, "forward to the mesh");
  EXPECT_EQ(x.symmetric_rms, std::max(x.forward.rms, x.reverse.rms));
  EXPECT_EQ(x.hausdorff, std::max(x.forward.max, x.reverse.max));
  EXPECT_NEAR(x.symmetric_psnr_db, 20 * std::log10(x.peak / x.symmetric_rms), 1e-9);
  // Nearly every point projects; the raw mesh distance agrees with the
  // exact one to the mesh's chord error (measured 0.7 dB at 128 without
  // vertex refinement, 0.07 dB at 256).
  EXPECT_GT(x.forward_projected, x.forward_points * 99 / 100);
  EXPECT_LT(std::fabs(x.forward_mesh.rms_psnr_db - x.forward.rms_psnr_db), 1.5);
  EXPECT_LT(x.reverse_unprojected, x.reverse.count / 100);
}

// csrbf-info measures from the file alone: the same figures, bit for bit,
// whatever the thread count.
TEST(ExactErrorBunny, DecodedFileGivesTheEncodersFiguresOnAnyThreadCount) {
  const Encoded* e = BunnyAt2000();
  if (!e) GTEST_SKIP() << "no bunny.ply";
  const PointCloud& b = *Bunny();
  for (int threads : {1, 2}) {
    ExactErrorOptions o = QuickOptions();
    o.threads = threads;
    auto r = MeasureDecoded(*e, {b.positions, b.normals, b.triangles}, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const ExactErrorReport& x = e->report.exact;
    EXPECT_EQ(r->forward.rms, x.forward.rms);
    EXPECT_EQ(r->forward.mean, x.forward.mean);
    EXPECT_EQ(r->forward.p99, x.forward.p99);
    EXPECT_EQ(r->forward.max, x.forward.max);
    EXPECT_EQ(r->reverse.rms, x.reverse.rms);
    EXPECT_EQ(r->reverse.max, x.reverse.max);
    EXPECT_EQ(r->hausdorff, x.hausdorff);
  }
}

TEST(ExactErrorBunny, CapTakesAnEvenSubsetAndPointInputUsesTheNormals) {
  const Encoded* e = BunnyAt2000();
  if (!e) GTEST_SKIP() << "no bunny.ply";
  const PointCloud& b = *Bunny();
  ExactErrorOptions o = QuickOptions();
  o.max_forward_points = 5000;
  auto r = MeasureDecoded(*e, {b.positions, b.normals, {}}, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->forward_points, 5000u);
  EXPECT_EQ(r->input_points, b.positions.size());
  EXPECT_STREQ(r->reverse_reference, "points-with-normals");
  // An even subset of a scan estimates the whole's figures closely.
  const ExactErrorReport& all = e->report.exact;
  EXPECT_NEAR(r->forward.rms_psnr_db, all.forward.rms_psnr_db, 0.5);
  EXPECT_NEAR(r->forward.psnr_db, all.forward.psnr_db, 0.5);
  // The scan's points with their discs stand for its mesh: the reverse
  // figures are close. The discs shorten the gaps over the scan's holes by
  // their radius, so they score a little better (measured: RMS-based 55.08
  // against 53.75 dB, mean-based see the message).
  EXPECT_NEAR(r->reverse.rms_psnr_db, all.reverse.rms_psnr_db, 2.0)
      << "mean-based " << r->reverse.psnr_db << " against " << all.reverse.psnr_db;
  EXPECT_NEAR(r->reverse.psnr_db, all.reverse.psnr_db, 2.0);
}

}  // namespace
}  // namespace csrbf

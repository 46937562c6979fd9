// EncodeOptions::density_exponent (automatic): on the generated adaptive
// blob (density 1..100, the detail where it is dense) the encoder picks the
// density-weighted cost, which beats both the paper's cost and a uniform
// random subset of the same size fitted the same way, on the paper's PSNR
// and on the exact forward error; the explicit paper's cost still gives
// the paper's selection.
#include <gtest/gtest.h>

#include <vector>

#include "codec/encode/pipeline.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/exact_error.h"
#include "csrbf/psnr.h"
#include "tools/common/adaptive_blob.h"

namespace csrbf {
namespace {

ExactErrorOptions CheapExact() {
  ExactErrorOptions o;
  o.mesh_resolution = 128;
  o.reverse_samples = 1000;
  return o;
}

double ExactForwardRmsPsnr(const Bytes& file, const shapes::AdaptiveBlob& blob, double peak) {
  auto decoded = DecodeFile(file);
  EXPECT_TRUE(decoded.ok());
  if (!decoded.ok()) return 0;
  auto f = decoded->MakeImplicit();
  EXPECT_TRUE(f.ok());
  if (!f.ok()) return 0;
  ExactErrorOptions o = CheapExact();
  o.peak = peak;
  auto r = MeasureExactError(*f, decoded->positions, {blob.positions, blob.normals, {}}, o);
  EXPECT_TRUE(r.ok());
  return r.ok() ? r->forward.rms_psnr_db : 0;
}

TEST(DensitySelection, AdaptiveBlobBeatsPaperCostAndRandomSubset) {
  const shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(20000);
  const double peak = BoundingBoxDiagonal(blob.positions);
  constexpr uint32_t kCount = 2000;

  // The interpolating fit: the test is of the selection, and least squares
  // over every input point narrows every subset's gap (and doubles the time).
  EncodeOptions interpolating;
  interpolating.fit = FitMethod::kInterpolate;
  EncodeOptions automatic = interpolating;
  automatic.target_points = kCount;
  automatic.measure_exact_error = true;
  automatic.exact_error = CheapExact();
  EncodeReport ours;
  auto ours_file = Encode(blob.positions, blob.normals, automatic, &ours);
  ASSERT_TRUE(ours_file.ok()) << ours_file.status().ToString();
  ASSERT_TRUE(ours.exact_measured) << ours.exact_error_status;
  EXPECT_EQ(ours.density_exponent, 0.5);
  EXPECT_EQ(ours.points, kCount);

  EncodeOptions paper = automatic;
  paper.density_exponent = 0;
  EncodeReport theirs;
  auto paper_file = Encode(blob.positions, blob.normals, paper, &theirs);
  ASSERT_TRUE(paper_file.ok());
  ASSERT_TRUE(theirs.exact_measured);
  EXPECT_EQ(theirs.density_exponent, 0);

  // A uniform random subset of the same size, fitted the same way.
  const std::vector<uint32_t> random = encode_internal::UniformSubset(blob.positions.size(), kCount);
  EncodeReport rand_rep;
  auto rand_file = encode_internal::EncodeKept(blob.positions, blob.normals, random, interpolating,
                                               &rand_rep, nullptr, peak);
  ASSERT_TRUE(rand_file.ok());
  const double rand_exact = ExactForwardRmsPsnr(*rand_file, blob, peak);

  // Measured (20,000 points, 2,000 kept): paper's PSNR 77.6 ours, 72.1 the
  // paper's cost, 68.7 random; exact forward RMS PSNR 73.1, 68.1, 63.1.
  // The margins leave room for other libms.
  EXPECT_GT(ours.psnr_db, theirs.psnr_db + 3.0);
  EXPECT_GT(ours.psnr_db, rand_rep.psnr_db + 5.0);
  EXPECT_GT(ours.exact.forward.rms_psnr_db, theirs.exact.forward.rms_psnr_db + 2.0);
  EXPECT_GT(ours.exact.forward.rms_psnr_db, rand_exact + 3.0);
  std::printf("paper PSNR: ours %.2f, paper's cost %.2f, random %.2f; exact forward RMS PSNR: "
              "ours %.2f, paper's cost %.2f, random %.2f\n",
              ours.psnr_db, theirs.psnr_db, rand_rep.psnr_db, ours.exact.forward.rms_psnr_db,
              theirs.exact.forward.rms_psnr_db, rand_exact);
}

// The automatic choice only picks among whole encodes: the file it keeps is
// byte for byte the file of the explicit exponent it reports.
TEST(DensitySelection, AutomaticKeepsTheBetterCandidateFile) {
  const shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(8000);
  EncodeOptions automatic;
  automatic.target_points = 800;
  EncodeReport chosen;
  auto file = Encode(blob.positions, blob.normals, automatic, &chosen);
  ASSERT_TRUE(file.ok());
  double best = -1e9;
  for (double e : encode_internal::kCandidateDensityExponents) {
    EncodeOptions o = automatic;
    o.density_exponent = e;
    EncodeReport r;
    auto f = Encode(blob.positions, blob.normals, o, &r);
    ASSERT_TRUE(f.ok());
    if (e == chosen.density_exponent) {
      EXPECT_EQ(*f, *file);
      EXPECT_EQ(r.psnr_db, chosen.psnr_db);
    }
    best = std::max(best, r.psnr_db);
  }
  EXPECT_EQ(chosen.psnr_db, best);
}

}  // namespace
}  // namespace csrbf

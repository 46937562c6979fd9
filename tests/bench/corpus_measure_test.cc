// The corpus's "ours" is what the encoder writes for --points N (the staged
// API run as Encode runs it), and the uniform random subset goes through the
// same fitting stage but is another surface.
#include "tools/bench/corpus_measure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "csrbf/encoder.h"
#include "csrbf/psnr.h"
#include "tools/common/builtin_shapes.h"

namespace csrbf::bench {
namespace {

// A generated shape of about `vertices` vertices as the corpus loads a model.
void GeneratedModel(const std::string& name, CorpusModel* model, size_t vertices = 2000) {
  auto shape = tools::GenerateShape(name, vertices);
  ASSERT_TRUE(shape.ok()) << shape.status().ToString();
  model->entry = {name, "builtin:" + name, ""};
  model->positions = shape->positions;
  model->normals = shape->normals;
  model->triangles = shape->triangles;
  model->peak = BoundingBoxDiagonal(model->positions);
}

TEST(CorpusMeasure, OursIsTheEncodersFileForACount) {
  CorpusModel model;
  ASSERT_NO_FATAL_FAILURE(GeneratedModel("adaptive", &model));
  CorpusConfig config;
  config.quick = true;  // coarse metric: this test is about the file
  config.threads = 1;
  ModelRun run(model, config, ::testing::TempDir());
  const CorpusSize size{300, "15%"};
  const MeasuredSurface& ours = run.Ours(size);
  ASSERT_TRUE(ours.ok) << ours.error;

  EncodeOptions o;
  o.target_points = size.points;
  EncodeReport rep;
  auto file = Encode(model.positions, model.normals, o, &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(ours.bytes, file->size());
  EXPECT_EQ(ours.points, rep.points);
  // The same decoded function, the same points, the same peak.
  EXPECT_DOUBLE_EQ(ours.quality.paper_psnr_db, rep.psnr_db);

  const MeasuredSurface& random = run.Random(size);
  ASSERT_TRUE(random.ok) << random.error;
  EXPECT_EQ(random.points, size.points);
  EXPECT_NE(random.quality.paper_psnr_db, ours.quality.paper_psnr_db);
  // Both directions and the symmetric figure are consistent: the symmetric
  // figure is the worse RMS, and an RMS is never below the mean.
  for (const MeasuredSurface* m : {&ours, &random}) {
    const ExactErrorReport& e = m->quality.exact;
    EXPECT_LE(e.forward.rms_psnr_db, e.forward.psnr_db + 1e-9);
    EXPECT_LE(e.reverse.rms_psnr_db, e.reverse.psnr_db + 1e-9);
    EXPECT_NEAR(e.symmetric_psnr_db, std::min(e.forward.rms_psnr_db, e.reverse.rms_psnr_db), 1e-9);
    EXPECT_GE(e.hausdorff, std::max(e.forward.max, e.reverse.max) - 1e-12);
  }
}

// Issue 15 item 4 where it failed: the CAD shape's faces are planar, so at
// 20,000 vertices the median curvature is the MPU's rounding noise (0.18
// against 6 to 7 at 2,000 to 10,000 vertices, diagonal 1), and epsilon
// relative to it (before SubsampleOptions::flat_curvature) emptied the faces
// beside the edges: the encoder's file at 1,000 points scored 54.98 dB on
// the paper's figure against the random subset's 55.48. With the floor:
// 56.85 dB, and 52.8 against 50.2 dB exact forward. Both with the
// interpolating fit, as measured then: the test is of the selection (with
// the default least squares the random subset gains more, BENCHMARKS.md
// "Defaults: least squares, 14-bit coefficients, 4-bit normals").
TEST(CorpusMeasure, OursIsNotBehindARandomSubsetOnTheCadShape) {
  CorpusModel model;
  ASSERT_NO_FATAL_FAILURE(GeneratedModel("cad", &model, 20000));
  CorpusConfig config;
  config.quick = true;  // coarse mesh; the forward distances are projections onto f = 0
  config.threads = 2;
  ModelRun run(model, config, ::testing::TempDir());
  const CorpusSize size{1000, "5%"};
  CodingSetting interpolating;
  interpolating.name = "interpolate";
  interpolating.fit = FitMethod::kInterpolate;
  const MeasuredSurface& ours = run.Ours(size, interpolating);
  const MeasuredSurface& random = run.Random(size, 1, interpolating);
  ASSERT_TRUE(ours.ok) << ours.error;
  ASSERT_TRUE(random.ok) << random.error;
  EXPECT_GE(ours.quality.paper_psnr_db, random.quality.paper_psnr_db);
  EXPECT_GE(ours.quality.exact.forward.rms_psnr_db, random.quality.exact.forward.rms_psnr_db);
}

// Far from the origin the baselines get the model centered: VTK's float32
// points and the float32 PLY draco_encoder reads would otherwise step by
// 0.06 at 1e6 (about 47 dB on this torus) and measure float32, not Draco.
TEST(CorpusMeasure, DracoMeshFarFromTheOriginIsNotLimitedByFloat32) {
  if (std::system("command -v draco_encoder >/dev/null 2>&1") != 0) GTEST_SKIP() << "no draco_encoder";
  CorpusModel model;
  ASSERT_NO_FATAL_FAILURE(GeneratedModel("far", &model));
  CorpusConfig config;
  config.quick = true;
  config.threads = 1;
  ModelRun run(model, config, ::testing::TempDir());
  std::string note;
  const std::vector<MeasuredSurface> draco = run.DracoMeshes(&note);
  int full = 0;
  for (const MeasuredSurface& m : draco) {
    ASSERT_TRUE(m.ok) << m.error;
    if (m.size != "full") continue;
    ++full;
    // qp 10 over a diagonal of 3.9: steps of 0.004, about 70 dB.
    EXPECT_GT(m.quality.exact.forward.rms_psnr_db, 60) << m.setting;
    EXPECT_EQ(m.points, model.positions.size());
  }
  EXPECT_EQ(full, 1) << note;
}

}  // namespace
}  // namespace csrbf::bench

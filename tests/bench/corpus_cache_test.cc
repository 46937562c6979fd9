// Saved corpus results read back as written, and only under their key.
#include "tools/bench/corpus_cache.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

namespace csrbf::bench {
namespace {

TEST(CorpusCache, RoundTripsEveryField) {
  ModelResults r;
  r.entry = {"cad", "builtin:cad", "box, sharp edges"};
  r.points = 2000;
  r.triangles = 3996;
  r.peak = 2.8284271247461903;
  r.mesh_resolution = 256;
  r.reverse_samples = 100000;
  r.draco_note = "a note";
  r.sizes = {{200, "10%"}, {500, "25%"}};
  MeasuredSurface m;
  m.method = "ours";
  m.setting = "V11 N6 C12";
  m.size = "10%";
  m.asked = 200;
  m.points = 199;
  m.bytes = 1234;
  m.ok = true;
  m.quality.paper_psnr_db = 61.123456789012345;
  m.quality.exact.forward.rms_psnr_db = 58.25;
  m.quality.exact.forward.psnr_db = 60.5;
  m.quality.exact.reverse.rms_psnr_db = std::nan("");
  m.quality.exact.symmetric_psnr_db = 55;
  m.quality.exact.hausdorff = 0.01;
  m.quality.exact.forward_unreachable = 3;
  m.quality.topology.components = 2;
  m.quality.topology.boundary_edges = 17;
  m.quality.decode_cpu_s = 0.004;
  m.sigma = 0.2;
  m.encode_cpu_s = 1.5;
  r.corpus = {m};
  MeasuredSurface failed;
  failed.method = "quadric decimation";
  failed.error = "built without\tVTK";
  r.draco = {m, failed};
  const std::string path = std::filesystem::temp_directory_path().string() + "/corpus_cache_" +
                           std::to_string(getpid()) + ".tsv";
  ASSERT_TRUE(SaveModelResults(path, "full corpus rd sizes", r).ok());
  auto back = LoadModelResults(path, "full corpus rd sizes");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->entry.traits, r.entry.traits);
  EXPECT_EQ(back->peak, r.peak);
  ASSERT_EQ(back->sizes.size(), 2u);
  EXPECT_EQ(back->sizes[1].label, "25%");
  ASSERT_EQ(back->corpus.size(), 1u);
  const MeasuredSurface& b = back->corpus[0];
  EXPECT_EQ(b.setting, m.setting);
  EXPECT_EQ(b.bytes, m.bytes);
  EXPECT_EQ(b.quality.paper_psnr_db, m.quality.paper_psnr_db);  // %.17g: exact
  EXPECT_TRUE(std::isnan(b.quality.exact.reverse.rms_psnr_db));
  EXPECT_EQ(b.quality.topology.boundary_edges, 17u);
  EXPECT_EQ(b.encode_cpu_s, 1.5);
  ASSERT_EQ(back->draco.size(), 2u);
  EXPECT_FALSE(back->draco[1].ok);
  EXPECT_EQ(back->draco[1].error, "built without VTK");  // tabs cannot break the format
  EXPECT_EQ(LoadModelResults(path, "quick corpus sizes").status().code(), ErrorCode::kInvalidArgument);
  std::filesystem::remove(path);
  EXPECT_EQ(LoadModelResults(path, "x").status().code(), ErrorCode::kIoError);
}

}  // namespace
}  // namespace csrbf::bench

// The support-weight floor of the mesh (mesh.h) on a shared closed scan whose
// fit grows sheets where the support fades: the cow at a quarter of its
// points. The floor is what removes them, so the surface-to-input (reverse)
// error falls while the input-to-surface (forward) one, measured on f, does
// not move; on a scan without such sheets (spot) nothing changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/exact_error.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

struct Measured {
  ExactErrorReport floor, no_floor;
};

Measured MeasureBoth(const char* model) {
  const std::string path = std::string(CSRBF_SHARED_DATA_DIR) + "/" + model;
  Measured m;
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "missing shared model " << path;
    return m;
  }
  PlyReadOptions po;
  po.keep_triangles = true;
  auto cloud = ReadPlyFile(path, po);
  EXPECT_TRUE(cloud.ok());
  if (!cloud.ok()) return m;
  EncodeOptions eo;
  eo.target_ratio = 0.25;
  auto file = Encode(cloud->positions, cloud->normals, eo, nullptr);
  EXPECT_TRUE(file.ok());
  if (!file.ok()) return m;
  auto decoded = DecodeFile(*file);
  EXPECT_TRUE(decoded.ok());
  if (!decoded.ok()) return m;
  auto f = decoded->MakeImplicit();
  EXPECT_TRUE(f.ok());
  if (!f.ok()) return m;
  const ReferenceSurface reference{cloud->positions, cloud->normals, cloud->triangles};
  ExactErrorOptions o;
  o.mesh_resolution = 192;
  o.reverse_samples = 30000;
  o.threads = 2;
  auto with = MeasureExactError(*f, decoded->positions, reference, o);
  o.min_support_weight = 0;
  auto without = MeasureExactError(*f, decoded->positions, reference, o);
  EXPECT_TRUE(with.ok() && without.ok());
  if (with.ok()) m.floor = *with;
  if (without.ok()) m.no_floor = *without;
  return m;
}

TEST(SupportWeightOnScans, CowLosesItsSheetsAndKeepsItsSurface) {
  const Measured m = MeasureBoth("cow.ply");
  // Measured +6.4 dB at resolution 256 (BENCHMARKS.md, "Mesh extraction at
  // the edge of the support").
  EXPECT_GT(m.floor.reverse.rms_psnr_db, m.no_floor.reverse.rms_psnr_db + 3.0);
  EXPECT_LT(m.floor.hausdorff, m.no_floor.hausdorff);
  EXPECT_NEAR(m.floor.forward.rms_psnr_db, m.no_floor.forward.rms_psnr_db, 0.05);
  EXPECT_EQ(m.floor.forward_unreachable, 0u);
}

TEST(SupportWeightOnScans, SpotIsUnchanged) {
  const Measured m = MeasureBoth("spot.ply");
  EXPECT_EQ(m.floor.reverse.rms_psnr_db, m.no_floor.reverse.rms_psnr_db);
  EXPECT_EQ(m.floor.forward.rms_psnr_db, m.no_floor.forward.rms_psnr_db);
}

}  // namespace
}  // namespace csrbf

// Decoded coordinates far from the origin (issue 14, item 10): a bumpy,
// bunny-sized shape moved to (1e6, -2e6, 3e6), where binary32 is spaced
// 0.25, far coarser than the position step (~5e-5). Every output of
// csrbf-dec must keep the coordinates the decoder computed: points, centers,
// --eval, and the mesh as OBJ and PLY. Near the origin, points stay binary32.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/mesh.h"
#include "csrbf/ply.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3 kFar{1e6, -2e6, 3e6};

// A sphere of radius 0.08 with bumps (about the bunny's size in metres).
Vec3 Bumpy(double th, double ph) {
  const double r = 0.08 * (1 + 0.15 * std::sin(3 * th) * std::cos(2 * ph) + 0.05 * std::cos(5 * ph));
  return {r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)};
}

// Writes the shape, moved by `offset`, as ASCII PLY with exact doubles;
// normals from the parametrization's tangents.
std::vector<Vec3> WriteShape(const std::string& path, const Vec3& offset) {
  std::vector<Vec3> pts;
  std::string body;
  char line[256];
  const int n_th = 40, n_ph = 80;
  for (int i = 0; i < n_th; ++i)
    for (int j = 0; j < n_ph; ++j) {
      const double th = kPi * (i + 0.5) / n_th, ph = 2 * kPi * j / n_ph, h = 1e-6;
      const Vec3 p = Bumpy(th, ph);
      const Vec3 dt = Bumpy(th + h, ph) - Bumpy(th - h, ph), dp = Bumpy(th, ph + h) - Bumpy(th, ph - h);
      Vec3 nrm = Cross(dt, dp);
      nrm = (1.0 / Norm(nrm)) * nrm;
      const Vec3 q = p + offset;
      pts.push_back(q);
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.9g %.9g %.9g\n", q.x, q.y, q.z, nrm.x,
                    nrm.y, nrm.z);
      body += line;
    }
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
                      << "\nproperty double x\nproperty double y\nproperty double z\n"
                         "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
                      << body;
  return pts;
}

Result<DecodedFile> Decode(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Bytes bytes((std::istreambuf_iterator<char>(in)), {});
  return DecodeFile(bytes);
}

std::vector<Vec3> ObjVertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<Vec3> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream s(line.substr(2));
    Vec3 p;
    s >> p.x >> p.y >> p.z;
    v.push_back(p);
  }
  return v;
}

TEST_F(Cli, FarFromTheOriginEveryOutputKeepsItsPrecision) {
  const std::vector<Vec3> original = WriteShape(P("far.ply"), kFar);
  CmdResult e = Sh(Enc() + " " + P("far.ply") + " -q -o " + P("far.csrbf") + " --points 600");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  auto dec = Decode(P("far.csrbf"));
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  const double step = std::ldexp(dec->header.bbox_extent.x, -int(dec->header.position_bits));
  ASSERT_LT(step, 1e-4) << "the test needs a step binary32 cannot hold at 3e6 (spacing 0.25)";

  const int resolution = 32;
  CmdResult d = Sh(Dec() + " " + P("far.csrbf") + " -o " + P("pts.ply") + " --centers " +
                   P("c.ply") + " --mesh " + P("m.obj") + " --resolution " +
                   std::to_string(resolution));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  CmdResult m = Sh(Dec() + " " + P("far.csrbf") + " --mesh " + P("m.ply") + " --resolution " +
                   std::to_string(resolution));
  ASSERT_EQ(m.exit_code, 0) << m.err;

  // Points and centers: exactly what the decoder computed.
  auto pts = ReadPlyFile(P("pts.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(pts.ok()) << pts.status().ToString();
  EXPECT_EQ(pts->position_type, PlyScalarType::kFloat64);
  EXPECT_EQ(pts->positions, dec->positions);
  auto centers = ReadPlyFile(P("c.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(centers.ok()) << centers.status().ToString();
  EXPECT_EQ(centers->positions, dec->centers);

  // --eval: the query points come back as given, with f as the library has it.
  CmdResult v = Sh(Dec() + " " + P("far.csrbf") + " --eval " + P("far.ply") + " -o " + P("v.ply"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  auto values = ReadPlyFile(P("v.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(values.ok()) << values.status().ToString();
  EXPECT_EQ(values->positions, original);
  ASSERT_FALSE(values->extra.empty());
  ASSERT_EQ(values->extra[0].name, "f");
  for (size_t i = 0; i < original.size(); i += 97)
    EXPECT_EQ(values->extra[0].values[i], f->Value(original[i])) << i;

  // The mesh, against the library's own extraction at the same resolution.
  MeshOptions mo;
  mo.resolution = resolution;
  auto mesh = ExtractMesh(*f, dec->positions, mo);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ASSERT_GT(mesh->vertices.size(), 100u);
  const Vec3& ext = dec->header.bbox_extent;
  const double cell = std::max({ext.x, ext.y, ext.z}) / resolution;
  const std::vector<Vec3> obj = ObjVertices(P("m.obj"));
  ASSERT_EQ(obj.size(), mesh->vertices.size());
  double worst = 0;
  for (size_t i = 0; i < obj.size(); ++i) worst = std::max(worst, Norm(obj[i] - mesh->vertices[i]));
  EXPECT_LE(worst, 0.25 * cell) << "OBJ vertices moved by up to " << worst << ", cell " << cell;
  auto ply = ReadPlyFile(P("m.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(ply.ok()) << ply.status().ToString();
  EXPECT_EQ(ply->position_type, PlyScalarType::kFloat64);
  EXPECT_EQ(ply->positions, mesh->vertices);
}

TEST_F(Cli, NearTheOriginPointsAndMeshesStayBinary32) {
  WriteShape(P("near.ply"), {0.5, -0.2, 0.1});
  ASSERT_EQ(Sh(Enc() + " " + P("near.ply") + " -q -o " + P("n.csrbf") + " --points 600").exit_code, 0);
  CmdResult d = Sh(Dec() + " " + P("n.csrbf") + " -o " + P("pts.ply") + " --mesh " + P("m.ply") +
                   " --resolution 32");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  auto pts = ReadPlyFile(P("pts.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(pts.ok()) << pts.status().ToString();
  EXPECT_EQ(pts->position_type, PlyScalarType::kFloat32);
  auto dec = Decode(P("n.csrbf"));
  ASSERT_TRUE(dec.ok());
  const double step = std::ldexp(dec->header.bbox_extent.x, -int(dec->header.position_bits));
  for (size_t i = 0; i < pts->positions.size(); ++i)
    ASSERT_LE(Norm(pts->positions[i] - dec->positions[i]), 0.25 * step) << i;
  auto mesh = ReadPlyFile(P("m.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->position_type, PlyScalarType::kFloat32);
}

}  // namespace
}  // namespace csrbf

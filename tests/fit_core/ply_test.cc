#include "csrbf/ply.h"

#include "csrbf/normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace csrbf {
namespace {

constexpr PlyFormat kFormats[] = {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian,
                                  PlyFormat::kBinaryBigEndian};
constexpr PlyScalarType kTypes[] = {PlyScalarType::kInt8,    PlyScalarType::kUint8,
                                    PlyScalarType::kInt16,   PlyScalarType::kUint16,
                                    PlyScalarType::kInt32,   PlyScalarType::kUint32,
                                    PlyScalarType::kFloat32, PlyScalarType::kFloat64};

Result<PointCloud> Read(const std::string& s, PlyReadOptions opt = {}) {
  return ReadPly(AsBytes(s), opt);
}

double Representative(PlyScalarType t, size_t i) {
  switch (t) {
    case PlyScalarType::kInt8: return static_cast<double>(static_cast<int>(i % 256) - 128);
    case PlyScalarType::kUint8: return static_cast<double>(i % 256);
    case PlyScalarType::kInt16: return static_cast<double>(static_cast<int>(i * 997 % 65536) - 32768);
    case PlyScalarType::kUint16: return static_cast<double>(i * 997 % 65536);
    case PlyScalarType::kInt32: return i % 2 ? -2147483648.0 : 2147483647.0 - i;
    case PlyScalarType::kUint32: return 4294967295.0 - i;
    case PlyScalarType::kFloat32: return static_cast<float>(std::sin(i) * 1e-3);
    case PlyScalarType::kFloat64: return std::cos(i) / 3.0;
  }
  return 0;
}

PointCloud MakeCloud(size_t n, PlyScalarType pos_type) {
  PointCloud c;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10, 10);
  for (size_t i = 0; i < n; ++i) {
    Vec3 p{u(rng), u(rng), u(rng)};
    if (pos_type == PlyScalarType::kFloat32) {
      p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    }
    c.positions.push_back(p);
    Vec3 nn{u(rng), u(rng), u(rng)};
    nn = (1.0 / Norm(nn)) * nn;
    c.normals.push_back(nn);
  }
  c.position_type = pos_type;
  c.normal_type = PlyScalarType::kFloat64;
  c.normal_source = NormalSource::kFromFile;
  for (PlyScalarType t : kTypes) {
    PlyProperty p;
    p.name = "prop_" + std::string(PlyScalarTypeName(t));
    p.type = t;
    for (size_t i = 0; i < n; ++i) p.values.push_back(Representative(t, i));
    c.extra.push_back(p);
  }
  c.comments = {"made by ply_test", "kernel c2"};
  c.obj_info = {"synthetic"};
  return c;
}

TEST(PlyTest, RoundTripsEveryFormatAndType) {
  for (PlyFormat f : kFormats) {
    for (PlyScalarType pt : {PlyScalarType::kFloat32, PlyScalarType::kFloat64}) {
      const PointCloud c = MakeCloud(300, pt);
      PlyWriteOptions wo;
      wo.format = f;
      auto bytes = WritePly(c, wo);
      ASSERT_TRUE(bytes.ok());
      auto r = ReadPly(*bytes);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      EXPECT_EQ(r->positions, c.positions);
      EXPECT_EQ(r->normal_source, NormalSource::kFromFile);
      ASSERT_EQ(r->normals.size(), c.normals.size());
      for (size_t i = 0; i < c.normals.size(); ++i) {
        // Unit normals are renormalized only when off by more than 1e-12.
        EXPECT_NEAR(r->normals[i].x, c.normals[i].x, 1e-15);
      }
      EXPECT_EQ(r->position_type, pt);
      EXPECT_EQ(r->comments, c.comments);
      EXPECT_EQ(r->obj_info, c.obj_info);
      ASSERT_EQ(r->extra.size(), c.extra.size());
      for (size_t k = 0; k < c.extra.size(); ++k) {
        EXPECT_EQ(r->extra[k].name, c.extra[k].name);
        EXPECT_EQ(r->extra[k].type, c.extra[k].type);
        EXPECT_EQ(r->extra[k].values, c.extra[k].values) << c.extra[k].name;
      }
      // Written again, the bytes are identical.
      auto again = WritePly(*r, wo);
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(*again, *bytes);
    }
  }
}

TEST(PlyTest, AsciiWithListsOtherElementsAndOddOrder) {
  const std::string s =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment  two spaces kept after the first\n"
      "element camera 1\n"
      "property float view\n"
      "property list uchar float params\n"
      "element vertex 4\n"
      "property uchar red\n"
      "property double z\n"
      "property float y\n"
      "property list int int junk\n"
      "property float x\n"
      "element face 2\n"
      "property uchar flags\n"
      "property list uchar int vertex_indices\n"
      "element user 2\n"
      "property list uint short stuff\n"
      "end_header\n"
      "1.5 3 0.1 0.2 0.3\n"
      "255 0 0 2 7 8 0\n"
      "1 0 0 0 1\n"
      "2 0 1 3 1 2 3 0\n"
      "3 1 0 0 0\n"
      "0 3 0 1 2\n"
      "9 4 0 1 2 3\n"
      "2 5 6\n"
      "0\n";
  PlyReadOptions opt;
  opt.keep_triangles = true;
  auto r = Read(s, opt);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->positions.size(), 4u);
  EXPECT_EQ(r->positions[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(r->positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(r->positions[2], (Vec3{0, 1, 0}));
  EXPECT_EQ(r->positions[3], (Vec3{0, 0, 1}));
  EXPECT_EQ(r->position_type, PlyScalarType::kFloat32);
  EXPECT_EQ(r->comments, std::vector<std::string>{"two spaces kept after the first"});
  ASSERT_EQ(r->extra.size(), 1u);
  EXPECT_EQ(r->extra[0].name, "red");
  EXPECT_EQ(r->extra[0].values, (std::vector<double>{255, 1, 2, 3}));
  // face 1 is a quad: fan-triangulated into two.
  ASSERT_EQ(r->triangles.size(), 3u);
  EXPECT_EQ(r->normal_source, NormalSource::kFromFaces);
}

TEST(PlyTest, TristripsWithRestartAndFaceNormalsAreAreaWeighted) {
  // A unit square in z = 0 as one strip 0 1 2 3 (two triangles), then a
  // restart and a degenerate strip.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  auto put_f = [&](float v) {
    char b[4];
    std::memcpy(b, &v, 4);
    s.append(b, 4);
  };
  auto put_i = [&](int32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    s.append(b, 4);
  };
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f}) put_f(v);
  put_i(7);
  for (int32_t v : {0, 1, 2, 3, -1, 2, 2}) put_i(v);
  PlyReadOptions opt;
  opt.keep_triangles = true;
  auto r = Read(s, opt);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->triangles.size(), 2u);
  // Strip winding: (0,1,2) then (2,1,3) -> both counter-clockwise from +z.
  EXPECT_EQ(r->triangles[1], (std::array<uint32_t, 3>{2, 1, 3}));
  ASSERT_EQ(r->normals.size(), 4u);
  for (const Vec3& n : r->normals) {
    EXPECT_NEAR(std::fabs(n.z), 1.0, 1e-15);
    EXPECT_EQ(n.x, 0.0);
  }
}

TEST(PlyTest, EstimatesNormalsWithoutFaces) {
  // A sphere without normals or faces: PCA + MST, outward.
  std::string s = "ply\nformat ascii 1.0\nelement vertex 500\nproperty double x\n"
                  "property double y\nproperty double z\nend_header\n";
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> truth;
  for (int i = 0; i < 500; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / 500, rr = std::sqrt(1 - y * y), th = golden * i;
    truth.push_back({rr * std::cos(th), y, rr * std::sin(th)});
    char buf[100];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", truth.back().x, y, truth.back().z);
    s += buf;
  }
  auto r = Read(s);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->normal_source, NormalSource::kEstimated);
  ASSERT_EQ(r->normals.size(), 500u);
  for (size_t i = 0; i < 500; ++i) EXPECT_GT(Dot(r->normals[i], truth[i]), 0.99) << i;
  PlyReadOptions none;
  none.compute_normals = false;
  auto r2 = Read(s, none);
  ASSERT_TRUE(r2.ok());
  EXPECT_TRUE(r2->normals.empty());
  EXPECT_EQ(r2->normal_source, NormalSource::kNone);
}

struct Bad {
  const char* what;
  std::string text;
  ErrorCode code;
  const char* needle;  // must appear in the message
};

void ExpectRejected(const std::vector<Bad>& cases) {
  for (const Bad& b : cases) {
    auto r = Read(b.text);
    ASSERT_FALSE(r.ok()) << b.what;
    EXPECT_EQ(r.status().code(), b.code) << b.what << ": " << r.status().ToString();
    EXPECT_NE(r.status().message().find(b.needle), std::string::npos)
        << b.what << ": " << r.status().ToString();
  }
}

TEST(PlyTest, MalformedInputsAreRejectedWithAPosition) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                           "property float y\nproperty float z\n";
  const std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
                          "property float x\nproperty float y\nproperty float z\n";
  const std::vector<Bad> cases = {
      {"empty", "", ErrorCode::kTruncated, "line 1"},
      {"magic", "plx\nformat ascii 1.0\n", ErrorCode::kBadMagic, "not a PLY"},
      {"no end_header", head, ErrorCode::kTruncated, "line 7"},
      {"unknown format", "ply\nformat text 1.0\nend_header\n", ErrorCode::kUnsupportedFeature,
       "line 2"},
      {"version", "ply\nformat ascii 2.0\nend_header\n", ErrorCode::kUnsupportedVersion, "line 2"},
      {"bad type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n",
       ErrorCode::kCorrupt, "line 4"},
      {"bad count", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", ErrorCode::kCorrupt,
       "line 3"},
      {"property first", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       ErrorCode::kCorrupt, "line 3"},
      {"no xyz", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
       ErrorCode::kCorrupt, "line 3"},
      {"no vertex", "ply\nformat ascii 1.0\nelement face 0\nend_header\n", ErrorCode::kCorrupt,
       "no vertex"},
      {"ascii not a number", head + "end_header\n1 2 3\n4 five 6\n", ErrorCode::kCorrupt,
       "line 9"},
      {"ascii truncated", head + "end_header\n1 2 3\n4 5     ", ErrorCode::kTruncated, "line 9"},
      {"ascii count bound", head + "end_header\n1 2 3\n4 5\n", ErrorCode::kTruncated, "cannot fit"},
      {"ascii nan", head + "end_header\n1 2 3\nnan 5 6\n", ErrorCode::kCorrupt, "not finite"},
      {"huge count", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n"
                     "property float x\nproperty float y\nproperty float z\nend_header\nabcd",
       ErrorCode::kTruncated, "cannot fit"},
      // 2^32 + 1 faces: as a 32-bit size_t that would be one face.
      {"count above 2^32",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nelement face 4294967297\n"
       "property list uchar int vertex_indices\nend_header\n" +
           std::string(12, '\0') + std::string("\x01\0\0\0\0", 5),
       ErrorCode::kTruncated, "4294967297 instances cannot fit"},
      {"binary truncated", bin + "end_header\n" + std::string(20, '\0'), ErrorCode::kTruncated,
       "byte"},
      {"face index out of range",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       ErrorCode::kCorrupt, "refers to vertex 3"},
      {"list too long",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uint int vertex_indices\nend_header\n" +
           std::string(12, '\0') + std::string("\xff\xff\xff\x7f", 4),
       ErrorCode::kTruncated, "runs past"},
      {"uchar out of range",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar r\nend_header\n0 0 0 256\n",
       ErrorCode::kCorrupt, "valid uchar"},
      {"zero normal",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n"
       "0 0 0 0 0 0\n",
       ErrorCode::kCorrupt, "normal"},
  };
  ExpectRejected(cases);
}

TEST(PlyTest, BinaryErrorsCarryTheByteOffset) {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
                  "property float y\nproperty float z\nelement face 1\n"
                  "property list uchar int vertex_indices\nend_header\n";
  const size_t body = s.size();
  s += std::string(12, '\0');
  s += '\x03';
  s += std::string("\0\0\0\0\0\0\0\x05", 8);  // second index: 5 >= 1 vertex
  s += std::string(4, '\0');
  auto r = Read(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCorrupt);
  ASSERT_TRUE(r.status().has_offset());
  EXPECT_EQ(r.status().offset(), body + 12 + 1 + 12);  // after the whole list
}

TEST(PlyTest, RandomCorruptionNeverCrashes) {
  const PointCloud c = MakeCloud(50, PlyScalarType::kFloat32);
  for (PlyFormat f : kFormats) {
    PlyWriteOptions wo;
    wo.format = f;
    const Bytes good = WritePly(c, wo).value();
    std::mt19937 rng(77);
    for (int trial = 0; trial < 400; ++trial) {
      Bytes b = good;
      const int edits = 1 + trial % 4;
      for (int e = 0; e < edits; ++e) b[rng() % b.size()] = static_cast<uint8_t>(rng());
      if (trial % 3 == 0) b.resize(rng() % b.size());
      auto r = ReadPly(b);
      if (r.ok()) {
        EXPECT_LE(r->positions.size(), b.size());
      }
    }
  }
}

TEST(PlyTest, IntegerTypedCoordinatesReadBackAsFloatingPoint) {
  const std::string s =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty short x\nproperty short y\n"
      "property short z\nproperty char nx\nproperty char ny\nproperty char nz\nend_header\n"
      "1 2 3 1 1 0\n-4 5 6 0 0 1\n7 8 -9 0 -1 0\n";
  auto r = Read(s);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->positions[1], (Vec3{-4, 5, 6}));
  EXPECT_NEAR(r->normals[0].x, std::sqrt(0.5), 1e-15);
  auto bytes = WritePly(*r);
  ASSERT_TRUE(bytes.ok());
  auto back = ReadPly(*bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->positions, r->positions);
  EXPECT_NEAR(back->normals[0].x, std::sqrt(0.5), 1e-7);
}

// Issue 14 item 9: an ASCII element instance is one line, so a value too many
// or too few, or text after the last element, is an error naming the line
// instead of a silently shifted (garbled) vertex.
TEST(PlyTest, AsciiBodyIsCheckedLineByLine) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n";  // body: line 8
  const std::string faces =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";  // the face is line 13
  const std::vector<Bad> cases = {
      {"extra value", head + "1 2 3 4\n5 6 7\n", ErrorCode::kCorrupt,
       "line 8: \"4\" after the 3 values of vertex 0"},
      {"extra values on the last line", head + "1 2 3\n5 6 7 8 9\n", ErrorCode::kCorrupt,
       "line 9: \"8\" after the 3 values of vertex 1"},
      {"vertex split across two lines", head + "1 2\n3 5 6 7\n", ErrorCode::kCorrupt,
       "line 8: the line ends after 2 values of vertex 0"},
      {"two vertices on one line", head + "1 2 3 5 6 7\n", ErrorCode::kCorrupt,
       "line 8: \"5\" after the 3 values of vertex 0"},
      {"garbage after the last vertex", head + "1 2 3\n5 6 7\n8 9 10\n", ErrorCode::kCorrupt,
       "line 10: \"8\" after the last element"},
      {"text after the last vertex", head + "1 2 3\n5 6 7\n\n  end\n", ErrorCode::kCorrupt,
       "line 11: \"end\" after the last element"},
      {"face list longer than its count", faces + "3 0 1 2 0\n", ErrorCode::kCorrupt,
       "line 13: \"0\" after the 4 values of face 0"},
      {"face list shorter than its count", faces + "3 0 1\n", ErrorCode::kCorrupt,
       "line 13: the line ends after 3 values of face 0"},
  };
  ExpectRejected(cases);
  // What stays accepted: CRLF line ends, blank lines between instances,
  // blanks around values, a last line without its newline, trailing blanks.
  for (const std::string& ok :
       {head + "1 2 3\r\n5 6 7\r\n", head + "\n1 2 3\n\n \t\n5 6 7\n", head + "  1\t2 3  \n5 6 7",
        head + "1 2 3\n5 6 7\n\n   \n"}) {
    auto r = Read(ok);
    ASSERT_TRUE(r.ok()) << ok << ": " << r.status().ToString();
    EXPECT_EQ(r->positions, (std::vector<Vec3>{{1, 2, 3}, {5, 6, 7}}));
  }
}

TEST(PlyTest, WriterRejectsBadInput) {
  PointCloud c = MakeCloud(3, PlyScalarType::kFloat32);
  c.normals.pop_back();
  EXPECT_FALSE(WritePly(c).ok());
  c = MakeCloud(3, PlyScalarType::kFloat32);
  c.extra[0].name = "two words";
  EXPECT_FALSE(WritePly(c).ok());
  c = MakeCloud(3, PlyScalarType::kFloat32);
  c.extra[1].name = "nx";
  EXPECT_FALSE(WritePly(c).ok());
  c.extra[1].name = c.extra[0].name;
  EXPECT_FALSE(WritePly(c).ok());
  c = MakeCloud(3, PlyScalarType::kFloat32);
  PlyWriteOptions wo;
  wo.comments = {"line\nbreak"};
  EXPECT_FALSE(WritePly(c, wo).ok());
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

TEST(NormalsTest, EstimatedTorusNormalsAreOutwardAndConsistent) {
  // A torus is not star-shaped: orientation must come from the propagation.
  std::vector<Vec3> p, truth;
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 24; ++j) {
      const double u = 2 * M_PI * i / 80, v = 2 * M_PI * j / 24;
      const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
      p.push_back(Vec3{std::cos(u), std::sin(u), 0} + 0.3 * n);
      truth.push_back(n);
    }
  }
  auto n = EstimateNormals(p, 10);
  ASSERT_TRUE(n.ok());
  for (size_t i = 0; i < p.size(); ++i) ASSERT_GT(Dot((*n)[i], truth[i]), 0.95) << i;
  EXPECT_FALSE(EstimateNormals(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}}).ok());
}

TEST(NormalsTest, FaceNormalsAndSignedVolumeOfATetrahedron) {
  // Counter-clockwise seen from outside.
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<uint32_t, 3>> t = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NEAR(SignedVolume(p, t), 1.0 / 6, 1e-15);
  std::vector<uint8_t> missing;
  auto n = FaceNormals(p, t, &missing);
  ASSERT_TRUE(n.ok());
  const Vec3 c{0.25, 0.25, 0.25};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_GT(Dot((*n)[i], p[i] - c), 0) << i;
    EXPECT_EQ(missing[i], 0);
  }
  const std::vector<std::array<uint32_t, 3>> bad = {{0, 1, 4}};
  EXPECT_FALSE(FaceNormals(p, bad, nullptr).ok());
}

}  // namespace
}  // namespace csrbf

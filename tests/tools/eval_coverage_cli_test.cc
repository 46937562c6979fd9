// csrbf-dec --eval's coverage column (implicit.h, "Outside the union of the
// supports"): the library's coverage for every query, after the columns it
// always had; 0 where no center reaches and f = 0 says nothing. --json counts
// those points, --help explains them.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/ply.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

TEST_F(Cli, EvalPrintsTheLibrarysCoverage) {
  ASSERT_EQ(Sh(Enc() + " builtin:sphere -q -o " + P("s.csrbf") + " --points 400").exit_code, 0);
  std::ifstream in(P("s.csrbf"), std::ios::binary);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), {});
  auto dec = DecodeFile(bytes);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  ASSERT_GT(f->NearestCenterDistance({0, 0, 0}), f->sigma());  // the middle is out of reach

  // Random points around the sphere, its middle, and every center.
  PointCloud queries;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 1500; ++i) queries.positions.push_back({u(rng), u(rng), u(rng)});
  queries.positions.push_back({0, 0, 0});
  for (const Vec3& c : dec->centers) queries.positions.push_back(c);
  PlyWriteOptions wo;
  wo.positions_as_double = true;
  ASSERT_TRUE(WritePlyFile(P("q.ply"), queries, wo).ok());

  CmdResult r = Sh(Dec() + " " + P("s.csrbf") + " --eval " + P("q.ply") + " -o " + P("v.ply") +
                   " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto out = ReadPlyFile(P("v.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->positions, queries.positions);
  // The columns it always wrote, in their order, then the new one.
  ASSERT_EQ(out->extra.size(), 5u);
  const char* names[] = {"f", "fx", "fy", "fz", "coverage"};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(out->extra[k].name, names[k]);
  EXPECT_EQ(out->extra[4].type, PlyScalarType::kUint32);
  size_t outside = 0;
  for (size_t i = 0; i < queries.positions.size(); ++i) {
    const Vec3& x = queries.positions[i];
    uint32_t want = 0;
    const double value = f->Value(x, nullptr, &want);
    ASSERT_EQ(out->extra[4].values[i], double(want)) << i;
    EXPECT_EQ(out->extra[0].values[i], value) << i;
    if (want == 0) {
      EXPECT_EQ(out->extra[0].values[i], 0.0);
      ++outside;
    }
    if (i > 1500) {
      EXPECT_GE(want, 1u) << "center " << i - 1501;
    }
  }
  EXPECT_EQ(out->extra[4].values[1500], 0.0);  // the middle
  EXPECT_GT(outside, 100u);
  EXPECT_NE(r.out.find("\"eval_points\":" + std::to_string(queries.positions.size())),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"eval_points_outside_support\":" + std::to_string(outside)),
            std::string::npos)
      << r.out;

  CmdResult help = Sh(Dec() + " --help");
  EXPECT_NE(help.out.find("coverage"), std::string::npos);
  EXPECT_NE(help.out.find("outside the union of the kernel"), std::string::npos);
}

}  // namespace
}  // namespace csrbf

// Golden vectors of the codec streams (spec/vectors/streams/, spec §6-§9).
//
// The normal test run only reads: it decodes each .bin and compares with the
// expected values and parameters in the .txt next to it. To regenerate after a
// deliberate format change (which needs a new format version), run
//
//   CSRBF_WRITE_VECTORS=1 build/<dir>/tests/codec_tests --gtest_filter='GoldenVectors*'
//
// which writes the files from the encoders and fixed inputs, then review the
// diff. Each .txt lists parameters as key=value lines and the expected decoded
// values one per line (doubles as C99 hex floats, exact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "codec/entropy/encode/range_encoder.h"
#include "codec/entropy/range_decoder.h"
#include "csrbf/normal_coder.h"
#include "csrbf/offsurface_coder.h"
#include "csrbf/position_coder.h"

namespace csrbf {
namespace {

const std::string kDir = std::string(CSRBF_SOURCE_DIR) + "/spec/vectors/streams/";

bool Writing() { return std::getenv("CSRBF_WRITE_VECTORS") != nullptr; }

struct Vector {
  std::map<std::string, std::string> params;
  std::vector<std::vector<std::string>> rows;  // whitespace-split data lines
  Bytes bin;
};

bool Load(const std::string& name, Vector* v) {
  std::ifstream txt(kDir + name + ".txt"), bin(kDir + name + ".bin", std::ios::binary);
  if (!txt || !bin) return false;
  v->bin.assign(std::istreambuf_iterator<char>(bin), {});
  std::string line;
  while (std::getline(txt, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (auto eq = line.find('='); eq != std::string::npos && line.find(' ') == std::string::npos) {
      v->params[line.substr(0, eq)] = line.substr(eq + 1);
      continue;
    }
    std::istringstream ss(line);
    std::vector<std::string> row;
    for (std::string w; ss >> w;) row.push_back(w);
    v->rows.push_back(row);
  }
  return true;
}

void Save(const std::string& name, const std::string& txt, const Bytes& bin) {
  std::ofstream(kDir + name + ".txt") << txt;
  std::ofstream(kDir + name + ".bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
}

std::string Hex(double d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", d);
  return buf;
}
double ParseHex(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

// ---- spec §6: a mixed range-coder script ----

TEST(GoldenVectors, RangeCoder) {
  const std::string name = "rc-mixed-60ops";
  if (Writing()) {
    RangeEncoder enc;
    FrequencyModel f(5);
    BinaryModel b;
    std::ostringstream t;
    t << "# spec §6: one frequency model (alphabet 5, increment 32, limit 2^16) and one\n"
         "# binary model; ops in order: 'sym v' (frequency model), 'bit v' (binary\n"
         "# model), 'raw n v' (n raw bits of v). Final state per §6.7.\n";
    for (int i = 0; i < 60; ++i) {
      const int k = (i * 7) % 10;
      if (k < 5) {
        const uint32_t v = (i * i + 3 * i) % 5 == 4 ? 4 : (i % 3 == 0 ? 0 : i % 5);
        enc.EncodeSymbol(f, v);
        t << "sym " << v << "\n";
      } else if (k < 9) {
        const int v = (i % 4) == 1;
        enc.EncodeBit(b, v);
        t << "bit " << v << "\n";
      } else {
        const int n = 1 + i % 20;
        const uint32_t v = (0x9E3779B9u * i) & ((1u << n) - 1);
        enc.EncodeBits(v, n);
        t << "raw " << n << " " << v << "\n";
      }
    }
    const Bytes bin = enc.Finish();
    t << "final_range=" << enc.final_state().range << "\nfinal_bytes=" << enc.final_state().bytes
      << "\n";
    Save(name, t.str(), bin);
  }
  Vector v;
  ASSERT_TRUE(Load(name, &v)) << "missing " << kDir << name;
  RangeDecoder dec(v.bin, 0, name);
  FrequencyModel f(5);
  BinaryModel b;
  for (const auto& row : v.rows) {
    if (row[0] == "sym") {
      ASSERT_EQ(dec.DecodeSymbol(f), std::stoul(row[1]));
    } else if (row[0] == "bit") {
      ASSERT_EQ(dec.DecodeBit(b), std::stoi(row[1]));
    } else {
      ASSERT_EQ(dec.DecodeBits(std::stoi(row[1])), std::stoul(row[2]));
    }
  }
  ASSERT_TRUE(dec.Finish().ok()) << dec.Finish().ToString();
  EXPECT_EQ(dec.final_state().range, std::stoul(v.params.at("final_range")));
  EXPECT_EQ(dec.final_state().bytes, std::stoull(v.params.at("final_bytes")));
}

// ---- spec §8: positions ----

std::vector<Cell> TenCells(int bits) {
  std::vector<Cell> c;
  const uint32_t m = (1u << bits) - 1;
  for (uint32_t i = 0; i < 10; ++i) c.push_back({(i * 5 + 1) & m, (i * i) & m, (7 * i + 3) & m});
  c[9] = {m, m, m};
  return c;
}

void PositionVector(PositionScheme s, const std::string& name, int bits) {
  if (Writing()) {
    const std::vector<Cell> cells = TenCells(bits);
    std::vector<uint32_t> order;
    const Bytes bin = EncodePositions(s, bits, cells, &order).value();
    std::ostringstream t;
    t << "# spec §8: POSN payload; expected cells in decoded order, 'x y z'\n"
      << "scheme=" << (s == PositionScheme::kSet ? "set" : "paper") << "\nbits=" << bits
      << "\ncount=" << cells.size() << "\n";
    for (uint32_t k : order) t << cells[k].x << " " << cells[k].y << " " << cells[k].z << "\n";
    Save(name, t.str(), bin);
  }
  Vector v;
  ASSERT_TRUE(Load(name, &v)) << "missing " << kDir << name;
  const uint32_t count = std::stoul(v.params.at("count"));
  Result<std::vector<Cell>> got =
      DecodePositions(s, std::stoi(v.params.at("bits")), count, v.bin, 0);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  ASSERT_EQ(got->size(), v.rows.size());
  for (size_t k = 0; k < v.rows.size(); ++k) {
    EXPECT_EQ((*got)[k], (Cell{uint32_t(std::stoul(v.rows[k][0])), uint32_t(std::stoul(v.rows[k][1])),
                               uint32_t(std::stoul(v.rows[k][2]))}));
  }
}

TEST(GoldenVectors, PositionsSet) { PositionVector(PositionScheme::kSet, "posn-set-v4-10pts", 4); }
TEST(GoldenVectors, PositionsPaper) {
  PositionVector(PositionScheme::kPaper, "posn-paper-v4-10pts", 4);
}
TEST(GoldenVectors, PositionsSetDeep) {
  PositionVector(PositionScheme::kSet, "posn-set-v12-10pts", 12);
}

// ---- spec §9: normals ----

void NormalVector(NormalScheme s, const std::string& name, int bits) {
  if (Writing()) {
    std::vector<Vec3> pos, nrm;
    for (int i = 0; i < 10; ++i) {
      const double a = 0.6 * i, b = 0.3 * i - 1.2;
      pos.push_back({std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)});
      nrm.push_back({std::cos(a + 0.1) * std::cos(b), std::sin(a) * std::cos(b - 0.1), std::sin(b)});
    }
    std::vector<Vec3> dec;
    const Bytes bin = EncodeNormals(s, bits, pos, nrm, &dec).value();
    std::ostringstream t;
    const char* names[] = {"paper", "octahedral", "predicted"};
    t << "# spec §9: NORM payload; rows 'px py pz nx ny nz': the decoded positions\n"
         "# given to the decoder and the expected decoded normals (hex floats)\n"
      << "scheme=" << names[int(s)] << "\nbits=" << bits << "\ncount=" << pos.size() << "\n";
    for (size_t i = 0; i < pos.size(); ++i) {
      t << Hex(pos[i].x) << " " << Hex(pos[i].y) << " " << Hex(pos[i].z) << " " << Hex(dec[i].x)
        << " " << Hex(dec[i].y) << " " << Hex(dec[i].z) << "\n";
    }
    Save(name, t.str(), bin);
  }
  Vector v;
  ASSERT_TRUE(Load(name, &v)) << "missing " << kDir << name;
  std::vector<Vec3> pos, want;
  for (const auto& r : v.rows) {
    pos.push_back({ParseHex(r[0]), ParseHex(r[1]), ParseHex(r[2])});
    want.push_back({ParseHex(r[3]), ParseHex(r[4]), ParseHex(r[5])});
  }
  Result<std::vector<Vec3>> got = DecodeNormals(s, std::stoi(v.params.at("bits")), pos, v.bin, 0);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  EXPECT_EQ(*got, want);  // bit-exact
}

TEST(GoldenVectors, NormalsPaper) { NormalVector(NormalScheme::kPaper, "norm-paper-b5-10pts", 5); }
TEST(GoldenVectors, NormalsOctahedral) {
  NormalVector(NormalScheme::kOctahedral, "norm-oct-b6-10pts", 6);
}
TEST(GoldenVectors, NormalsPredicted) {
  NormalVector(NormalScheme::kPredicted, "norm-pred-b8-10pts", 8);
}

// ---- spec §7: halvings ----

TEST(GoldenVectors, Halvings) {
  const std::string name = "offs-40pts";
  if (Writing()) {
    std::vector<uint8_t> h(40, 0);
    h[3] = 1;
    h[17] = 3;
    h[18] = 2;
    h[39] = 1;
    const Bytes bin = EncodeHalvings(h).value();
    std::ostringstream t;
    t << "# spec §7: OFFS payload; expected h_i, one per line\ncount=" << h.size() << "\n";
    for (uint8_t x : h) t << int(x) << "\n";
    Save(name, t.str(), bin);
  }
  Vector v;
  ASSERT_TRUE(Load(name, &v)) << "missing " << kDir << name;
  Result<std::vector<uint8_t>> got = DecodeHalvings(std::stoul(v.params.at("count")), v.bin, 0);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  ASSERT_EQ(got->size(), v.rows.size());
  for (size_t i = 0; i < v.rows.size(); ++i) EXPECT_EQ((*got)[i], std::stoi(v.rows[i][0]));
}

}  // namespace
}  // namespace csrbf

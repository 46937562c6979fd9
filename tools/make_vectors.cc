// csrbf-make-vectors DIR: writes the conformance vectors of spec §12 into DIR.
// The vectors in spec/vectors are frozen (spec §2.3, SHA256SUMS): never
// regenerate them there. Write into another folder and copy in only the new
// vectors of a new mode or scheme (spec/vectors/README.md). Files the
// encoder writes today may differ from the frozen ones (the encoder's choices
// are informative), which is why they are never replaced.
//
//   cmake --build build/release --target csrbf-make-vectors
//   build/release/tools/csrbf-make-vectors /tmp/vectors
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csrbf/container.h"
#include "csrbf/crc32c.h"
#include "csrbf/decoder.h"
#include "csrbf/dump.h"
#include "csrbf/encoder.h"
#include "tools/common/ply_input.h"

namespace fs = std::filesystem;
using namespace csrbf;

namespace {

void WriteFile(const fs::path& p, const std::string& s) {
  std::ofstream o(p, std::ios::binary);
  o << s;
}
void WriteFile(const fs::path& p, const Bytes& b) {
  WriteFile(p, std::string(b.begin(), b.end()));
}

struct Shape {
  std::vector<Vec3> p, n;
};

// Two points, hand-checkable.
Shape Pair() { return {{{0, 0, 0}, {1, 0.5, 0}}, {{0, 0, 1}, {0, 0.6, 0.8}}}; }

// The two walls of a thin crack (12 x 12 points each, spacing 0.05, 0.02
// apart, normals facing each other) beside a coarse sheet (spacing 0.1). The
// mean spacing sets delta well above the crack's width, so the off-surface
// points of the walls would cross to the opposite wall: the Carr check halves
// them and the file carries an OFFS chunk (spec §7).
Shape Crack() {
  Shape s;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int side = 0; side < 2; ++side) {
        s.p.push_back({i * 0.05, j * 0.05, side * 0.02});
        s.n.push_back({0, 0, side ? -1.0 : 1.0});
      }
  for (int i = 0; i < 18; ++i)
    for (int j = 0; j < 18; ++j) {
      s.p.push_back({1.0 + i * 0.1, j * 0.1, 0.5});
      s.n.push_back({0, 0, 1});
    }
  return s;
}

Shape FromBuiltin(const char* name) {
  auto c = tools::LoadPointCloud(std::string("builtin:") + name);
  return {c->positions, c->normals};
}

// Writes NAME.csrbf, NAME.dump and NAME.txt (parameters and probe values).
bool Valid(const fs::path& dir, const std::string& name, const std::string& what, const Shape& s,
           EncodeOptions opt) {
  opt.meta = "vector=" + name + "\n";
  EncodeReport rep;
  auto file = Encode(s.p, s.n, opt, &rep);
  if (!file.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), file.status().ToString().c_str());
    return false;
  }
  auto dec = DecodeFile(*file);
  if (!dec.ok()) {
    std::fprintf(stderr, "%s: does not decode: %s\n", name.c_str(), dec.status().ToString().c_str());
    return false;
  }
  WriteFile(dir / (name + ".csrbf"), *file);
  WriteFile(dir / (name + ".dump"), CanonicalDump(*dec));
  auto f = dec->MakeImplicit();
  std::string txt = "# " + what + "\n";
  char line[256];
  std::snprintf(line, sizeof line, "file_bytes %zu\npoints %u\n", file->size(), dec->header.point_count);
  txt += line;
  txt += "# probe x y z f(x): reference evaluation (spec 5.5), compare within 1e-9 relative\n";
  for (size_t k = 0; k < dec->positions.size() && k < 6; ++k) {
    Vec3 x = dec->positions[k] + (0.3 * dec->header.delta) * dec->normals[k];
    std::snprintf(line, sizeof line, "probe %.17g %.17g %.17g %.17g\n", x.x, x.y, x.z, f->Value(x));
    txt += line;
  }
  WriteFile(dir / (name + ".txt"), txt);
  std::printf("valid/%s: %zu bytes, %u points\n", name.c_str(), file->size(), dec->header.point_count);
  return true;
}

void Invalid(const fs::path& dir, const std::string& name, const std::string& what, const Bytes& b,
             ErrorCode expected) {
  auto r = DecodeFile(b);
  if (r.ok() || r.status().code() != expected) {
    std::fprintf(stderr, "invalid/%s: expected %s, got %s\n", name.c_str(),
                 std::string(ErrorCodeName(expected)).c_str(), r.status().ToString().c_str());
    std::exit(1);
  }
  WriteFile(dir / (name + ".csrbf"), b);
  WriteFile(dir / (name + ".txt"), "# " + what + "\nexpect " + std::string(ErrorCodeName(expected)) +
                                       "\n# this decoder says: " + r.status().ToString() + "\n");
  std::printf("invalid/%s: %s\n", name.c_str(), r.status().ToString().c_str());
}

// Rewrites the CRC of the chunk at `offset` after its bytes were edited.
void FixCrc(Bytes* b, size_t offset) {
  uint32_t len = LoadLE32(b->data() + offset + 4);
  uint32_t crc = Crc32c(ByteView(b->data() + offset, kChunkHeaderSize + len));
  StoreLE32(b->data() + offset + kChunkHeaderSize + len, crc);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: csrbf-make-vectors DIR   (not spec/vectors: those are frozen, "
                 "spec/vectors/README.md)\n");
    return 2;
  }
  fs::path root = argv[1];
  fs::create_directories(root / "valid");
  fs::create_directories(root / "invalid");
  const fs::path v = root / "valid", iv = root / "invalid";
  bool ok = true;

  EncodeOptions paper;
  paper.position_scheme = PositionScheme::kPaper;
  paper.normal_scheme = NormalScheme::kPaper;
  paper.position_bits = 4;
  paper.normal_bits = 4;
  paper.coefficients = {CoefficientMode::kLossyUniform, 8, 0};
  ok &= Valid(v, "001-pair-paper", "two points; paper position and normal schemes, V=4, 4-bit normals, "
                                   "8-bit uniform coefficients: small enough to follow by hand",
              Pair(), paper);
  EncodeOptions set;
  set.position_bits = 6;
  set.normal_bits = 6;
  ok &= Valid(v, "002-pair-default", "the same two points with the default schemes", Pair(), set);
  EncodeOptions d;
  d.target_points = 300;
  ok &= Valid(v, "003-sphere-300", "300 points of a sphere, every default", FromBuiltin("sphere"), d);
  EncodeOptions crack;
  ok &= Valid(v, "004-crack-halvings", "the walls of a thin crack: off-surface points halved, OFFS chunk present",
              Crack(), crack);
  EncodeOptions lossy;
  lossy.target_points = 400;
  lossy.coefficients = {CoefficientMode::kLossyAdaptive, 14, 0};
  lossy.kernel = Kernel::kC4;
  ok &= Valid(v, "005-torus-c4-lossy-adaptive", "400 torus points, Wendland C4, lossy-adaptive 14-bit coefficients",
              FromBuiltin("torus"), lossy);
  EncodeOptions zstd;
  zstd.target_points = 250;
  zstd.coefficients = {CoefficientMode::kLosslessZstd, 0, 0};
  zstd.kernel = Kernel::kC6;
  zstd.normal_scheme = NormalScheme::kOctahedral;
  zstd.position_bits = 16;
  ok &= Valid(v, "006-torus-c6-zstd", "250 torus points, C6, octahedral normals, 16-bit positions, "
                                      "shuffle+zstd coefficients",
              FromBuiltin("torus"), zstd);
  EncodeOptions c0;
  c0.target_points = 200;
  c0.kernel = Kernel::kC0;
  c0.coefficients = {CoefficientMode::kLossyUniform, 12, 0};
  ok &= Valid(v, "007-sphere-c0-lossy", "200 sphere points, C0, the paper's 12-bit lossy coefficients",
              FromBuiltin("sphere"), c0);
  // spec §10.12: lossless coefficients predicted from the geometry (K = 16).
  EncodeOptions predicted;
  predicted.target_points = 300;
  predicted.beta = 2.0;
  predicted.coefficients = {CoefficientMode::kLosslessPpm, 0, 0};
  ok &= Valid(v, "008-torus-lossless-predicted",
              "300 torus points, beta 2, lossless PPM coefficients predicted by 16 iterations",
              FromBuiltin("torus"), predicted);
  EncodeOptions crack_predicted;
  crack_predicted.coefficients = {CoefficientMode::kLosslessPpm, 0, 1, 32};
  ok &= Valid(v, "009-crack-lossless-predicted",
              "the crack of 004 (halved off-surface points), lossless PPM coefficients "
              "predicted by 32 iterations",
              Crack(), crack_predicted);
  // spec §10.13: coefficient mode 4, lambda computed by the decoder.
  EncodeOptions predicted_mode;
  predicted_mode.target_points = 300;
  predicted_mode.coefficients = {CoefficientMode::kPredicted, 0, 0, 16};
  ok &= Valid(v, "010-torus-predicted",
              "300 torus points, coefficient mode 4: no coefficients stored, lambda = the "
              "16-iteration prediction of spec 10.12",
              FromBuiltin("torus"), predicted_mode);
  EncodeOptions crack_predicted_mode;
  crack_predicted_mode.kernel = Kernel::kC4;
  crack_predicted_mode.coefficients = {CoefficientMode::kPredicted, 0, 0, 7};
  ok &= Valid(v, "011-crack-c4-predicted",
              "the crack of 004 (halved off-surface points), Wendland C4, coefficient mode 4 "
              "with 7 iterations",
              Crack(), crack_predicted_mode);
  if (!ok) return 1;
  {
    std::ifstream crack_in(v / "004-crack-halvings.csrbf", std::ios::binary);
    Bytes crack_bytes((std::istreambuf_iterator<char>(crack_in)), {});
    auto crack_dec = DecodeFile(crack_bytes);
    if (!crack_dec.ok() || crack_dec->header.offsurface_rule != OffSurfaceRule::kHalvings) {
      std::fprintf(stderr, "004-crack-halvings: expected the halvings rule\n");
      return 1;
    }
  }

  // Must-fail vectors, derived from 002.
  std::ifstream in(v / "002-pair-default.csrbf", std::ios::binary);
  Bytes base((std::istreambuf_iterator<char>(in)), {});
  Bytes b;
  b = base;
  b.resize(b.size() - 1);
  Invalid(iv, "101-truncated", "002 without its last byte", b, ErrorCode::kTruncated);
  b = base;
  b[0] = 'C';
  Invalid(iv, "102-bad-magic", "first magic byte changed", b, ErrorCode::kBadMagic);
  b = base;
  b[8] = 2;
  Invalid(iv, "103-version-2", "format_major 2", b, ErrorCode::kUnsupportedVersion);
  b = base;
  b[kPreambleSize + kChunkHeaderSize + 40] ^= 1;  // a sigma bit, CRC left stale
  Invalid(iv, "104-bad-crc", "a HEAD byte flipped, CRC not updated", b, ErrorCode::kChecksumMismatch);
  b = base;
  for (int k = 0; k < 8; ++k) b[kPreambleSize + kChunkHeaderSize + 32 + k] = 0;  // sigma = +0
  FixCrc(&b, kPreambleSize);
  Invalid(iv, "105-sigma-zero", "sigma = 0 with a valid CRC", b, ErrorCode::kCorrupt);
  b = base;
  StoreLE32(b.data() + kPreambleSize + kChunkHeaderSize + 8, 1u << 31);  // N = 2^31
  StoreLE32(b.data() + kPreambleSize + kChunkHeaderSize + 12, 0);
  FixCrc(&b, kPreambleSize);
  Invalid(iv, "106-huge-count", "point_count 2^31 in a tiny file", b, ErrorCode::kLimitExceeded);
  b = base;
  b.push_back(0);
  Invalid(iv, "107-trailing-byte", "a zero byte after DONE", b, ErrorCode::kCorrupt);
  {
    Bytes chunk = {'X', 'T', 'R', 'A', 0, 0, 0, 0, 0, 0, 0, 0};
    StoreLE32(chunk.data() + 8, Crc32c(ByteView(chunk.data(), 8)));
    b = base;
    size_t after_head = kPreambleSize + kChunkHeaderSize + kHeaderPayloadSizeV1 + kChunkTrailerSize;
    b.insert(b.begin() + after_head, chunk.begin(), chunk.end());
    Invalid(iv, "108-unknown-mandatory-chunk", "an unknown mandatory chunk XTRA after HEAD", b,
            ErrorCode::kUnsupportedFeature);
  }
  b = base;
  b[kPreambleSize + kChunkHeaderSize + 16] = 9;  // kernel 9
  FixCrc(&b, kPreambleSize);
  Invalid(iv, "109-unknown-kernel", "kernel byte 9", b, ErrorCode::kUnsupportedFeature);
  // Must-fail vectors in coefficient mode 4, derived from 010 (spec §10.13.1).
  {
    std::ifstream p_in(v / "010-torus-predicted.csrbf", std::ios::binary);
    const Bytes predicted_base((std::istreambuf_iterator<char>(p_in)), {});
    const ContainerSummary chunks = ListChunks(predicted_base);
    size_t coef_at = 0;
    for (const ChunkInfo& c : chunks.chunks)
      if (c.tag == kTagCoefficients) coef_at = size_t(c.offset);
    const size_t payload = coef_at + kChunkHeaderSize;
    b = predicted_base;
    b[payload] = 0;
    FixCrc(&b, coef_at);
    Invalid(iv, "110-predicted-zero-iterations", "010 with K = 0 in its COEF payload", b,
            ErrorCode::kCorrupt);
    b = predicted_base;
    b[payload] = 33;
    FixCrc(&b, coef_at);
    Invalid(iv, "111-predicted-33-iterations", "010 with K = 33 in its COEF payload", b,
            ErrorCode::kCorrupt);
    b = predicted_base;
    b[payload + 7] = 1;
    FixCrc(&b, coef_at);
    Invalid(iv, "112-predicted-nonzero-padding", "010 with a nonzero COEF padding byte", b,
            ErrorCode::kCorrupt);
    b = predicted_base;
    const double wide_sigma = 1000.0;  // the torus spans about 2.7: every center a neighbour
    const uint64_t sigma_bits = std::bit_cast<uint64_t>(wide_sigma);
    for (int k = 0; k < 8; ++k)
      b[kPreambleSize + kChunkHeaderSize + 32 + k] = uint8_t(sigma_bits >> (8 * k));
    FixCrc(&b, kPreambleSize);
    Invalid(iv, "113-predicted-sigma-spans-model",
            "010 with sigma = 1000: 2N^2 pairs, above the 96 x 2N of spec 10.13.2", b,
            ErrorCode::kLimitExceeded);
  }
  std::printf("vectors written to %s\n", root.string().c_str());
  return 0;
}

// csrbf-wasm-bench-native FILE.csrbf [RESOLUTION [DECODES [MESHES]]]: the
// native time of what the WebAssembly module does for decode() and mesh()
// (the same decoder_session.cc functions), for web/bench.js to set beside the
// module's time on the same file in the same run. One untimed decode and mesh
// first (the module's figures are warm too: its heap has grown, its code is
// compiled), then DECODES timed decodes (default 10) and MESHES timed meshes
// (default 1). Prints one JSON object: every time in milliseconds and the
// mesh's triangle count.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "wasm/decoder_session.h"

namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::string JsonList(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.4f", i ? "," : "", v[i]);
    s += b;
  }
  return s + "]";
}

int Fail(const csrbf::Status& s) {
  std::fprintf(stderr, "csrbf-wasm-bench-native: %s\n", s.ToString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 5) {
    std::fprintf(stderr, "usage: csrbf-wasm-bench-native FILE.csrbf [RESOLUTION [DECODES [MESHES]]]\n");
    return 2;
  }
  const int resolution = argc > 2 ? std::atoi(argv[2]) : 128;
  const int decodes = argc > 3 ? std::atoi(argv[3]) : 10;
  const int meshes = argc > 4 ? std::atoi(argv[4]) : 1;
  if (decodes < 1 || meshes < 1) {
    std::fprintf(stderr, "csrbf-wasm-bench-native: DECODES and MESHES must be at least 1\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "csrbf-wasm-bench-native: cannot open %s\n", argv[1]);
    return 1;
  }
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  auto decode = [&] { return csrbf::web::DecodeModel(bytes, csrbf::web::kBrowserMaxPoints); };
  auto mesh = [&](const csrbf::web::DecodedModel& m) {
    return csrbf::web::MeshModel(m, resolution, csrbf::web::kBrowserMaxMeshCells,
                                 csrbf::web::kBrowserMaxMeshTriangles);
  };

  auto model = decode();  // untimed warm-up
  if (!model.ok()) return Fail(model.status());
  auto warm = mesh(*model);
  if (!warm.ok()) return Fail(warm.status());
  std::vector<double> decode_ms, mesh_ms;
  for (int r = 0; r < decodes; ++r) {
    const auto t0 = Clock::now();
    auto m = decode();
    decode_ms.push_back(Ms(Clock::now() - t0));
    if (!m.ok()) return Fail(m.status());
  }
  size_t triangles = 0;
  for (int r = 0; r < meshes; ++r) {
    const auto t0 = Clock::now();
    auto m = mesh(*model);
    mesh_ms.push_back(Ms(Clock::now() - t0));
    if (!m.ok()) return Fail(m.status());
    triangles = m->indices.size() / 3;
  }
  std::printf("{\"decode_ms\":%s,\"mesh_ms\":%s,\"triangles\":%zu,\"resolution\":%d}\n",
              JsonList(decode_ms).c_str(), JsonList(mesh_ms).c_str(), triangles, resolution);
  return 0;
}

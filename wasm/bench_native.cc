// csrbf-wasm-bench-native FILE.csrbf [RESOLUTION [REPEATS]]: the native time
// of what the WebAssembly module does for decode() and mesh() (the same
// decoder_session.cc functions), for web/test/bench.js to set beside the
// module's time on the same file in the same run. One untimed run first (the
// module's figures are warm too: its heap has grown, its code is compiled),
// then REPEATS timed ones. Prints one JSON object with the median and minimum
// of each step in milliseconds and the mesh's size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "wasm/decoder_session.h"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: csrbf-wasm-bench-native FILE.csrbf [RESOLUTION [REPEATS]]\n");
    return 2;
  }
  const int resolution = argc > 2 ? std::atoi(argv[2]) : 128;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 10;
  if (repeats < 1) {
    std::fprintf(stderr, "csrbf-wasm-bench-native: REPEATS must be at least 1\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  if (!in.good() && !in.eof()) {
    std::fprintf(stderr, "csrbf-wasm-bench-native: cannot read %s\n", argv[1]);
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::vector<double> decode_ms, mesh_ms;
  size_t triangles = 0;
  for (int r = -1; r < repeats; ++r) {
    const auto t0 = Clock::now();
    auto model = csrbf::web::DecodeModel(bytes, csrbf::web::kBrowserMaxPoints);
    const auto t1 = Clock::now();
    if (!model.ok()) {
      std::fprintf(stderr, "csrbf-wasm-bench-native: %s\n", model.status().ToString().c_str());
      return 1;
    }
    auto mesh = csrbf::web::MeshModel(*model, resolution, csrbf::web::kBrowserMaxMeshCells,
                                      csrbf::web::kBrowserMaxMeshTriangles);
    const auto t2 = Clock::now();
    if (!mesh.ok()) {
      std::fprintf(stderr, "csrbf-wasm-bench-native: %s\n", mesh.status().ToString().c_str());
      return 1;
    }
    triangles = mesh->indices.size() / 3;
    if (r < 0) continue;
    decode_ms.push_back(ms(t1 - t0));
    mesh_ms.push_back(ms(t2 - t1));
  }
  std::printf("{\"decode_ms\":%.4f,\"decode_min_ms\":%.4f,\"mesh_ms\":%.4f,\"mesh_min_ms\":%.4f,"
              "\"triangles\":%zu,\"resolution\":%d,\"repeats\":%d}\n",
              Median(decode_ms), *std::min_element(decode_ms.begin(), decode_ms.end()),
              Median(mesh_ms), *std::min_element(mesh_ms.begin(), mesh_ms.end()), triangles,
              resolution, repeats);
  return 0;
}

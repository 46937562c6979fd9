// Example: an application that links the installed libcsrbfcodec, decodes a
// .csrbf file and evaluates the surface, with no refitting.
//
//   c++ -std=c++20 evaluate_decoded.cc $(pkg-config --cflags --libs csrbfcodec) -o evaluate_decoded
//   ./evaluate_decoded model.csrbf 0.01 0.1 0.02
//
// (or find_package(csrbfcodec) and link csrbfcodec::csrbfcodec; see
// tests/install/CMakeLists.txt). Prints f(x), grad f(x) and the Taubin
// distance |f| / |grad f| of the point x to the surface, and how far the
// decoded surface points are from the zero set.
#include <csrbf/decoder.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2 && argc != 5) {
    std::fprintf(stderr, "usage: %s FILE.csrbf [x y z]\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 1;
  }
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});

  // Decode: every error is a Status with a code, a message and a byte offset.
  csrbf::Result<csrbf::DecodedFile> file = csrbf::DecodeFile(bytes);
  if (!file.ok()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], file.status().ToString().c_str());
    return 1;
  }
  csrbf::Result<csrbf::Implicit> f = file->MakeImplicit();
  if (!f.ok()) {
    std::fprintf(stderr, "%s\n", f.status().ToString().c_str());
    return 1;
  }
  std::printf("%u surface points, %zu centers, kernel %s, sigma %g\n", file->header.point_count,
              f->size(), std::string(csrbf::KernelName(f->kernel())).c_str(), f->sigma());

  // The decoded surface points lie on the zero set: the fit interpolates
  // them (up to the coefficient quantization of a lossy file).
  double worst = 0;
  for (const csrbf::Vec3& p : file->positions) {
    csrbf::Vec3 grad;
    const double value = f->ValueAndGradient(p, &grad);
    worst = std::max(worst, std::abs(value) / csrbf::Norm(grad));
  }
  std::printf("largest distance |f| / |grad f| of a decoded surface point: %.3g (sigma %.3g)\n",
              worst, f->sigma());

  csrbf::Vec3 x = file->positions[0] + (0.5 * file->header.delta) * file->normals[0];
  if (argc == 5) x = {std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4])};
  csrbf::Vec3 g;
  const double v = f->ValueAndGradient(x, &g);
  std::printf("f(%g, %g, %g) = %.9g, grad f = (%.6g, %.6g, %.6g), distance ~ %.6g\n", x.x, x.y,
              x.z, v, g.x, g.y, g.z, std::abs(v) / csrbf::Norm(g));
  return worst < 1e-3 * f->sigma() ? 0 : 1;
}

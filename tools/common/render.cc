#include "tools/common/render.h"
#include "format/api_guard.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace csrbf::tools {
namespace {

constexpr int kSupersample = 2;
constexpr double kPi = 3.14159265358979323846;
constexpr double kAzimuthDegrees = 35;
constexpr double kElevationDegrees = 20;
constexpr double kFill = 0.9;  // fraction of the frame the model spans

Vec3 Normalized(const Vec3& v) {
  double n = Norm(v);
  return n > 0 ? (1.0 / n) * v : Vec3{0, 0, 1};
}

// Model -> view: rotate about +y by the azimuth, then tilt about +x so that
// the camera (looking along -z) sees the model from slightly above.
struct View {
  double ca, sa, ce, se;
  View() {
    double a = kAzimuthDegrees * kPi / 180, e = kElevationDegrees * kPi / 180;
    ca = std::cos(a), sa = std::sin(a), ce = std::cos(e), se = std::sin(e);
  }
  Vec3 Rotate(const Vec3& p) const {
    Vec3 q{ca * p.x + sa * p.z, p.y, -sa * p.x + ca * p.z};
    return {q.x, ce * q.y - se * q.z, se * q.y + ce * q.z};
  }
};

struct Shaded {
  double r, g, b;
};

// Key light from the upper left front, a dim fill from the right, ambient, and
// a small specular highlight; front faces grey-blue, back faces warm grey.
Shaded Shade(Vec3 n, bool back) {
  static const Vec3 key = Normalized({-0.45, 0.65, 0.75});
  static const Vec3 fill = Normalized({0.7, -0.1, 0.5});
  static const Vec3 half = Normalized(key + Vec3{0, 0, 1});
  const Shaded base = back ? Shaded{0.62, 0.52, 0.45} : Shaded{0.55, 0.64, 0.78};
  double diffuse = 0.78 * std::max(0.0, Dot(n, key)) + 0.22 * std::max(0.0, Dot(n, fill));
  double light = 0.22 + diffuse;
  double spec = back ? 0 : 0.18 * std::pow(std::max(0.0, Dot(n, half)), 48);
  return {base.r * light + spec, base.g * light + spec, base.b * light + spec};
}

uint8_t ToByte(double v) { return uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

void PngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void PngFlush(png_structp) {}

}  // namespace

uint64_t DefaultRenderPixelTests(const RenderOptions& options, size_t triangles) {
  const uint64_t pixels = uint64_t(std::max(options.width, 0)) * uint64_t(std::max(options.height, 0)) *
                          kSupersample * kSupersample;
  return 64 * pixels + 16 * uint64_t(triangles);
}

std::array<uint8_t, 3> RenderBackground(int y, int height) {
  double t = height > 1 ? double(y) / (height - 1) : 0;
  return {ToByte(0.985 - 0.10 * t), ToByte(0.985 - 0.09 * t), ToByte(0.99 - 0.06 * t)};
}

namespace {

Result<RgbImage> RenderMeshUnguarded(const TriangleMesh& mesh, const RenderOptions& options) {
  const int w = options.width, h = options.height;
  if (w < kMinRenderSize || h < kMinRenderSize || w > kMaxRenderSize || h > kMaxRenderSize)
    return Status(ErrorCode::kInvalidArgument,
                  "render: size " + std::to_string(w) + "x" + std::to_string(h) +
                      " is outside [" + std::to_string(kMinRenderSize) + ", " +
                      std::to_string(kMaxRenderSize) + "]");
  if (mesh.triangles.empty())
    return Status(ErrorCode::kInvalidArgument, "render: the mesh has no triangles");
  const bool smooth = !mesh.normals.empty();
  if (smooth && mesh.normals.size() != mesh.vertices.size())
    return Status(ErrorCode::kInvalidArgument, "render: normals and vertices differ in number");
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t)
      if (v >= mesh.vertices.size())
        return Status(ErrorCode::kInvalidArgument, "render: a triangle indexes past the vertices");
  for (const Vec3& p : mesh.vertices)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status(ErrorCode::kInvalidArgument, "render: a vertex is not finite");

  const View view;
  std::vector<Vec3> p(mesh.vertices.size());
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0};
  Vec3 hi{-lo.x, -lo.y, 0};
  // Fit only what is drawn (unreferenced vertices would skew the framing).
  std::vector<uint8_t> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t) used[v] = 1;
  for (size_t i = 0; i < p.size(); ++i) {
    p[i] = view.Rotate(mesh.vertices[i]);
    if (!used[i]) continue;
    lo.x = std::min(lo.x, p[i].x), lo.y = std::min(lo.y, p[i].y);
    hi.x = std::max(hi.x, p[i].x), hi.y = std::max(hi.y, p[i].y);
  }
  const int sw = w * kSupersample, sh = h * kSupersample;
  double span_x = std::max(hi.x - lo.x, 1e-300), span_y = std::max(hi.y - lo.y, 1e-300);
  double scale = kFill * std::min(sw / span_x, sh / span_y);
  double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y);
  for (Vec3& q : p) q = {0.5 * sw + scale * (q.x - cx), 0.5 * sh - scale * (q.y - cy), q.z};

  const uint64_t max_tests = options.max_pixel_tests ? options.max_pixel_tests
                                                     : DefaultRenderPixelTests(options, mesh.triangles.size());
  uint64_t tests = 0;
  std::vector<double> depth(size_t(sw) * sh, -std::numeric_limits<double>::infinity());
  std::vector<Shaded> color(size_t(sw) * sh);
  std::vector<uint8_t> covered(size_t(sw) * sh, 0);
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    // Screen y grows downward, so a counter-clockwise (front) triangle has a
    // negative signed area here.
    double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0 || !std::isfinite(area)) continue;
    const bool back = area > 0;
    Vec3 face = Normalized(Cross(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                 mesh.vertices[t[2]] - mesh.vertices[t[0]]));
    Vec3 n0 = smooth ? mesh.normals[t[0]] : face, n1 = smooth ? mesh.normals[t[1]] : face,
         n2 = smooth ? mesh.normals[t[2]] : face;
    int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
    int x1 = std::min(sw - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
    int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
    int y1 = std::min(sh - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
    if (x1 >= x0 && y1 >= y0) tests += uint64_t(x1 - x0 + 1) * uint64_t(y1 - y0 + 1);
    if (tests > max_tests)
      return Status(ErrorCode::kLimitExceeded,
                    "render: the triangles need more than " + std::to_string(max_tests) +
                        " pixel tests (they are large and overlap); raise "
                        "RenderOptions::max_pixel_tests");
    for (int y = y0; y <= y1; ++y) {
      double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        double px = x + 0.5;
        double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
        double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
        double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        double z = wa * a.z + wb * b.z + wc * c.z;
        size_t k = size_t(y) * sw + x;
        if (z <= depth[k]) continue;
        depth[k] = z;
        Vec3 n = view.Rotate(Normalized(wa * n0 + wb * n1 + wc * n2));
        if (back) n = -1.0 * n;
        color[k] = Shade(n, back);
        covered[k] = 1;
      }
    }
  }

  RgbImage image{w, h, std::vector<uint8_t>(size_t(w) * h * 3)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double r = 0, g = 0, b = 0;
      for (int dy = 0; dy < kSupersample; ++dy) {
        for (int dx = 0; dx < kSupersample; ++dx) {
          int sy = y * kSupersample + dy, sx = x * kSupersample + dx;
          size_t k = size_t(sy) * sw + sx;
          if (covered[k]) {
            r += color[k].r, g += color[k].g, b += color[k].b;
          } else {
            auto bg = RenderBackground(y, h);
            r += bg[0] / 255.0, g += bg[1] / 255.0, b += bg[2] / 255.0;
          }
        }
      }
      const double inv = 1.0 / (kSupersample * kSupersample);
      uint8_t* out = &image.rgb[(size_t(y) * w + x) * 3];
      out[0] = ToByte(r * inv), out[1] = ToByte(g * inv), out[2] = ToByte(b * inv);
    }
  }
  return image;
}

}  // namespace

Result<RgbImage> RenderMesh(const TriangleMesh& mesh, const RenderOptions& options) {
  return GuardApi("RenderMesh", [&] { return RenderMeshUnguarded(mesh, options); });
}

namespace {

Result<Bytes> EncodePngUnguarded(const RgbImage& image) {
  if (image.width < 1 || image.height < 1 || image.width > kMaxRenderSize ||
      image.height > kMaxRenderSize ||
      image.rgb.size() != size_t(image.width) * image.height * 3)
    return Status(ErrorCode::kInvalidArgument, "png: bad image size");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return Status(ErrorCode::kOutOfMemory, "png: cannot create the writer");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return Status(ErrorCode::kOutOfMemory, "png: cannot create the info struct");
  }
  Bytes out;
  std::vector<png_bytep> rows(size_t(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[size_t(y)] = const_cast<png_bytep>(&image.rgb[size_t(y) * image.width * 3]);
  // libpng reports errors by longjmp; only trivially destructible state is
  // created between here and the end of the writes.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Status(ErrorCode::kIoError, "png: libpng failed while encoding");
  }
  png_set_write_fn(png, &out, PngWrite, PngFlush);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

Result<Bytes> EncodePng(const RgbImage& image) {
  return GuardApi("EncodePng", [&] { return EncodePngUnguarded(image); });
}

Result<Bytes> RenderMeshPng(const TriangleMesh& mesh, const RenderOptions& options) {
  CSRBF_ASSIGN_OR_RETURN(RgbImage image, RenderMesh(mesh, options));
  return EncodePng(image);
}

}  // namespace csrbf::tools

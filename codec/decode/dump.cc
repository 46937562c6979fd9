#include "csrbf/dump.h"

#include <bit>
#include <cinttypes>
#include <cstdio>

namespace csrbf {
namespace {

void Hex64(std::string* out, double v) {
  char b[20];
  std::snprintf(b, sizeof b, " %016" PRIx64, std::bit_cast<uint64_t>(v));
  *out += b;
}

void Line(std::string* out, const char* key, uint64_t v) {
  *out += key;
  *out += ' ';
  *out += std::to_string(v);
  *out += '\n';
}

void Vec(std::string* out, char tag, size_t i, const Vec3& v) {
  *out += tag;
  *out += ' ';
  *out += std::to_string(i);
  Hex64(out, v.x);
  Hex64(out, v.y);
  Hex64(out, v.z);
  *out += '\n';
}

}  // namespace

// spec §12.2
std::string CanonicalDump(const DecodedFile& f) {
  const Header& h = f.header;
  std::string s = "csrbf-dump 1\n";
  Line(&s, "format_minor", f.format_minor);
  Line(&s, "point_count", h.point_count);
  Line(&s, "center_count", h.center_count);
  Line(&s, "kernel", uint8_t(h.kernel));
  Line(&s, "position_scheme", uint8_t(h.position_scheme));
  Line(&s, "position_bits", h.position_bits);
  Line(&s, "normal_scheme", uint8_t(h.normal_scheme));
  Line(&s, "normal_bits", h.normal_bits);
  Line(&s, "coefficient_mode", uint8_t(h.coefficient_mode));
  Line(&s, "coefficient_bits", h.coefficient_bits);
  Line(&s, "ppm_order", h.ppm_order);
  Line(&s, "offsurface_rule", uint8_t(h.offsurface_rule));
  s += "sigma";
  Hex64(&s, h.sigma);
  s += "\ndelta";
  Hex64(&s, h.delta);
  s += "\nbbox_min";
  for (int a = 0; a < 3; ++a) Hex64(&s, h.bbox_min[a]);
  s += "\nbbox_extent";
  for (int a = 0; a < 3; ++a) Hex64(&s, h.bbox_extent[a]);
  s += '\n';
  for (size_t i = 0; i < f.positions.size(); ++i) Vec(&s, 'p', i, f.positions[i]);
  for (size_t i = 0; i < f.normals.size(); ++i) Vec(&s, 'n', i, f.normals[i]);
  for (size_t i = 0; i < f.halvings.size(); ++i)
    s += "h " + std::to_string(i) + " " + std::to_string(f.halvings[i]) + "\n";
  for (size_t j = 0; j < f.centers.size(); ++j) Vec(&s, 'c', j, f.centers[j]);
  for (size_t j = 0; j < f.coefficients.size(); ++j) {
    char b[48];
    std::snprintf(b, sizeof b, "l %zu %08" PRIx32 "\n", j, std::bit_cast<uint32_t>(f.coefficients[j]));
    s += b;
  }
  s += "end\n";
  return s;
}

}  // namespace csrbf

#include "tools/common/shape_mesh.h"

#include <algorithm>
#include <cmath>

namespace csrbf::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Merge tolerance: the shapes are built around the origin at unit size
// (moved afterwards when far away), so an absolute quantum serves.
constexpr double kMergeQuantum = 1e-9;

struct Ring {
  std::vector<uint32_t> ids;  // one id for a pole
  std::vector<double> angles;
  ProfilePoint at;
  ProfilePoint outward;  // in the (r, z) plane
};

Vec3 Outward3(const ProfilePoint& o, double angle) {
  return {o.r * std::cos(angle), o.r * std::sin(angle), o.z};
}

}  // namespace

uint32_t ShapeMeshBuilder::Vertex(const Vec3& p) {
  const auto key = std::make_tuple(std::llround(p.x / kMergeQuantum), std::llround(p.y / kMergeQuantum),
                                   std::llround(p.z / kMergeQuantum));
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  const uint32_t id = uint32_t(vertices_.size());
  vertices_.push_back(p);
  index_.emplace(key, id);
  return id;
}

void ShapeMeshBuilder::Triangle(uint32_t a, uint32_t b, uint32_t c, const Vec3& outward) {
  if (a == b || b == c || a == c) return;
  const Vec3 n = Cross(vertices_[b] - vertices_[a], vertices_[c] - vertices_[a]);
  if (Dot(n, outward) < 0) std::swap(b, c);
  triangles_.push_back({a, b, c});
}

void ShapeMeshBuilder::Grid(const std::vector<std::vector<Vec3>>& grid,
                            const std::function<Vec3(const Vec3&)>& outward) {
  std::vector<std::vector<uint32_t>> id(grid.size());
  for (size_t i = 0; i < grid.size(); ++i)
    for (const Vec3& p : grid[i]) id[i].push_back(Vertex(p));
  for (size_t i = 0; i + 1 < grid.size(); ++i) {
    for (size_t j = 0; j + 1 < grid[i].size() && j + 1 < grid[i + 1].size(); ++j) {
      const Vec3 mid = 0.25 * (grid[i][j] + grid[i][j + 1] + grid[i + 1][j] + grid[i + 1][j + 1]);
      const Vec3 o = outward(mid);
      Triangle(id[i][j], id[i + 1][j], id[i + 1][j + 1], o);
      Triangle(id[i][j], id[i + 1][j + 1], id[i][j + 1], o);
    }
  }
}

void ShapeMeshBuilder::Revolution(std::span<const ProfilePoint> profile, bool closed,
                                  const std::function<double(double s)>& spacing) {
  if (profile.size() < 2) return;
  // Arc length at each profile vertex.
  std::vector<ProfilePoint> pts(profile.begin(), profile.end());
  if (closed) pts.push_back(profile.front());
  std::vector<double> arc(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i)
    arc[i] = arc[i - 1] + std::hypot(pts[i].r - pts[i - 1].r, pts[i].z - pts[i - 1].z);
  const double length = arc.back();
  auto at = [&](double s, ProfilePoint* outward) {
    const size_t k = size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    const size_t i = std::min(std::max<size_t>(k, 1), pts.size() - 1) - 1;
    const double seg = arc[i + 1] - arc[i];
    const double t = seg > 0 ? std::clamp((s - arc[i]) / seg, 0.0, 1.0) : 0.0;
    const double dr = pts[i + 1].r - pts[i].r, dz = pts[i + 1].z - pts[i].z;
    const double len = std::hypot(dr, dz);
    *outward = len > 0 ? ProfilePoint{dz / len, -dr / len} : ProfilePoint{1, 0};
    return ProfilePoint{pts[i].r + t * dr, pts[i].z + t * dz};
  };
  // Resample: steps of the local spacing, the last step stretched to end
  // exactly at the profile's end.
  std::vector<double> stations = {0.0};
  while (stations.back() < length) stations.push_back(stations.back() + std::max(spacing(stations.back()), 1e-6));
  const double stretch = length / stations.back();
  for (double& s : stations) s *= stretch;
  if (closed) stations.pop_back();  // the end is the start
  std::vector<Ring> rings;
  for (size_t i = 0; i < stations.size(); ++i) {
    Ring ring;
    ring.at = at(stations[i], &ring.outward);
    const double h = spacing(stations[i]);
    const int n = ring.at.r < 1e-9 ? 1 : std::max(3, int(std::lround(2 * kPi * ring.at.r / h)));
    const double offset = (i % 2) ? kPi / n : 0.0;  // staggered rings: better triangles
    for (int k = 0; k < n; ++k) {
      const double a = offset + 2 * kPi * k / n;
      ring.angles.push_back(a);
      ring.ids.push_back(Vertex({ring.at.r * std::cos(a), ring.at.r * std::sin(a), ring.at.z}));
    }
    rings.push_back(std::move(ring));
  }
  // Joins two rings by walking both around in angle order, each step adding
  // the triangle that advances the ring whose next vertex comes first.
  auto join = [&](const Ring& a, const Ring& b) {
    const ProfilePoint o{0.5 * (a.outward.r + b.outward.r), 0.5 * (a.outward.z + b.outward.z)};
    const size_t na = a.ids.size(), nb = b.ids.size();
    if (na == 1 || nb == 1) {
      const Ring& pole = na == 1 ? a : b;
      const Ring& ring = na == 1 ? b : a;
      for (size_t k = 0; k < ring.ids.size(); ++k) {
        const size_t k1 = (k + 1) % ring.ids.size();
        Triangle(pole.ids[0], ring.ids[k], ring.ids[k1], Outward3(o, 0.5 * (ring.angles[k] + ring.angles[k] + 2 * kPi / ring.ids.size())));
      }
      return;
    }
    size_t i = 0, j = 0;
    while (i < na || j < nb) {
      const double next_a = i < na ? a.angles[i] + 2 * kPi / na : 1e300;
      const double next_b = j < nb ? b.angles[j] + 2 * kPi / nb : 1e300;
      const uint32_t ai = a.ids[i % na], bj = b.ids[j % nb];
      if (next_a <= next_b) {
        Triangle(ai, bj, a.ids[(i + 1) % na], Outward3(o, a.angles[i % na]));
        ++i;
      } else {
        Triangle(ai, bj, b.ids[(j + 1) % nb], Outward3(o, b.angles[j % nb]));
        ++j;
      }
    }
  };
  for (size_t i = 0; i + 1 < rings.size(); ++i) join(rings[i], rings[i + 1]);
  if (closed && rings.size() > 2) join(rings.back(), rings.front());
}

}  // namespace csrbf::tools

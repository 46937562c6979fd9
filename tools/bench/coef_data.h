// Realistic CSRBF coefficients for the coefficient benchmark only (not part
// of the library, which has its own fitter in fit/solve/).
//
// Recipe (issue "coefficients"): the bunny (or igea), vertex normals from the
// area-weighted face normals, farthest-point subsampling to N points (a
// stand-in for the curvature-aware subsampler with similar, near-uniform
// spacing), positions quantized to a 12-bit grid and put in Morton order (the
// geometry coder's canonical order), one outward off-surface center per point
// at delta = 0.5 x mean nearest-neighbour distance with target +delta,
// Wendland C2 with sigma = 2 x mean distance to the 10th nearest neighbour,
// solved with Eigen's SimplicialLDLT and rounded to float32.
#ifndef CSRBF_TOOLS_BENCH_COEF_DATA_H_
#define CSRBF_TOOLS_BENCH_COEF_DATA_H_

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nanoflann.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::bench {

struct CoefData {
  std::vector<Vec3> original;   // every bunny vertex with a normal (PSNR set)
  std::vector<Vec3> positions;  // N surface centers, Morton order
  std::vector<Vec3> centers;    // 2N: positions, then off-surface partners
  std::vector<double> lambda64; // the binary64 solution
  std::vector<float> lambda;    // 2N: surface then off-surface partners
  double sigma = 0, delta = 0;
};

struct PointCloudAdaptor {
  const std::vector<Vec3>* pts;
  size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*pts)[i][int(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>, PointCloudAdaptor, 3, uint32_t>;

// Adds the area-weighted normal of triangle (a, b, c) to its vertices.
inline void AddTriangle(const std::vector<Vec3>& v, int a, int b, int c, std::vector<Vec3>* n) {
  const int m = int(v.size());
  if (a < 0 || b < 0 || c < 0 || a >= m || b >= m || c >= m) return;
  const Vec3 fn = Cross(v[b] - v[a], v[c] - v[a]);  // length = 2 x area
  for (int i : {a, b, c}) (*n)[i] = (*n)[i] + fn;
}

// Reads x y z (the first three vertex properties, float32) and the faces
// (`face` lists, ASCII or binary) or triangle strips (`tristrips`, binary,
// -1 restarts) of the two shared models; vertex normals are the sums of the
// adjacent area-weighted face normals. False on failure.
inline bool ReadAsciiPly(const std::string& path, std::vector<Vec3>* v, std::vector<Vec3>* n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string line;
  size_t nv = 0, nf = 0, vprops = 0;
  bool in_vertex = false, binary = false, strips = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format") {
      std::string f;
      ls >> f;
      binary = f == "binary_little_endian";
    } else if (w == "element") {
      std::string what;
      ls >> what;
      in_vertex = what == "vertex";
      if (in_vertex) ls >> nv;
      if (what == "face" || what == "tristrips") ls >> nf;
      strips = what == "tristrips";
    } else if (w == "property" && in_vertex) {
      ++vprops;
    } else if (w == "end_header") {
      break;
    }
  }
  v->resize(nv);
  n->assign(nv, Vec3{});
  if (binary) {
    // igea.ply: vertices of float32 only, one tristrips list of int32.
    std::vector<float> buf(vprops);
    for (size_t i = 0; i < nv; ++i) {
      if (!in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(4 * vprops))) return false;
      (*v)[i] = {buf[0], buf[1], buf[2]};
    }
    if (!strips) return false;
    for (size_t f = 0; f < nf; ++f) {
      int32_t k = 0;
      if (!in.read(reinterpret_cast<char*>(&k), 4) || k < 0) return false;
      std::vector<int32_t> idx(static_cast<size_t>(k));
      if (!in.read(reinterpret_cast<char*>(idx.data()), std::streamsize(4) * k)) return false;
      size_t run = 0;  // position in the current strip
      for (int32_t i = 0; i < k; ++i) {
        if (idx[i] < 0) {
          run = 0;
          continue;
        }
        if (++run >= 3) {
          const int a = idx[i - 2], b = idx[i - 1], c = idx[i];
          if (run % 2 == 1) AddTriangle(*v, a, b, c, n);  // strips alternate winding
          else AddTriangle(*v, b, a, c, n);
        }
      }
    }
    return true;
  }
  for (size_t i = 0; i < nv; ++i) {
    double x[16] = {};
    for (size_t p = 0; p < vprops && p < 16; ++p) in >> x[p];
    (*v)[i] = {x[0], x[1], x[2]};
  }
  for (size_t f = 0; f < nf; ++f) {
    int k;
    in >> k;
    std::vector<int> idx(k);
    for (int& i : idx) in >> i;
    for (int t = 1; t + 1 < k; ++t) AddTriangle(*v, idx[0], idx[t], idx[t + 1], n);
  }
  return bool(in) || in.eof();
}

inline uint64_t Morton3(uint32_t x, uint32_t y, uint32_t z) {
  uint64_t m = 0;
  for (int b = 0; b < 21; ++b) {
    m |= uint64_t((x >> b) & 1) << (3 * b + 2) | uint64_t((y >> b) & 1) << (3 * b + 1) |
         uint64_t((z >> b) & 1) << (3 * b);
  }
  return m;
}

// Builds the coefficients of the recipe above for `target` points; empty on failure.
inline CoefData MakeBunnyCoefficients(const std::string& ply, size_t target) {
  CoefData out;
  std::vector<Vec3> v, n;
  if (!ReadAsciiPly(ply, &v, &n)) return out;
  std::vector<Vec3> pv, pn;
  for (size_t i = 0; i < v.size(); ++i) {
    const double len = Norm(n[i]);
    if (len > 0) {
      pv.push_back(v[i]);
      pn.push_back((1.0 / len) * n[i]);
    }
  }
  if (pv.size() < target) return out;
  out.original = pv;
  // Farthest-point subsampling from vertex 0.
  std::vector<double> d2(pv.size(), 1e300);
  std::vector<size_t> keep;
  size_t cur = 0;
  for (size_t k = 0; k < target; ++k) {
    keep.push_back(cur);
    size_t best = 0;
    double bd = -1;
    for (size_t i = 0; i < pv.size(); ++i) {
      d2[i] = std::min(d2[i], SquaredDistance(pv[i], pv[cur]));
      if (d2[i] > bd) bd = d2[i], best = i;
    }
    cur = best;
  }
  // 12-bit quantization and Morton order.
  Vec3 lo = pv[0], hi = pv[0];
  for (const Vec3& p : pv)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  double ext = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  struct Q { uint64_t m; Vec3 p, n; };
  std::vector<Q> q;
  for (size_t i : keep) {
    uint32_t c[3];
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      c[a] = uint32_t(std::min(4095.0, std::floor((pv[i][a] - lo[a]) / ext * 4096.0)));
      p[a] = lo[a] + (c[a] + 0.5) * ext / 4096.0;
    }
    q.push_back({Morton3(c[0], c[1], c[2]), p, pn[i]});
  }
  std::sort(q.begin(), q.end(), [](const Q& a, const Q& b) { return a.m < b.m; });
  q.erase(std::unique(q.begin(), q.end(), [](const Q& a, const Q& b) { return a.m == b.m; }),
          q.end());
  const size_t N = q.size();
  for (const Q& e : q) out.positions.push_back(e.p);
  // Spacing statistics on the kept surface points.
  PointCloudAdaptor ad{&out.positions};
  KdTree tree(3, ad, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  double sum1 = 0, sum10 = 0;
  for (size_t i = 0; i < N; ++i) {
    uint32_t idx[11];
    double dd[11];
    const double qp[3] = {out.positions[i].x, out.positions[i].y, out.positions[i].z};
    tree.knnSearch(qp, 11, idx, dd);
    sum1 += std::sqrt(dd[1]);
    sum10 += std::sqrt(dd[10]);
  }
  out.delta = 0.5 * sum1 / N;
  out.sigma = 2.0 * sum10 / N;
  std::vector<Vec3>& centers = out.centers;
  centers = out.positions;
  for (size_t i = 0; i < N; ++i) centers.push_back(out.positions[i] + out.delta * q[i].n);
  PointCloudAdaptor ad2{&centers};
  KdTree tree2(3, ad2, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree2.buildIndex();
  std::vector<Eigen::Triplet<double>> trip;
  for (size_t i = 0; i < 2 * N; ++i) {
    std::vector<std::pair<uint32_t, double>> hits;
    const double qp[3] = {centers[i].x, centers[i].y, centers[i].z};
    tree2.radiusSearch(qp, out.sigma * out.sigma, hits, nanoflann::SearchParams());
    for (auto [j, dsq] : hits) {
      const double r = std::sqrt(dsq) / out.sigma;
      if (r >= 1) continue;
      const double t = 1 - r;
      trip.emplace_back(int(i), int(j), t * t * t * t * (4 * r + 1));  // Wendland C2
    }
  }
  Eigen::SparseMatrix<double> A(int(2 * N), int(2 * N));
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(int(2 * N));
  for (size_t i = N; i < 2 * N; ++i) b[int(i)] = out.delta;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return CoefData{};
  const Eigen::VectorXd x = solver.solve(b);
  for (int i = 0; i < x.size(); ++i) {
    out.lambda64.push_back(x[i]);
    out.lambda.push_back(float(x[i]));
  }
  return out;
}

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_COEF_DATA_H_

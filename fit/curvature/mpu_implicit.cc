// MPU octree build and blended evaluation (algorithms.md §2.1, §2.2, §2.5, §2.6).
//
// The octree is built eagerly (Kitago evaluates at every input point anyway).
// Nodes are stored in one array, children contiguous and after their parent,
// so bounds can be computed in one reverse pass. Every node carries a bound:
// a radius about its centre that contains the support of every leaf below it,
// which lets evaluation skip whole subtrees.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "csrbf/curvature.h"
#include "fit/curvature/mpu_local_fit.h"
#include "fit/neighbours/kd_tree.h"
#include "format/api_guard.h"
#include "format/parallel.h"

namespace csrbf {

using curvature_internal::BSpline;
using curvature_internal::CellFitInput;
using curvature_internal::FitCell;
using curvature_internal::LocalQuadric;

namespace {

constexpr int kMaxSupportedDepth = 24;

struct Node {
  Eigen::Vector3d center;
  double half = 0;
  double bound = 0;
  int depth = 0;
  int32_t first_child = -1;
  int32_t child_count = 0;
  int32_t leaf = -1;
};

struct Leaf {
  LocalQuadric q;
  double radius = 0;
};

Eigen::Vector3d ToEigen(const Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

struct MpuImplicit::Impl {
  Vec3 origin;        // bbox centre of the input
  double scale = 1;   // bbox diagonal: normalized = (x - origin) / scale
  std::vector<Node> nodes;
  std::vector<Leaf> leaves;
};

MpuImplicit::MpuImplicit(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MpuImplicit::MpuImplicit(MpuImplicit&&) noexcept = default;
MpuImplicit& MpuImplicit::operator=(MpuImplicit&&) noexcept = default;
MpuImplicit::~MpuImplicit() = default;
size_t MpuImplicit::leaf_count() const { return impl_->leaves.size(); }
size_t MpuImplicit::cell_count() const { return impl_->nodes.size(); }

Result<MpuImplicit> MpuImplicit::BuildUnguarded(std::span<const Vec3> points,
                                       std::span<const Vec3> normals,
                                       const MpuOptions& options) {
  if (points.size() != normals.size()) {
    return Status(ErrorCode::kInvalidArgument, "MPU: " + std::to_string(points.size()) +
                                                   " points but " +
                                                   std::to_string(normals.size()) + " normals");
  }
  if (options.min_points < 10 || !(options.max_error > 0) || options.max_depth < 0 ||
      options.max_depth > kMaxSupportedDepth || !(options.support_factor > 0) ||
      !(options.growth_step > 0) || options.max_cells == 0 ||
      options.max_fit_points < static_cast<uint32_t>(options.min_points) ||
      options.max_fit_points < options.min_subdivide_points) {
    return Status(ErrorCode::kInvalidArgument,
                  "MPU: options out of range (min_points >= 10, max_error > 0, "
                  "0 <= max_depth <= 24, support_factor > 0, growth_step > 0, "
                  "max_fit_points >= min_points and min_subdivide_points)");
  }
  if (points.size() < static_cast<size_t>(options.min_points) || points.size() > (1u << 31)) {
    return Status(ErrorCode::kInvalidArgument,
                  "MPU: need between min_points and 2^31 points, got " +
                      std::to_string(points.size()));
  }
  Vec3 lo = points[0], hi = points[0];
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const Vec3& n = normals[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) {
      return Status(ErrorCode::kInvalidArgument,
                    "MPU: non-finite point or normal at index " + std::to_string(i));
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  auto impl = std::make_unique<Impl>();
  impl->origin = 0.5 * (lo + hi);
  impl->scale = Norm(hi - lo);
  if (!(impl->scale > 0) || !std::isfinite(impl->scale)) {
    return Status(ErrorCode::kInvalidArgument, "MPU: all points coincide");
  }
  // Work in the normalized frame so that max_error means the same on every
  // model (issue "fit": bbox diagonal 1).
  const double inv_scale = 1.0 / impl->scale;
  std::vector<Vec3> np(points.size()), nn(points.size());
  double max_extent = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    np[i] = inv_scale * (points[i] - impl->origin);
    const double len = Norm(normals[i]);
    nn[i] = len > 0 ? (1.0 / len) * normals[i] : Vec3{0, 0, 0};
  }
  for (int a = 0; a < 3; ++a) max_extent = std::max(max_extent, (hi[a] - lo[a]) * inv_scale);
  const KdTree index(np, 16);

  std::vector<Node>& nodes = impl->nodes;
  nodes.push_back(Node{Eigen::Vector3d::Zero(), 0.5 * max_extent * (1.0 + 1e-6), 0, 0, -1, 0, -1});
  std::vector<std::pair<uint32_t, double>> ball;
  std::vector<uint32_t> knn_idx(static_cast<size_t>(options.min_points));
  std::vector<double> knn_d2(static_cast<size_t>(options.min_points));
  std::vector<int32_t> stack = {0};
  const double sqrt3 = std::sqrt(3.0);
  // MpuOptions::progress: a cell at depth d settles 8^-d of the root.
  double settled = 0, reported = 0;
  auto settle = [&](int depth) {
    settled += std::ldexp(1.0, -3 * depth);
    if (options.progress && settled >= reported + 0.01) {
      reported = settled;
      options.progress(std::min(1.0, settled));
    }
  };
  while (!stack.empty()) {
    const int32_t id = stack.back();
    stack.pop_back();
    const Node node = nodes[static_cast<size_t>(id)];
    const Vec3 c{node.center.x(), node.center.y(), node.center.z()};
    const double r0 = options.support_factor * 2.0 * node.half * sqrt3;
    double radius = r0;
    bool may_subdivide = node.depth < options.max_depth;
    // A coarse cell is only counted up to max_fit_points: it is subdivided
    // unfitted, and collecting its whole ball was most of the build time.
    const double r02 = r0 * r0;
    const bool complete = may_subdivide
                              ? index.RadiusLimited(c, r02, options.max_fit_points, &ball)
                              : (index.Radius(c, r02, &ball), true);
    const bool skip_fit = !complete;
    if (complete && ball.size() < options.min_subdivide_points) may_subdivide = false;
    if (ball.size() < static_cast<size_t>(options.min_points)) {
      // Grow in steps of growth_step * R0 until N_min points are inside; the
      // k-th neighbour distance gives the number of steps directly.
      index.Knn(c, knn_idx.size(), knn_idx.data(), knn_d2.data());
      const double need = std::sqrt(knn_d2.back());
      const double step = options.growth_step * r0;
      double steps = std::ceil((need - r0) / step);
      radius = r0 + std::max(1.0, steps) * step;
      if (radius <= need) radius += step;
      index.Radius(c, radius * radius, &ball);
      may_subdivide = false;
    }
    CellFitInput in;
    in.points = np;
    in.normals = nn;
    in.index = &index;
    in.center = node.center;
    in.half_size = node.half;
    in.radius = radius;
    in.ball = &ball;
    curvature_internal::CellFit fit;
    if (!skip_fit) fit = FitCell(in);
    bool accept = !skip_fit && (!may_subdivide || fit.error <= options.max_error);
    if (!accept) {
      // Keep only children whose own ball holds a point (a child outside the
      // data would fit noise from far away).
      Node children[8];
      int count = 0;
      const double child_half = 0.5 * node.half;
      const double child_r0 = options.support_factor * 2.0 * child_half * sqrt3;
      for (int k = 0; k < 8; ++k) {
        Eigen::Vector3d cc = node.center;
        for (int a = 0; a < 3; ++a) cc(a) += ((k >> a) & 1) ? child_half : -child_half;
        uint32_t nearest;
        double d2;
        index.Knn({cc.x(), cc.y(), cc.z()}, 1, &nearest, &d2);
        if (d2 < child_r0 * child_r0) {
          children[count++] = Node{cc, child_half, 0, node.depth + 1, -1, 0, -1};
        } else {
          settle(node.depth + 1);
        }
      }
      if (count == 0) {
        if (skip_fit) {
          index.Radius(c, radius * radius, &ball);
          fit = FitCell(in);
        }
        accept = true;
      } else {
        if (nodes.size() + static_cast<size_t>(count) > options.max_cells) {
          return Status(ErrorCode::kLimitExceeded,
                        "MPU: octree needs more than max_cells = " +
                            std::to_string(options.max_cells) + " cells");
        }
        const int32_t first = static_cast<int32_t>(nodes.size());
        nodes[static_cast<size_t>(id)].first_child = first;
        nodes[static_cast<size_t>(id)].child_count = count;
        for (int k = 0; k < count; ++k) {
          nodes.push_back(children[k]);
          stack.push_back(first + k);
        }
      }
    }
    if (accept) {
      nodes[static_cast<size_t>(id)].leaf = static_cast<int32_t>(impl->leaves.size());
      nodes[static_cast<size_t>(id)].bound = radius;
      impl->leaves.push_back(Leaf{fit.quadric, radius});
      settle(node.depth);
    }
  }
  // Children come after their parent, so one reverse pass finalizes bounds.
  for (size_t i = nodes.size(); i-- > 0;) {
    Node& n = nodes[i];
    if (n.leaf >= 0) continue;
    double bound = 0;
    for (int32_t k = 0; k < n.child_count; ++k) {
      const Node& ch = nodes[static_cast<size_t>(n.first_child + k)];
      bound = std::max(bound, (ch.center - n.center).norm() + ch.bound);
    }
    n.bound = bound;
  }
  return MpuImplicit(std::move(impl));
}

Result<MpuImplicit> MpuImplicit::Build(std::span<const Vec3> points,
                                       std::span<const Vec3> normals,
                                       const MpuOptions& options) {
  return GuardApi("MpuImplicit::Build", [&] { return BuildUnguarded(points, normals, options); });
}

ImplicitJet MpuImplicit::Evaluate(const Vec3& x_in) const {
  const Impl& m = *impl_;
  const double inv_scale = 1.0 / m.scale;
  const Eigen::Vector3d x = ToEigen(inv_scale * (x_in - m.origin));
  double s = 0, w = 0;
  Eigen::Vector3d gs = Eigen::Vector3d::Zero(), gw = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hs = Eigen::Matrix3d::Zero(), hw = Eigen::Matrix3d::Zero();
  int32_t stack[8 * (kMaxSupportedDepth + 1)];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = m.nodes[static_cast<size_t>(stack[--top])];
    const Eigen::Vector3d d = x - node.center;
    if (d.squaredNorm() >= node.bound * node.bound) continue;
    if (node.leaf < 0) {
      for (int32_t k = 0; k < node.child_count; ++k) stack[top++] = node.first_child + k;
      continue;
    }
    const Leaf& leaf = m.leaves[static_cast<size_t>(node.leaf)];
    // Weight b(t), t = k r, k = 3 / (2R); gradient and Hessian per §2.6. Inside
    // r < R/3 the weight is 3/4 - k^2 r^2, whose Hessian is -2k^2 I with no
    // division by r (which may be 0 there).
    const double k = 1.5 / leaf.radius;
    const double r = d.norm();
    const double t = k * r;
    double phi;
    Eigen::Vector3d gphi;
    Eigen::Matrix3d hphi;
    if (t < 0.5) {
      phi = 0.75 - t * t;
      gphi = -2.0 * k * k * d;
      hphi = -2.0 * k * k * Eigen::Matrix3d::Identity();
    } else {
      phi = BSpline(t);
      const Eigen::Vector3d u = d / r;
      const double db = -(1.5 - t);  // b'(t)
      const double ddb = 1.0;         // b''(t)
      gphi = k * db * u;
      const Eigen::Matrix3d uu = u * u.transpose();
      hphi = k * k * ddb * uu + (k * db / r) * (Eigen::Matrix3d::Identity() - uu);
    }
    const double q = leaf.q.Value(x);
    const Eigen::Vector3d gq = leaf.q.Gradient(x);
    const Eigen::Matrix3d hq = 2.0 * leaf.q.a;
    s += phi * q;
    w += phi;
    gs += q * gphi + phi * gq;
    gw += gphi;
    hs += q * hphi + gphi * gq.transpose() + gq * gphi.transpose() + phi * hq;
    hw += hphi;
  }
  ImplicitJet jet;
  if (!(w > 0)) {
    jet.value = 1e30;
    return jet;
  }
  const double f = s / w;
  const Eigen::Vector3d gf = (gs - f * gw) / w;
  const Eigen::Matrix3d hf = (hs - f * hw - gf * gw.transpose() - gw * gf.transpose()) / w;
  // Back to input units: f scales with length, grad f is unitless, H ~ 1/length.
  jet.value = f * m.scale;
  jet.gradient = {gf.x(), gf.y(), gf.z()};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) jet.hessian[3 * r + c] = hf(r, c) * inv_scale;
  }
  return jet;
}

std::vector<PrincipalCurvatures> CurvaturesOf(const MpuImplicit& mpu,
                                              std::span<const Vec3> points, int threads_wanted,
                                              const std::function<void(double)>& progress) {
  std::vector<PrincipalCurvatures> out(points.size());
  // `report`: this range is the calling thread's; every range is the same
  // size, so its fraction done stands for all.
  auto work = [&](size_t begin, size_t end, bool report) {
    const size_t step = std::max<size_t>(1, (end - begin) / 100);
    for (size_t i = begin; i < end; ++i) {
      const ImplicitJet jet = mpu.Evaluate(points[i]);
      Result<PrincipalCurvatures> k = CurvaturesFromJet(jet.gradient, jet.hessian);
      if (k.ok()) out[i] = *k;  // else (0, 0), as documented
      if (report && progress && (i - begin + 1) % step == 0)
        progress(double(i - begin + 1) / double(end - begin));
    }
  };
  const size_t threads = std::min<size_t>(static_cast<size_t>(std::clamp(threads_wanted, 1, 256)),
                                          std::max<size_t>(1, points.size() / 4096));
  if (threads <= 1) {
    work(0, points.size(), true);
    return out;
  }
  // Each point is independent and Evaluate is const: plain static split.
  const size_t chunk = (points.size() + threads - 1) / threads;
  // RunParts runs part 0 on the calling thread: that one reports progress.
  RunParts(static_cast<int>(threads), [&](int t) {
    work(std::min(points.size(), size_t(t) * chunk), std::min(points.size(), size_t(t + 1) * chunk),
         t == 0);
  });
  return out;
}

namespace {

Result<std::vector<PrincipalCurvatures>> EstimateCurvaturesUnguarded(std::span<const Vec3> points,
                                                            std::span<const Vec3> normals,
                                                            const MpuOptions& options) {
  if (options.threads < 1 || options.threads > 256) {
    return Status(ErrorCode::kInvalidArgument, "MPU: threads must be in 1..256");
  }
  CSRBF_ASSIGN_OR_RETURN(MpuImplicit mpu, MpuImplicit::Build(points, normals, options));
  return CurvaturesOf(mpu, points, options.threads);
}

}  // namespace

Result<std::vector<PrincipalCurvatures>> EstimateCurvatures(std::span<const Vec3> points,
                                                            std::span<const Vec3> normals,
                                                            const MpuOptions& options) {
  return GuardApi("EstimateCurvatures", [&] { return EstimateCurvaturesUnguarded(points, normals, options); });
}

}  // namespace csrbf

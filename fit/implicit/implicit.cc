// Evaluator of f, grad f and the Hessian of f over a uniform grid (spec §5).
//
// Why a grid and not a kd-tree: the support radius is one global sigma, so a
// grid of cell edge >= sigma answers "every center within sigma" by scanning at
// most 3 x 3 x 3 cells, with no recursion and no dependency the decoder-only
// library would have to carry. Centers are copied into cell order with their
// coefficient so a query reads contiguous memory.
#include "csrbf/implicit.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "csrbf/kernel.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"
#include "format/cell_grid.h"
#include "format/parallel.h"

namespace csrbf {
namespace {

bool Finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Result<Implicit> Implicit::Create(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                  std::vector<float> lambda) {
  return GuardApi("Implicit::Create", [&] {
    std::vector<double> wide(lambda.begin(), lambda.end());  // exact widening
    return Build(kernel, sigma, std::move(centers), std::move(wide));
  });
}

Result<Implicit> Implicit::Create(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                  std::vector<double> lambda) {
  return GuardApi("Implicit::Create",
                  [&] { return Build(kernel, sigma, std::move(centers), std::move(lambda)); });
}

Result<Implicit> Implicit::Build(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                 std::vector<double> lambda) {
  if (!KernelIsValid(kernel)) {
    return Status(ErrorCode::kInvalidArgument,
                  "Implicit: unknown kernel " + std::to_string(static_cast<int>(kernel)));
  }
  if (!(std::isfinite(sigma) && sigma > 0.0)) {
    return Status(ErrorCode::kInvalidArgument, "Implicit: sigma must be finite and > 0");
  }
  if (centers.size() != lambda.size()) {
    return Status(ErrorCode::kInvalidArgument,
                  "Implicit: " + std::to_string(centers.size()) + " centers but " +
                      std::to_string(lambda.size()) + " coefficients");
  }
  if (centers.size() > 2 * static_cast<size_t>(kSpecMaxPoints)) {
    return Status(ErrorCode::kLimitExceeded,
                  "Implicit: " + std::to_string(centers.size()) + " centers exceed 2^25");
  }
  for (size_t j = 0; j < centers.size(); ++j) {
    if (!Finite(centers[j]) || !std::isfinite(lambda[j])) {
      return Status(ErrorCode::kInvalidArgument,
                    "Implicit: center or coefficient " + std::to_string(j) + " is not finite");
    }
  }

  Implicit f;
  f.kernel_ = kernel;
  f.sigma_ = sigma;
  f.centers_ = std::move(centers);
  f.lambda_ = std::move(lambda);
  const size_t m = f.centers_.size();

  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  if (m > 0) {
    lo = hi = f.centers_[0];
    for (const Vec3& c : f.centers_) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(hi[a] - lo[a])) {
      return Status(ErrorCode::kInvalidArgument,
                    "Implicit: the centers span more than the largest double on one axis");
    }
  }
  // Cells of edge >= sigma (grown when the box would need more than
  // max(4 M, 4096) of them), so a query scans at most 3 x 3 x 3 cells.
  const double cell = CellGrid::SupportCell(sigma, lo, hi, m);
  f.grid_ = std::make_shared<const CellGrid>(f.centers_, cell, std::max<uint64_t>(4 * m, 4096));
  f.packed_.resize(m);
  for (size_t q = 0; q < m; ++q) {
    const uint32_t j = f.grid_->order()[q];
    const Vec3& c = f.centers_[j];
    f.packed_[q] = {c.x, c.y, c.z, f.lambda_[j]};
  }
  return f;
}

bool Implicit::AxisRange(double v, int axis, int64_t* lo, int64_t* hi) const {
  const double origin = grid_->origin()[axis], last = static_cast<double>(grid_->dims(axis) - 1);
  const double a = std::floor((v - sigma_ - origin) / grid_->cell());
  const double b = std::floor((v + sigma_ - origin) / grid_->cell());
  if (b < 0.0 || a > last) return false;
  *lo = static_cast<int64_t>(std::max(a, 0.0));
  *hi = static_cast<int64_t>(std::min(b, last));
  return true;
}

template <typename Visit>
uint64_t Implicit::ForEachNear(const Vec3& x, Visit&& visit) const {
  if (packed_.empty()) return 0;
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    if (!AxisRange(x[a], a, &lo[a], &hi[a])) return 0;
  }
  const double s2 = sigma_ * sigma_;
  uint64_t tested = 0;
  for (int64_t k = lo[2]; k <= hi[2]; ++k) {
    for (int64_t j = lo[1]; j <= hi[1]; ++j) {
      uint32_t begin = 0, end = 0;
      grid_->Row(lo[0], hi[0], j, k, &begin, &end);
      tested += end - begin;
      for (uint32_t q = begin; q < end; ++q) {
        const Packed& p = packed_[q];
        const Vec3 d{x.x - p.x, x.y - p.y, x.z - p.z};
        const double d2 = Dot(d, d);
        if (d2 < s2) visit(p, d, d2);
      }
    }
  }
  return tested;
}

double Implicit::Value(const Vec3& x, uint64_t* center_tests, uint32_t* coverage) const {
  if (coverage) *coverage = 0;
  if (!Finite(x)) return std::numeric_limits<double>::quiet_NaN();
  double f = 0.0;
  uint32_t covering = 0;  // at most 2^25 centers (Build)
  const uint64_t tested = ForEachNear(x, [&](const Packed& p, const Vec3&, double d2) {
    f += p.lambda * KernelValue(kernel_, std::sqrt(d2) / sigma_);
    ++covering;
  });
  if (center_tests) *center_tests += tested;
  if (coverage) *coverage = covering;
  return f;
}

double Implicit::ValueAndSupportWeight(const Vec3& x, double* support_weight,
                                       uint64_t* center_tests) const {
  *support_weight = 0;
  if (!Finite(x)) return std::numeric_limits<double>::quiet_NaN();
  double f = 0.0, w = 0.0;
  const uint64_t tested = ForEachNear(x, [&](const Packed& p, const Vec3&, double d2) {
    const double phi = KernelValue(kernel_, std::sqrt(d2) / sigma_);
    f += p.lambda * phi;
    w += phi;
  });
  if (center_tests) *center_tests += tested;
  *support_weight = w / KernelValue(kernel_, 0.0);
  return f;
}

double Implicit::ValueAndGradient(const Vec3& x, Vec3* grad, uint64_t* center_tests,
                                  uint32_t* coverage) const {
  if (coverage) *coverage = 0;
  if (!Finite(x)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    *grad = {nan, nan, nan};
    return nan;
  }
  double f = 0.0;
  Vec3 g{0, 0, 0};
  uint32_t covering = 0;
  const uint64_t tested = ForEachNear(x, [&](const Packed& p, const Vec3& d, double d2) {
    const double r = std::sqrt(d2) / sigma_;
    double phi, psi;
    KernelValueAndPsi(kernel_, r, &phi, &psi);
    f += p.lambda * phi;
    const double w = p.lambda * psi;
    g = g + w * d;
    ++covering;
  });
  if (center_tests) *center_tests += tested;
  if (coverage) *coverage = covering;
  const double inv_s2 = 1.0 / (sigma_ * sigma_);
  // A sigma whose square underflows has no center in reach: keep grad 0
  // instead of 0 * inf.
  *grad = (g.x == 0 && g.y == 0 && g.z == 0) ? g : inv_s2 * g;
  return f;
}

double Implicit::ValueGradientHessian(const Vec3& x, Vec3* grad, Mat3* hessian) const {
  Mat3 h{};
  if (!Finite(x)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    *grad = {nan, nan, nan};
    for (auto& row : h) row.fill(nan);
    *hessian = h;
    return nan;
  }
  double f = 0.0;
  Vec3 g{0, 0, 0};
  ForEachNear(x, [&](const Packed& p, const Vec3& d, double d2) {
    const double dist = std::sqrt(d2);
    const double r = dist / sigma_;
    double phi, psi;
    KernelValueAndPsi(kernel_, r, &phi, &psi);
    f += p.lambda * phi;
    g = g + (p.lambda * psi) * d;
    // H_j = (1/sigma^2)[psi I + (phi'' - psi) u u^T]; the 1/sigma^2 is applied
    // once at the end. At r = 0, u is undefined but phi'' - psi = 0 (C2..C6).
    const double radial = KernelSecondDerivative(kernel_, r) - psi;
    const double diag = p.lambda * psi;
    double uu_w = 0.0;
    if (dist > 0.0) uu_w = p.lambda * radial / d2;
    // Upper triangle only; mirrored below so H is exactly symmetric.
    const std::array<double, 3> u{d.x, d.y, d.z};  // indexed like h
    for (size_t a = 0; a < 3; ++a) {
      h[a][a] += diag;
      for (size_t b = a; b < 3; ++b) h[a][b] += uu_w * u[a] * u[b];
    }
  });
  const double inv_s2 = 1.0 / (sigma_ * sigma_);
  // A sigma whose square underflows has no center in reach: keep grad and
  // Hessian 0 instead of 0 * inf.
  *grad = (g.x == 0 && g.y == 0 && g.z == 0) ? g : inv_s2 * g;
  for (size_t a = 0; a < 3; ++a) {
    for (size_t b = a; b < 3; ++b) {
      if (h[a][b] != 0) h[a][b] *= inv_s2;
      h[b][a] = h[a][b];
    }
  }
  *hessian = h;
  return f;
}

size_t Implicit::CountCentersInSupport(const Vec3& x, uint64_t* center_tests) const {
  if (!Finite(x)) return 0;
  size_t count = 0;
  const uint64_t tested = ForEachNear(x, [&](const Packed&, const Vec3&, double) { ++count; });
  if (center_tests) *center_tests += tested;
  return count;
}

double Implicit::NearestCenterDistance(const Vec3& x, uint64_t* work) const {
  if (!Finite(x)) return std::numeric_limits<double>::quiet_NaN();
  uint32_t rank = 0;
  const double best2 = grid_ ? grid_->NearestSquared(
                                   x,
                                   [&](uint32_t q) {
                                     const Packed& p = packed_[q];
                                     const Vec3 d{x.x - p.x, x.y - p.y, x.z - p.z};
                                     return Dot(d, d);
                                   },
                                   &rank, work)
                             : std::numeric_limits<double>::infinity();
  return std::sqrt(best2);
}

Status Implicit::EvaluateMany(std::span<const Vec3> points, std::span<double> values,
                              std::span<Vec3> gradients, int threads,
                              uint64_t max_center_tests, uint64_t* center_tests) const {
  return EvaluateMany(points, values, gradients, {}, threads, max_center_tests, center_tests);
}

Status Implicit::EvaluateMany(std::span<const Vec3> points, std::span<double> values,
                              std::span<Vec3> gradients, std::span<uint32_t> coverage,
                              int threads, uint64_t max_center_tests,
                              uint64_t* center_tests) const {
  if (values.size() != points.size() || (!gradients.empty() && gradients.size() != points.size()) ||
      (!coverage.empty() && coverage.size() != points.size())) {
    return Status(ErrorCode::kInvalidArgument, "EvaluateMany: output sizes differ from input");
  }
  // Work shared by all threads. A thread stops once the total passes the
  // limit; the thread whose addition passes it sees that, so the outcome
  // (OK or kLimitExceeded) depends only on the total work, never on the
  // thread count or timing.
  std::atomic<uint64_t> used{0};
  std::atomic<bool> over{false};
  const uint64_t limit = max_center_tests ? max_center_tests : ~uint64_t{0};
  auto run = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      uint64_t tests = 0;
      uint32_t* covered = coverage.empty() ? nullptr : &coverage[i];
      if (gradients.empty()) {
        values[i] = Value(points[i], &tests, covered);
      } else {
        values[i] = ValueAndGradient(points[i], &gradients[i], &tests, covered);
      }
      if (used.fetch_add(tests, std::memory_order_relaxed) + tests > limit) {
        over.store(true, std::memory_order_relaxed);
        return;
      }
      if (over.load(std::memory_order_relaxed)) return;
    }
  };
  const size_t n = points.size();
  const int t = (threads <= 1 || n < 1024) ? 1 : std::min(threads, 64);
  CSRBF_RETURN_IF_ERROR(GuardApi("Implicit::EvaluateMany", [&] {
    RunParts(t, [&](int k) {
      run(n * static_cast<size_t>(k) / static_cast<size_t>(t),
          n * static_cast<size_t>(k + 1) / static_cast<size_t>(t));
    });
    return Status::Ok();
  }));
  if (center_tests) *center_tests += used.load();
  if (over.load()) {
    return Status(ErrorCode::kLimitExceeded,
                  "evaluation: more than " + std::to_string(max_center_tests) +
                      " center tests for " + std::to_string(n) +
                      " points (a query near the centers tests up to all " +
                      std::to_string(packed_.size()) +
                      " of them when sigma spans the model); raise the limit to evaluate this file");
  }
  return Status::Ok();
}

}  // namespace csrbf

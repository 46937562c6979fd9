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
  f.origin_ = lo;
  // Cell edge: sigma, grown until the grid fits the cell budget (degenerate
  // inputs: a few centers spread over a huge box). The spans are finite, so
  // every count is finite or +inf, never NaN, and the loop ends once the cell
  // reaches span / 15 (at most 16 cells per axis, 4,096 in all): after at most
  // about 6,500 steps even from the smallest sigma, and with a finite cell,
  // since span / 15 is far below the largest double. (A subnormal cell of a
  // few units in the last place rounds a 1.25 step back to itself; it then
  // grows by one unit.)
  const double budget = std::max<double>(4.0 * static_cast<double>(m), 4096.0);
  double cell = sigma;
  double dims[3];
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) {
      dims[a] = std::floor((hi[a] - lo[a]) / cell) + 1.0;
      total *= dims[a];
    }
    if (total <= budget) break;
    const double grown = cell * 1.25;
    cell = grown > cell ? grown : std::nextafter(cell, std::numeric_limits<double>::infinity());
  }
  f.cell_ = cell;
  f.nx_ = static_cast<int>(dims[0]);
  f.ny_ = static_cast<int>(dims[1]);
  f.nz_ = static_cast<int>(dims[2]);
  const size_t cells = static_cast<size_t>(f.nx_) * f.ny_ * f.nz_;

  auto cell_of = [&f](const Vec3& c) {
    int idx[3];
    const int n[3] = {f.nx_, f.ny_, f.nz_};
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor((c[a] - f.origin_[a]) / f.cell_);
      idx[a] = static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n[a] - 1)));
    }
    return (static_cast<size_t>(idx[2]) * f.ny_ + idx[1]) * f.nx_ + idx[0];
  };
  // Counting sort of the centers by cell: stable, so the order within a cell
  // is the input order (part of the reproducibility contract).
  std::vector<uint32_t> cell_index(m);
  f.cell_start_.assign(cells + 1, 0);
  for (size_t j = 0; j < m; ++j) {
    cell_index[j] = static_cast<uint32_t>(cell_of(f.centers_[j]));
    ++f.cell_start_[cell_index[j] + 1];
  }
  for (size_t c = 0; c < cells; ++c) f.cell_start_[c + 1] += f.cell_start_[c];
  f.packed_.resize(m);
  std::vector<uint32_t> fill(f.cell_start_.begin(), f.cell_start_.end() - 1);
  for (size_t j = 0; j < m; ++j) {
    const Vec3& c = f.centers_[j];
    f.packed_[fill[cell_index[j]]++] = {c.x, c.y, c.z, f.lambda_[j]};
  }
  return f;
}

bool Implicit::AxisRange(double v, double origin, int cells, double reach, int* lo,
                         int* hi) const {
  const double a = std::floor((v - reach - origin) / cell_);
  const double b = std::floor((v + reach - origin) / cell_);
  if (b < 0.0 || a > static_cast<double>(cells - 1)) return false;
  *lo = static_cast<int>(std::max(a, 0.0));
  *hi = static_cast<int>(std::min(b, static_cast<double>(cells - 1)));
  return true;
}

template <typename Visit>
uint64_t Implicit::ForEachNear(const Vec3& x, Visit&& visit) const {
  if (packed_.empty()) return 0;
  int i0, i1, j0, j1, k0, k1;
  if (!AxisRange(x.x, origin_.x, nx_, sigma_, &i0, &i1) ||
      !AxisRange(x.y, origin_.y, ny_, sigma_, &j0, &j1) ||
      !AxisRange(x.z, origin_.z, nz_, sigma_, &k0, &k1)) {
    return 0;
  }
  const double s2 = sigma_ * sigma_;
  uint64_t tested = 0;
  for (int k = k0; k <= k1; ++k) {
    for (int j = j0; j <= j1; ++j) {
      const size_t row = (static_cast<size_t>(k) * ny_ + j) * nx_;
      const uint32_t begin = cell_start_[row + i0];
      const uint32_t end = cell_start_[row + i1 + 1];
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
    for (int a = 0; a < 3; ++a) {
      h[a][a] += diag;
      for (int b = a; b < 3; ++b) h[a][b] += uu_w * d[a] * d[b];
    }
  });
  const double inv_s2 = 1.0 / (sigma_ * sigma_);
  // A sigma whose square underflows has no center in reach: keep grad and
  // Hessian 0 instead of 0 * inf.
  *grad = (g.x == 0 && g.y == 0 && g.z == 0) ? g : inv_s2 * g;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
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
  if (packed_.empty()) return std::numeric_limits<double>::infinity();
  const int n[3] = {nx_, ny_, nz_};
  int base[3];
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor((x[a] - origin_[a]) / cell_);
    base[a] = static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n[a] - 1)));
  }
  const int max_ring = std::max({nx_, ny_, nz_});
  double best2 = std::numeric_limits<double>::infinity();
  uint64_t visited = 0;
  auto scan_cell = [&](int i, int j, int k) {
    const size_t c = (static_cast<size_t>(k) * ny_ + j) * nx_ + i;
    visited += 1 + (cell_start_[c + 1] - cell_start_[c]);
    for (uint32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
      const Packed& p = packed_[q];
      const Vec3 d{x.x - p.x, x.y - p.y, x.z - p.z};
      best2 = std::min(best2, Dot(d, d));
    }
  };
  for (int ring = 0; ring <= max_ring; ++ring) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(base[a] - ring, 0);
      hi[a] = std::min(base[a] + ring, n[a] - 1);
    }
    // Only the cells at Chebyshev distance `ring` (the shell of the box), as
    // its two z faces, then its two y faces without their z edges, then its
    // two x faces without either: no loop runs over cells seen in an
    // earlier ring, so a query costs at most one visit per cell and per
    // center in all, whatever the grid's shape.
    auto faces = [&](int a, auto&& visit) {
      if (base[a] - ring >= 0) visit(base[a] - ring);
      if (ring > 0 && base[a] + ring < n[a]) visit(base[a] + ring);
    };
    const int k_in0 = std::max(lo[2], base[2] - ring + 1), k_in1 = std::min(hi[2], base[2] + ring - 1);
    const int j_in0 = std::max(lo[1], base[1] - ring + 1), j_in1 = std::min(hi[1], base[1] + ring - 1);
    faces(2, [&](int k) {
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) scan_cell(i, j, k);
    });
    auto has_face = [&](int a) { return base[a] - ring >= 0 || (ring > 0 && base[a] + ring < n[a]); };
    if (has_face(1)) {
      for (int k = k_in0; k <= k_in1; ++k) {
        faces(1, [&](int j) {
          for (int i = lo[0]; i <= hi[0]; ++i) scan_cell(i, j, k);
        });
      }
    }
    if (has_face(0)) {
      for (int k = k_in0; k <= k_in1; ++k)
        for (int j = j_in0; j <= j_in1; ++j) faces(0, [&](int i) { scan_cell(i, j, k); });
    }
    // Every unvisited cell lies beyond one face of the visited box; the
    // nearest such face bounds the distance of everything not yet seen.
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (base[a] - ring > 0) {
        const double face = origin_[a] + (base[a] - ring) * cell_;
        bound = std::min(bound, std::max(0.0, x[a] - face));
      }
      if (base[a] + ring < n[a] - 1) {
        const double face = origin_[a] + (base[a] + ring + 1) * cell_;
        bound = std::min(bound, std::max(0.0, face - x[a]));
      }
    }
    if (best2 <= bound * bound) break;
  }
  if (work) *work += visited;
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

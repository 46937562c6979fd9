// The decoded implicit function (paper eq. 4, spec §5):
//
//   f(x) = sum_j lambda_j * phi(|x - c_j| / sigma)
//
// evaluated, with its gradient and Hessian, through a uniform grid over the
// centers, so that a query touches only the centers within sigma of x. This is
// decoder-side code (module csrbf_implicit): no Eigen, no nanoflann.
//
// Units: the Implicit is in whatever units its centers and sigma are (a
// decoded file is in model units). Coefficients are kept as binary64; a file's
// float32 lambda converts exactly.
//
// Reproducibility: for a given Implicit, a query's result depends only on the
// query point (the summation order is the grid's fixed cell-major order, then
// center index within the cell). Two Implicits built from the same inputs give
// bit-identical results, which is what makes the encoder's function the
// decoder's function.
//
// Thread-safety: an Implicit is immutable after Create; every const method may
// be called concurrently from any number of threads.
//
// Memory: about 52 bytes per center plus 4 bytes per grid cell; the grid has at
// most max(4 * M, 4096) cells (the cell edge grows beyond sigma when the
// centers' bounding box would need more).
//
// Outside the union of the supports: each center c_j contributes only where
// |x - c_j| < sigma (the open ball of radius sigma, its "support"). Where no
// center is that near, f(x) = 0 and grad f(x) = 0 exactly, the same values
// as on the surface, yet x is neither on it, inside nor outside: the file
// says nothing there (far outside the model, deep inside a part thicker than
// about 2 sigma, across a hole of the scan). The sign convention (f < 0
// inside, f > 0 outside) holds only where x is covered. A query's
// "coverage" (the optional `coverage` outputs below, CountCentersInSupport)
// is the number of centers whose support contains x: 0 says x is outside
// the union, where f = 0 carries no information; >= 1 says f is the fitted
// function there (which can still be 0 by chance, on the surface or not).
// Coverage comes from the same grid lookup as f, at no extra center tests;
// it is 0 for a non-finite x.
//
// Support weight: W(x) = sum_j phi(|x - c_j| / sigma) / phi(0), the
// kernel-weighted count of the centers near x (each center counts 1 at its
// own position, less with distance, 0 beyond sigma). On the surface of a
// file the encoder wrote, W is a few or more (every point has several
// centers close by); it falls to 0 towards the edge of the union of the
// supports, where f fades to 0 and its sign is set by the last few centers'
// tails rather than by the data. ExtractMesh (mesh.h) takes a grid point
// with W below MeshOptions::min_support_weight as outside the union and
// leaves the mesh open there.
//
// Work: a query tests the centers of the grid cells within sigma of it, its
// "center tests": a few times the centers in its support, and all M when
// sigma spans the centers (a file chooses sigma). Callers that must bound
// what a file can make them do count the tests (the optional `center_tests`
// arguments add to a counter) or give EvaluateMany a limit.
#ifndef CSRBF_IMPLICIT_H_
#define CSRBF_IMPLICIT_H_

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

class CellGrid;  // format/cell_grid.h (internal)

// The default work limit per query for callers that evaluate a file's
// function at points of their own (csrbf-dec --eval, csrbf-info --psnr):
// EvaluateMany's max_center_tests = this times the number of points. Near
// the surface a query of the models of ../shared/data tests a few hundred
// centers at the encoder's default beta (BENCHMARKS.md, "Work limits");
// a file whose sigma spans the model makes every query test all 2N.
inline constexpr uint64_t kDefaultCenterTestsPerQuery = uint64_t{1} << 14;

// A symmetric 3x3 matrix as rows: m[r][c].
using Mat3 = std::array<std::array<double, 3>, 3>;

class Implicit {
 public:
  // Takes ownership of the centers and coefficients (one per center).
  // kInvalidArgument when: the kernel is not one of the four; sigma is not
  // finite and > 0; the sizes differ; a center or coefficient is not finite;
  // the centers' coordinates on one axis differ by more than the largest
  // double (a decoded file's stay below 2^67, spec §4.3).
  // kLimitExceeded: more than 2 * kSpecMaxPoints centers. An empty center
  // set is allowed (f = 0 everywhere).
  static Result<Implicit> Create(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                 std::vector<float> lambda);
  // The same with binary64 coefficients (the encoder's solution before it
  // rounds to float32; used to measure what that rounding costs).
  static Result<Implicit> Create(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                 std::vector<double> lambda);

  Implicit(Implicit&&) = default;
  Implicit& operator=(Implicit&&) = default;
  Implicit(const Implicit&) = default;
  Implicit& operator=(const Implicit&) = default;

  // f(x). Non-finite x gives NaN. Adds the query's center tests to
  // *center_tests when it is not null, and writes its coverage (the number
  // of centers with |x - c| < sigma, 0 outside the union of the supports) to
  // *coverage when that is not null.
  double Value(const Vec3& x, uint64_t* center_tests = nullptr,
               uint32_t* coverage = nullptr) const;
  // f(x) and grad f(x) (written to *grad, which must not be null).
  double ValueAndGradient(const Vec3& x, Vec3* grad, uint64_t* center_tests = nullptr,
                          uint32_t* coverage = nullptr) const;
  // f(x) and x's support weight W(x) (see the top of this file; 0 outside
  // the union of the supports) in one pass over the centers near x: the
  // value is bit-identical to Value(x). Non-finite x gives NaN and W = 0.
  double ValueAndSupportWeight(const Vec3& x, double* support_weight,
                               uint64_t* center_tests = nullptr) const;
  // f, grad f and the Hessian of f. For kernel C0 the Hessian is a
  // distribution at the centers and the value returned there uses phi'' = 2
  // and psi(0) = 0 (see kernel.h).
  double ValueGradientHessian(const Vec3& x, Vec3* grad, Mat3* hessian) const;

  // Number of centers with |x - c| < sigma (those that contribute to f(x)):
  // x's coverage, 0 outside the union of the supports and for non-finite x.
  // Adds the centers it tested to *center_tests when that is not null.
  size_t CountCentersInSupport(const Vec3& x, uint64_t* center_tests = nullptr) const;
  // Distance from x to the nearest center (any distance, not only < sigma);
  // +infinity when there are no centers, NaN for non-finite x. Searches
  // rings of grid cells outwards, so it costs at most one visit per grid
  // cell and per center; adds the cells and centers it visited to *work
  // when that is not null.
  double NearestCenterDistance(const Vec3& x, uint64_t* work = nullptr) const;

  // Batch evaluation: values[i] = f(points[i]) and, when `gradients` is not
  // empty, gradients[i] = grad f(points[i]). Sizes must match (else
  // kInvalidArgument). `threads` > 1 splits the batch over that many threads
  // (the values do not depend on it). `max_center_tests` > 0 bounds the work:
  // kLimitExceeded, with the outputs partly written, when the batch needs
  // more center tests than that in all (the outcome depends only on the
  // total, not on the threads). The tests spent are added to *center_tests
  // when it is not null. kOutOfMemory if the system runs out of memory.
  Status EvaluateMany(std::span<const Vec3> points, std::span<double> values,
                      std::span<Vec3> gradients = {}, int threads = 1,
                      uint64_t max_center_tests = 0, uint64_t* center_tests = nullptr) const;
  // The same, and coverage[i] = the coverage of points[i] (see the top of
  // this file) when `coverage` is not empty (else its size must match too).
  // Found in the same pass as values[i], so it costs no center test more and
  // obeys the same limit; deterministic like the values.
  Status EvaluateMany(std::span<const Vec3> points, std::span<double> values,
                      std::span<Vec3> gradients, std::span<uint32_t> coverage, int threads = 1,
                      uint64_t max_center_tests = 0, uint64_t* center_tests = nullptr) const;

  Kernel kernel() const { return kernel_; }
  double sigma() const { return sigma_; }
  size_t size() const { return centers_.size(); }
  // In the order given to Create.
  std::span<const Vec3> centers() const { return centers_; }
  std::span<const double> lambda() const { return lambda_; }

 private:
  struct Packed {
    double x, y, z, lambda;
  };
  Implicit() = default;
  static Result<Implicit> Build(Kernel kernel, double sigma, std::vector<Vec3> centers,
                                std::vector<double> lambda);
  // Inclusive cell range on one axis covering [v - sigma, v + sigma];
  // false when it misses the grid.
  bool AxisRange(double v, int axis, int64_t* lo, int64_t* hi) const;
  // Calls visit for every center within sigma of x; returns the number of
  // centers tested.
  template <typename Visit>
  uint64_t ForEachNear(const Vec3& x, Visit&& visit) const;

  Kernel kernel_ = Kernel::kC2;
  double sigma_ = 1;
  std::vector<Vec3> centers_;
  std::vector<double> lambda_;
  // The centers' grid (immutable, so copies share it); packed_[q] is the
  // center at rank q of its visiting order.
  std::shared_ptr<const CellGrid> grid_;
  std::vector<Packed> packed_;
};

}  // namespace csrbf

#endif  // CSRBF_IMPLICIT_H_

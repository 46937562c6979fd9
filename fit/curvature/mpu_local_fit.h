// Local approximations of one MPU cell (algorithms.md §2.3) and the error test
// (§2.4). Internal to csrbf_fit_curvature; all lengths are in the normalized
// frame (bbox diagonal 1).
#ifndef CSRBF_FIT_CURVATURE_MPU_LOCAL_FIT_H_
#define CSRBF_FIT_CURVATURE_MPU_LOCAL_FIT_H_

#include <Eigen/Dense>

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "csrbf/vec3.h"
#include "fit/neighbours/kd_tree.h"

namespace csrbf::curvature_internal {

// Q(x) = y^T A y + b^T y + c0 with y = x - center: every local fit is stored
// in this one form so that evaluation has a single code path. The centre is
// the cell centre, so the coefficients stay well scaled.
struct LocalQuadric {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();  // symmetric
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double c0 = 0;

  double Value(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d y = x - center;
    return y.dot(a * y) + b.dot(y) + c0;
  }
  Eigen::Vector3d Gradient(const Eigen::Vector3d& x) const {
    return 2.0 * (a * (x - center)) + b;
  }
};

// Quadratic B-spline b(t) of MPU, support |t| < 3/2, and its derivatives.
inline double BSpline(double t) {
  if (t < 0.5) return 0.75 - t * t;
  if (t < 1.5) return 0.5 * (1.5 - t) * (1.5 - t);
  return 0.0;
}

struct CellFitInput {
  std::span<const Vec3> points;   // normalized
  std::span<const Vec3> normals;  // unit
  const KdTree* index = nullptr;
  Eigen::Vector3d center;
  double half_size = 0;  // half the cell's edge
  double radius = 0;     // support radius R
  // Points within `radius` of `center`, (index, squared distance).
  const std::vector<std::pair<uint32_t, double>>* ball = nullptr;
};

struct CellFit {
  LocalQuadric quadric;
  double error = 0;  // max Taubin distance over the ball's points
};

// Chooses the general quadric when the ball's normals spread over more than
// 90 degrees and auxiliary points are available, the bivariate quadratic
// otherwise; fits it and measures its error.
CellFit FitCell(const CellFitInput& in);

}  // namespace csrbf::curvature_internal

#endif  // CSRBF_FIT_CURVATURE_MPU_LOCAL_FIT_H_

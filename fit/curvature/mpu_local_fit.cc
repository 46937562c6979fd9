// MPU local fits (algorithms.md §2.3) and the Taubin error test (§2.4).
#include "fit/curvature/mpu_local_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace csrbf::curvature_internal {
namespace {

Eigen::Vector3d ToEigen(const Vec3& v) { return {v.x, v.y, v.z}; }

// Number of nearest data points an auxiliary point is checked against (MPU).
constexpr int kAuxNeighbours = 6;

// Solves the normal equations (lower triangle filled). A relative ridge of
// 1e-12 keeps rank-deficient balls (e.g. collinear points) solvable; it moves
// well-posed solutions by far less than the data's precision.
template <int N>
Eigen::Matrix<double, N, 1> SolveNormal(Eigen::Matrix<double, N, N> ata,
                                        const Eigen::Matrix<double, N, 1>& atb) {
  ata.template triangularView<Eigen::StrictlyUpper>() = ata.transpose();
  const double ridge = 1e-12 * std::max(ata.trace(), 1e-300);
  ata.diagonal().array() += ridge;
  return ata.ldlt().solve(atb);
}

// Bivariate quadratic w = h(u, v) in the frame (t1, t2, nbar) at the cell
// centre. The fit runs in coordinates divided by R so that the 6x6 problem is
// well conditioned at every depth.
LocalQuadric FitBivariate(const CellFitInput& in, const Eigen::Vector3d& nbar,
                          std::span<const double> weights) {
  // Any orthonormal completion of nbar works; Duff et al.'s is branch-free.
  const double sign = std::copysign(1.0, nbar.z());
  const double a = -1.0 / (sign + nbar.z());
  const double b = nbar.x() * nbar.y() * a;
  const Eigen::Vector3d t1(1.0 + sign * nbar.x() * nbar.x() * a, sign * b, -sign * nbar.x());
  const Eigen::Vector3d t2(b, sign + nbar.y() * nbar.y() * a, -nbar.y());
  const auto& ball = *in.ball;
  const double inv_r = 1.0 / in.radius;
  // Normal equations of the weighted least-squares problem: 6x6 and fixed
  // size, so no allocation; the coordinates are O(1) after the 1/R scaling.
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (size_t k = 0; k < ball.size(); ++k) {
    const Eigen::Vector3d y = (ToEigen(in.points[ball[k].first]) - in.center) * inv_r;
    const double u = t1.dot(y), v = t2.dot(y), w = nbar.dot(y);
    Eigen::Matrix<double, 6, 1> row;
    row << u * u, 2.0 * u * v, v * v, u, v, 1.0;
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row, weights[k]);
    atb += weights[k] * w * row;
  }
  const Eigen::Matrix<double, 6, 1> h = SolveNormal(ata, atb);
  // Back to unscaled y: h(u, v) = R h'(u / R, v / R).
  const double ca = h(0) * inv_r, cb = h(1) * inv_r, cc = h(2) * inv_r;
  LocalQuadric q;
  q.center = in.center;
  q.a = -(ca * t1 * t1.transpose() + cb * (t1 * t2.transpose() + t2 * t1.transpose()) +
          cc * t2 * t2.transpose());
  q.b = nbar - h(3) * t1 - h(4) * t2;
  q.c0 = -h(5) * in.radius;
  return q;
}

// Auxiliary points (cell corners and centre) whose 6 nearest data points agree
// on the side; target = mean signed projection. Returns (point, target) in
// coordinates relative to the centre and divided by R.
std::vector<std::pair<Eigen::Vector3d, double>> AuxiliaryPoints(const CellFitInput& in) {
  std::vector<std::pair<Eigen::Vector3d, double>> aux;
  const size_t k = std::min<size_t>(kAuxNeighbours, in.points.size());
  uint32_t idx[kAuxNeighbours];
  double d2[kAuxNeighbours];
  for (int corner = 0; corner < 9; ++corner) {
    Eigen::Vector3d q = in.center;
    if (corner < 8) {
      for (int axis = 0; axis < 3; ++axis) {
        q(axis) += ((corner >> axis) & 1) ? in.half_size : -in.half_size;
      }
    }
    const size_t found = in.index->Knn({q.x(), q.y(), q.z()}, k, idx, d2);
    if (found == 0) continue;
    int positive = 0, negative = 0;
    double sum = 0;
    for (size_t j = 0; j < found; ++j) {
      const double proj = (q - ToEigen(in.points[idx[j]])).dot(ToEigen(in.normals[idx[j]]));
      positive += proj > 0;
      negative += proj < 0;
      sum += proj;
    }
    if (positive != 0 && negative != 0) continue;
    aux.emplace_back((q - in.center) / in.radius, sum / static_cast<double>(found) / in.radius);
  }
  return aux;
}

Eigen::Matrix<double, 10, 1> QuadricRow(const Eigen::Vector3d& y) {
  Eigen::Matrix<double, 10, 1> row;
  row << y(0) * y(0), y(1) * y(1), y(2) * y(2), 2.0 * y(0) * y(1), 2.0 * y(0) * y(2),
      2.0 * y(1) * y(2), y(0), y(1), y(2), 1.0;
  return row;
}

// General quadric: weighted residuals at the data points plus the auxiliary
// targets, which keep the trivial Q = 0 out (MPU §2.3 (a)).
LocalQuadric FitGeneral(const CellFitInput& in, std::span<const double> weights,
                        double weight_sum,
                        const std::vector<std::pair<Eigen::Vector3d, double>>& aux) {
  const auto& ball = *in.ball;
  const double inv_r = 1.0 / in.radius;
  Eigen::Matrix<double, 10, 10> ata = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 10, 1> atb = Eigen::Matrix<double, 10, 1>::Zero();
  for (size_t k = 0; k < ball.size(); ++k) {
    const Eigen::Vector3d y = (ToEigen(in.points[ball[k].first]) - in.center) * inv_r;
    ata.selfadjointView<Eigen::Lower>().rankUpdate(QuadricRow(y), weights[k] / weight_sum);
  }
  const double w_aux = 1.0 / static_cast<double>(aux.size());
  for (const auto& [q, target] : aux) {
    const Eigen::Matrix<double, 10, 1> row = QuadricRow(q);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row, w_aux);
    atb += w_aux * target * row;
  }
  const Eigen::Matrix<double, 10, 1> c = SolveNormal(ata, atb);
  // Q(y) = R Q'(y / R): quadratic / R, linear unchanged, constant * R.
  LocalQuadric q;
  q.center = in.center;
  q.a << c(0), c(3), c(4), c(3), c(1), c(5), c(4), c(5), c(2);
  q.a *= inv_r;
  q.b = c.segment<3>(6);
  q.c0 = c(9) * in.radius;
  return q;
}

}  // namespace

CellFit FitCell(const CellFitInput& in) {
  const auto& ball = *in.ball;
  std::vector<double> weights(ball.size());
  double weight_sum = 0;
  Eigen::Vector3d nsum = Eigen::Vector3d::Zero();
  const double k = 1.5 / in.radius;
  for (size_t j = 0; j < ball.size(); ++j) {
    weights[j] = BSpline(k * std::sqrt(ball[j].second));
    weight_sum += weights[j];
    nsum += weights[j] * ToEigen(in.normals[ball[j].first]);
  }
  // Points on the ball's rim have weight 0; the unweighted mean is the
  // fallback when every weight vanishes or the normals cancel.
  if (!(nsum.norm() > 1e-12)) {
    nsum.setZero();
    for (const auto& [i, d2] : ball) nsum += ToEigen(in.normals[i]);
  }
  if (!(nsum.norm() > 1e-12)) nsum = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d nbar = nsum.normalized();
  if (!(weight_sum > 0)) {
    std::fill(weights.begin(), weights.end(), 1.0);
    weight_sum = static_cast<double>(weights.size());
  }

  bool spread = false;
  for (const auto& [i, d2] : ball) spread = spread || ToEigen(in.normals[i]).dot(nbar) < 0;
  CellFit fit;
  bool general = false;
  if (spread) {
    const auto aux = AuxiliaryPoints(in);
    if (!aux.empty()) {
      fit.quadric = FitGeneral(in, weights, weight_sum, aux);
      general = true;
    }
  }
  if (!general) fit.quadric = FitBivariate(in, nbar, weights);

  double error = 0;
  for (const auto& [i, d2] : ball) {
    const Eigen::Vector3d p = ToEigen(in.points[i]);
    const double g = fit.quadric.Gradient(p).norm();
    const double e = g > 0 ? std::abs(fit.quadric.Value(p)) / g
                           : std::numeric_limits<double>::infinity();
    error = std::max(error, e);
  }
  if (!std::isfinite(fit.quadric.c0) || !fit.quadric.a.allFinite() || !fit.quadric.b.allFinite()) {
    error = std::numeric_limits<double>::infinity();
  }
  fit.error = error;
  return fit;
}

}  // namespace csrbf::curvature_internal

#include "geometry/fitting/axis_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace rotpatch::geometry {

namespace {

// Backtracking steps (halvings) of the BFGS line search at most, and its Armijo
// sufficient-decrease constant (the usual c1).
constexpr int kLineSearchSteps = 30;
constexpr double kArmijoC1 = 1e-4;

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// The normal lines in a frame centred at their centroid and scaled to unit RMS radius, so that
// the numbers are O(1) whatever the units and the penalty weight means the same for every
// region (F_axis is divided by the number of lines there).
struct AxisSystem {
  Vec3 origin = Vec3::Zero();
  double scale = 1.0;         // internal = (input - origin) / scale
  Mat6 M = Mat6::Zero();      // (1/N) sum q_i q_i^T, q_i = (n_bar_i, n_i)
  Mat3 Cpinv = Mat3::Zero();  // pseudo-inverse of the x_bar block C = (1/N) sum n_i n_i^T
  Mat3 Cnull = Mat3::Zero();  // projector onto the (numerical) null space of C
  Mat3 S = Mat3::Zero();      // Schur complement A - B C^+ B^T (the reduced pencil of Eq. 1-2)
  Vec3 meanNormal = Vec3::Zero();
  int n = 0;
};

bool buildSystem(const MatX3& centers, const MatX3& normals, AxisSystem& sys) {
  const int n = static_cast<int>(centers.rows());
  if (n < 2 || normals.rows() != n) return false;
  sys.n = n;
  sys.origin = centers.colwise().mean().transpose();
  double r2 = (centers.rowwise() - sys.origin.transpose()).rowwise().squaredNorm().mean();
  sys.scale = r2 > 0 ? std::sqrt(r2) : 1.0;
  if (!std::isfinite(sys.scale) || sys.scale <= 0) return false;
  const double inv = 1.0 / sys.scale;
  Mat6 M = Mat6::Zero();
  Vec3 nsum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 c = (centers.row(i).transpose() - sys.origin) * inv;
    const Vec3 nn = normals.row(i).transpose();
    Vec6 q;
    q << c.cross(nn), nn;
    M.selfadjointView<Eigen::Lower>().rankUpdate(q);
    nsum += nn;
  }
  M = M.selfadjointView<Eigen::Lower>();
  M /= n;
  if (!M.allFinite()) return false;
  sys.M = M;
  sys.meanNormal = nsum.norm() > 1e-12 * n ? Vec3(nsum.normalized()) : Vec3::Zero();
  const Mat3 A = M.topLeftCorner<3, 3>(), B = M.topRightCorner<3, 3>(),
             C = M.bottomRightCorner<3, 3>();
  Eigen::SelfAdjointEigenSolver<Mat3> ec(C);
  const double cmax = ec.eigenvalues().maxCoeff();
  if (!(cmax > 0)) return false;
  sys.Cpinv.setZero();
  sys.Cnull.setZero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 v = ec.eigenvectors().col(k);
    const double l = ec.eigenvalues()[k];
    if (l > 1e-10 * cmax)
      sys.Cpinv += v * v.transpose() / l;
    else
      sys.Cnull += v * v.transpose();
  }
  sys.S = A - B * sys.Cpinv * B.transpose();
  sys.S = 0.5 * (sys.S + sys.S.transpose()).eval();
  return sys.S.allFinite();
}

// x_bar minimising Eq. 1 for a given direction x (the minimum-norm one if C is singular).
Vec3 bestMoment(const AxisSystem& sys, const Vec3& x) {
  return -sys.Cpinv * sys.M.topRightCorner<3, 3>().transpose() * x;
}

// The penalty objective of Eq. 1-3 in the internal frame, its gradient and a positive
// semi-definite (Gauss-Newton) part of its Hessian.
double penaltyObjective(const AxisSystem& sys, double w, const Vec6& X, Vec6* grad, Mat6* hessPsd) {
  const Vec3 x = X.head<3>(), xb = X.tail<3>();
  const Vec6 MX = sys.M * X;
  const double c1 = x.squaredNorm() - 1.0, c2 = x.dot(xb);
  const double f = X.dot(MX) + w * (c1 * c1 + c2 * c2);
  if (grad) {
    *grad = 2.0 * MX;
    grad->head<3>() += w * (4.0 * c1 * x + 2.0 * c2 * xb);
    grad->tail<3>() += w * 2.0 * c2 * x;
  }
  if (hessPsd) {
    Vec6 g1 = Vec6::Zero(), g2;
    g1.head<3>() = 2.0 * x;
    g2 << xb, x;
    *hessPsd = 2.0 * sys.M + 2.0 * w * (g1 * g1.transpose() + g2 * g2.transpose());
  }
  return f;
}

// BFGS on the penalty objective (paper Section 3.1.1: "penalty method ... quasi-Newton"). The
// inverse-Hessian estimate starts from the inverse of the Gauss-Newton Hessian at the start
// point, so that the badly scaled problem (penalty 1000 against F_axis of order 1e-6) converges
// in a few iterations; a backtracking Armijo line search keeps every step a descent.
Vec6 minimizePenalty(const AxisSystem& sys, const Vec6& X0, const AxisFitOptions& o) {
  const double w = o.penaltyWeight;
  Vec6 X = X0, g, gNew;
  Mat6 H0;
  double f = penaltyObjective(sys, w, X, &g, &H0);
  H0 += (1e-12 * (1.0 + H0.diagonal().maxCoeff())) * Mat6::Identity();
  Mat6 Hinv = H0.ldlt().solve(Mat6::Identity());
  if (!Hinv.allFinite()) Hinv = Mat6::Identity() / (1.0 + H0.diagonal().maxCoeff());
  for (int it = 0; it < o.maxIterations; ++it) {
    if (g.norm() <= 1e-15 * (1.0 + std::abs(f))) break;
    Vec6 p = -Hinv * g;
    double slope = g.dot(p);
    if (!(slope < 0)) {
      Hinv = Mat6::Identity() / (1.0 + H0.diagonal().maxCoeff());
      p = -Hinv * g;
      slope = g.dot(p);
    }
    double step = 1.0, fNew = f;
    Vec6 XNew = X;
    bool accepted = false;
    for (int ls = 0; ls < kLineSearchSteps; ++ls) {
      XNew = X + step * p;
      fNew = penaltyObjective(sys, w, XNew, &gNew, nullptr);
      if (fNew <= f + kArmijoC1 * step * slope) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) break;
    const Vec6 s = XNew - X, y = gNew - g;
    const double sy = s.dot(y);
    const double df = f - fNew;
    X = XNew;
    g = gNew;
    f = fNew;
    if (sy > 1e-300) {
      const double rho = 1.0 / sy;
      const Mat6 V = Mat6::Identity() - rho * s * y.transpose();
      Hinv = V * Hinv * V.transpose() + rho * s * s.transpose();
    }
    if (df <= 1e-16 * (1.0 + std::abs(f)) && s.norm() <= 1e-14 * (1.0 + X.norm())) break;
  }
  return X;
}

// A valid line from a penalty solution: x normalised and the moment made orthogonal to it.
Line3 toLine(const AxisSystem& sys, const Vec6& X) {
  Vec3 x = X.head<3>(), xb = X.tail<3>();
  const double nx = x.norm();
  x /= nx;
  xb /= nx;
  xb -= xb.dot(x) * x;
  Line3 internal = Line3::fromPlucker(x, xb);
  Line3 line;
  line.direction = internal.direction;
  line.point = sys.origin + sys.scale * internal.point;
  return line;
}

// Eq. 1 in input units for a valid line.
double axisResidual(const Line3& line, const MatX3& centers, const MatX3& normals) {
  double f = 0;
  for (Eigen::Index i = 0; i < centers.rows(); ++i) {
    const Vec3 c = centers.row(i).transpose(), nn = normals.row(i).transpose();
    const double e = (line.point - c).dot(line.direction.cross(nn));
    f += e * e;
  }
  return f;
}

}  // namespace

AxisFit fitAxis(const MatX3& centers, const MatX3& normals, const AxisFitOptions& options) {
  AxisFit fit;
  AxisSystem sys;
  if (!buildSystem(centers, normals, sys)) return fit;
  Eigen::SelfAdjointEigenSolver<Mat3> es(sys.S);
  // The eigenvector of the smallest (non-negative: S is positive semi-definite) eigenvalue.
  const Vec3 x0 = es.eigenvectors().col(0);
  Vec6 X0;
  X0 << x0, bestMoment(sys, x0);
  const Vec6 X = minimizePenalty(sys, X0, options);
  if (!X.allFinite() || X.head<3>().norm() < 1e-8) return fit;
  fit.axis = toLine(sys, X);
  fit.plucker = fit.axis.plucker();
  fit.residual = axisResidual(fit.axis, centers, normals);
  fit.valid = fit.axis.point.allFinite() && fit.axis.direction.allFinite();
  return fit;
}

std::array<Line3, 3> typicalAxes(const MatX3& centers, const MatX3& normals,
                                 const AxisFitOptions& options) {
  std::array<Line3, 3> axes;
  AxisSystem sys;
  if (!buildSystem(centers, normals, sys)) return axes;
  const AxisFit best = fitAxis(centers, normals, options);
  if (best.valid) axes[0] = best.axis;
  Eigen::SelfAdjointEigenSolver<Mat3> es(sys.S);
  const Mat3 B = sys.M.topRightCorner<3, 3>(), C = sys.M.bottomRightCorner<3, 3>();
  for (int k = 1; k < 3; ++k) {
    // The other two are saddle points of Eq. 1 on |x| = 1: a descent would slide them to the
    // best axis. They keep their direction x and are made valid by the best moment orthogonal
    // to x (Eq. 1 minimised subject to Eq. 3, in closed form).
    const Vec3 x = es.eigenvectors().col(k);
    const Mat3 P = Mat3::Identity() - x * x.transpose();
    const Mat3 Cp = P * C * P;
    Eigen::SelfAdjointEigenSolver<Mat3> ep(Cp);
    const double cmax = std::max(ep.eigenvalues().maxCoeff(), 0.0);
    Mat3 pinv = Mat3::Zero();
    std::array<Vec3, 3> freeDirs;
    int nFree = 0;
    for (int j = 0; j < 3; ++j) {
      const Vec3 v = ep.eigenvectors().col(j);
      if (ep.eigenvalues()[j] > 1e-10 * cmax && cmax > 0) {
        pinv += v * v.transpose() / ep.eigenvalues()[j];
      } else if (std::abs(v.dot(x)) < 0.5) {
        freeDirs[nFree++] = (P * v).normalized();
      }
    }
    Vec3 xb = -pinv * P * B.transpose() * x;
    // Where the normal lines leave the position of the line free (moving it does not change
    // Eq. 1) and the free motion runs along the normals, the line is a focal line of a
    // direction of zero normal curvature: its focal distance is infinite, so it is placed far
    // away (a plane is a surface of revolution about such lines). A free motion across the
    // normals keeps the minimum-norm position through the region.
    for (int j = 0; j < nFree && sys.meanNormal.squaredNorm() > 0; ++j) {
      // The moment changes along freeDirs[j] when the line moves by x x freeDirs[j].
      Vec3 shift = x.cross(freeDirs[j]);
      if (shift.norm() < 1e-6) continue;
      shift.normalize();
      if (std::abs(shift.dot(sys.meanNormal)) < std::sqrt(0.5)) continue;
      if (shift.dot(sys.meanNormal) < 0) shift = -shift;
      const double far = 1e6;  // in units of the RMS radius of the region
      xb += (far * shift).cross(x);
    }
    Vec6 X;
    X << x, xb;
    axes[k] = toLine(sys, X);
  }
  return axes;
}

}  // namespace rotpatch::geometry

#include "geometry/model/bspline.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/core/status.h"

namespace rotpatch::geometry {

namespace {

// closestParameter without a warm start scans this many samples per segment, then refines the
// best by at most kClosestNewtonIterations safeguarded Newton steps.
constexpr int kClosestScanSamplesPerSegment = 8;
constexpr int kClosestNewtonIterations = 8;

// Exact integrals over one unit segment of products of basis derivatives (tau in [0, 1]).
const double kGram1[4][4] = {{1.0 / 20, 7.0 / 120, -1.0 / 10, -1.0 / 120},
                             {7.0 / 120, 17.0 / 60, -29.0 / 120, -1.0 / 10},
                             {-1.0 / 10, -29.0 / 120, 17.0 / 60, 7.0 / 120},
                             {-1.0 / 120, -1.0 / 10, 7.0 / 120, 1.0 / 20}};
const double kGram2[4][4] = {{1.0 / 3, -1.0 / 2, 0, 1.0 / 6},
                             {-1.0 / 2, 1, -1.0 / 2, 0},
                             {0, -1.0 / 2, 1, -1.0 / 2},
                             {1.0 / 6, 0, -1.0 / 2, 1.0 / 3}};

}  // namespace

CubicBSpline::CubicBSpline(MatX3 ctrl) : ctrl_(std::move(ctrl)) {
  ROTPATCH_ASSERT(ctrl_.rows() >= 4, "a cubic B-spline needs at least 4 control points");
}

BasisWeights CubicBSpline::basis(int m, double t, int derivative) {
  const int n = m - 3;
  t = std::clamp(t, 0.0, 1.0);
  double s = t * n;
  int seg = std::min(static_cast<int>(std::floor(s)), n - 1);
  double u = s - seg;
  BasisWeights b;
  b.first = seg;
  if (derivative == 0) {
    double u2 = u * u, u3 = u2 * u, v = 1 - u;
    b.w = {v * v * v / 6, (3 * u3 - 6 * u2 + 4) / 6, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6, u3 / 6};
  } else if (derivative == 1) {
    double u2 = u * u, v = 1 - u;
    b.w = {-v * v / 2 * n, (3 * u2 - 4 * u) / 2 * n, (-3 * u2 + 2 * u + 1) / 2 * n, u2 / 2 * n};
  } else {
    double n2 = static_cast<double>(n) * n;
    b.w = {(1 - u) * n2, (3 * u - 2) * n2, (-3 * u + 1) * n2, u * n2};
  }
  return b;
}

Eigen::RowVectorXd CubicBSpline::basisRow(int m, double t, int derivative) {
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(m);
  BasisWeights b = basis(m, t, derivative);
  for (int i = 0; i < 4; ++i) row[b.first + i] = b.w[i];
  return row;
}

Eigen::MatrixXd CubicBSpline::smoothnessMatrix(int m) {
  const int n = m - 3;
  // d/dt = n d/dtau and dt = dtau / n: |P'|^2 scales by n, |P''|^2 by n^3.
  const double s1 = n, s2 = static_cast<double>(n) * n * n;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  for (int seg = 0; seg < n; ++seg)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) S(seg + i, seg + j) += s1 * kGram1[i][j] + s2 * kGram2[i][j];
  return S;
}

double CubicBSpline::smoothness() const {
  Eigen::MatrixXd S = smoothnessMatrix(numControlPoints());
  double f = 0;
  for (int k = 0; k < 3; ++k) f += ctrl_.col(k).dot(S * ctrl_.col(k));
  return f;
}

double CubicBSpline::closestParameter(const Vec3& x, double tStart) const {
  const int n = numSegments();
  double t = tStart;
  if (t < 0) {
    const int samples = kClosestScanSamplesPerSegment * n;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= samples; ++i) {
      double ti = static_cast<double>(i) / samples;
      double d = (eval(ti) - x).squaredNorm();
      if (d < best) {
        best = d;
        t = ti;
      }
    }
  }
  // Newton on f(t) = (P(t) - x) . P'(t), safeguarded to [0, 1].
  for (int it = 0; it < kClosestNewtonIterations; ++it) {
    Vec3 p = eval(t), d = d1(t), dd = d2(t);
    Vec3 r = p - x;
    double f = r.dot(d);
    double df = d.squaredNorm() + r.dot(dd);
    if (df <= 1e-300) df = d.squaredNorm() + 1e-300;
    double step = f / df;
    double tn = std::clamp(t - step, 0.0, 1.0);
    if (std::abs(tn - t) < 1e-12) {
      t = tn;
      break;
    }
    t = tn;
  }
  return t;
}

double CubicBSpline::length() const {
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  const int n = numSegments();
  double L = 0;
  for (int s = 0; s < n; ++s)
    for (int k = 0; k < 5; ++k) {
      double t = (s + 0.5 * (gx[k] + 1)) / n;
      L += 0.5 * gw[k] / n * d1(t).norm();
    }
  return L;
}

CubicBSpline fitBSpline(const MatX3& points, const Eigen::VectorXd& t, int m, double ws) {
  Eigen::MatrixXd A = ws * CubicBSpline::smoothnessMatrix(m);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m, 3);
  for (int k = 0; k < points.rows(); ++k) {
    BasisWeights w = CubicBSpline::basis(m, t[k], 0);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) A(w.first + i, w.first + j) += w.w[i] * w.w[j];
      b.row(w.first + i) += w.w[i] * points.row(k);
    }
  }
  MatX3 ctrl = A.ldlt().solve(b);
  return CubicBSpline(ctrl);
}

}  // namespace rotpatch::geometry

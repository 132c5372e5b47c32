#include "geometry/fitting/patch_fit.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "geometry/fitting/axis_fit.h"
#include "geometry/fitting/ceres_support.h"
#include "geometry/model/closest_point.h"

namespace rotpatch::geometry {

namespace {

// An arc side counts as straight when its RMS spread off its line is below this share of its
// chord, or when its fitted circle's radius is above kStraightRadius chords.
constexpr double kStraightSpread = 1e-6;
constexpr double kStraightRadius = 1e5;
// Points of the averaged profile that starts a fit, and the closest-point corrections of their
// parameters (after the first, arc-length, guess).
constexpr int kStartProfilePoints = 16;
constexpr int kStartProfileCorrections = 3;
// Smoothing of that start profile's B-spline fit, relative to the region's size squared: a
// guard against an ill-posed fit, not a smoothing.
constexpr double kStartProfileSmoothing = 1e-10;
// Ceres tolerances of each delta_b solve: tight, so that PatchFitOptions::solverIterations (or
// convergence) ends a solve, not a tolerance.
constexpr double kSolverFunctionTolerance = 1e-12;
constexpr double kSolverGradientTolerance = 1e-16;
constexpr double kSolverParameterTolerance = 1e-12;
// The outer loop also ends once no sample's target moves by more than this share of the
// region's size (the targets have settled), besides PatchFitOptions::tolerance on delta_b.
constexpr double kSettledMove = 1e-9;

// ---------------------------------------------------------------------------------------------
// The parametrisation (see patch_fit.h): the profile p(v) is the u = 0 curve, a uniform cubic
// B-spline of m control points Q (absolute coordinates). The arc is the rigid motion
//   M_s(x) = r + R(a, kappa s) (x - r) + sin(kappa s) / kappa e_t + (1 - cos(kappa s)) / kappa e_n
// of arc length s at a fixed reference point r near the patch, with the orthonormal frame
// F = [e_t, e_n, a] = F0 R(d) (F0 fixed during a solve, d a rotation-vector increment),
// curvature kappa (the axis is the line through r + e_n / kappa along a) and length L:
//   P(u, v) = M_{u L}(p(v)).
// It stays smooth through kappa = 0 (a translation), so flat arcs of large radius, common on
// architectural surfaces, are as well conditioned as tight ones; an axis point and a sweep
// angle would both run off to infinity there.

struct ArcBase {
  Mat3 F0 = Mat3::Identity();
  Vec3 r = Vec3::Zero();
};

// sin(x) / x and (1 - cos(x)) / x^2, with their series near 0.
template <class T>
T sinc(const T& x) {
  using std::abs;
  using std::sin;
  if (abs(x) < T(1e-4)) return T(1) - x * x / T(6);
  return sin(x) / x;
}
template <class T>
T cosc(const T& x) {
  using std::abs;
  using std::cos;
  if (abs(x) < T(1e-4)) return T(0.5) - x * x / T(24);
  return (T(1) - cos(x)) / (x * x);
}

template <class T>
void arcMotion(const ArcBase& base, const T* d, const T& kappa, const T& s, const T x[3],
               T out[3]) {
  T Rd[9];
  ceres::AngleAxisToRotationMatrix(d, Rd);  // column-major
  T et[3], en[3], a[3];
  for (int i = 0; i < 3; ++i) {
    et[i] = T(base.F0(i, 0)) * Rd[0] + T(base.F0(i, 1)) * Rd[1] + T(base.F0(i, 2)) * Rd[2];
    en[i] = T(base.F0(i, 0)) * Rd[3] + T(base.F0(i, 1)) * Rd[4] + T(base.F0(i, 2)) * Rd[5];
    a[i] = T(base.F0(i, 0)) * Rd[6] + T(base.F0(i, 1)) * Rd[7] + T(base.F0(i, 2)) * Rd[8];
  }
  const T phi = kappa * s;
  const T r[3] = {T(base.r.x()), T(base.r.y()), T(base.r.z())};
  T rot[3];
  rotateAboutLine(r, a, phi, x, rot);
  const T f1 = s * sinc(phi), f2 = s * phi * cosc(phi);
  for (int i = 0; i < 3; ++i) out[i] = rot[i] + f1 * et[i] + f2 * en[i];
}

// One sample of Eq. 7: P(u, v) - target. The Jacobian with respect to the profile's control
// points is analytic (dP/dQ_i = w_i R(a, kappa s)); that with respect to the arc (d, kappa, L)
// comes from automatic differentiation with 5-dimensional jets.
template <int M>
class SampleCost : public ceres::SizedCostFunction<3, 3 * M, 3, 1, 1> {
 public:
  SampleCost(const ArcBase* base, double u, const BasisWeights& b) : base_(base), u_(u), b_(b) {}
  Vec3 target = Vec3::Zero();
  Mat3 W = Mat3::Identity();  ///< residual W (P - target), see Target

  bool Evaluate(double const* const* params, double* res, double** jac) const override {
    using J = ceres::Jet<double, 5>;
    const double* Q = params[0];
    double x[3];
    splinePoint(b_, Q, x);
    double p[3], dp[3][5];
    if (!jac || (!jac[1] && !jac[2] && !jac[3])) {
      arcMotion<double>(*base_, params[1], params[2][0], u_ * params[3][0], x, p);
    } else {
      J d[3] = {J(params[1][0], 0), J(params[1][1], 1), J(params[1][2], 2)};
      const J kappa(params[2][0], 3), L(params[3][0], 4);
      const J xj[3] = {J(x[0]), J(x[1]), J(x[2])};
      J pj[3];
      arcMotion(*base_, d, kappa, J(u_) * L, xj, pj);
      for (int k = 0; k < 3; ++k) {
        p[k] = pj[k].a;
        for (int q = 0; q < 5; ++q) dp[k][q] = pj[k].v[q];
      }
      for (int k = 0; k < 3; ++k) {
        double row[5] = {0, 0, 0, 0, 0};
        for (int l = 0; l < 3; ++l)
          for (int q = 0; q < 5; ++q) row[q] += W(k, l) * dp[l][q];
        if (jac[1])
          for (int q = 0; q < 3; ++q) jac[1][3 * k + q] = row[q];
        if (jac[2]) jac[2][k] = row[3];
        if (jac[3]) jac[3][k] = row[4];
      }
    }
    const Vec3 r = W * (Vec3(p[0], p[1], p[2]) - target);
    for (int k = 0; k < 3; ++k) res[k] = r[k];
    if (jac && jac[0]) {
      const Mat3 WR = W * rotation(params[1], params[2][0] * u_ * params[3][0]);
      double* J0 = jac[0];
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3 * M; ++c) J0[k * 3 * M + c] = 0.0;
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) J0[k * 3 * M + 3 * (b_.first + i) + l] = b_.w[i] * WR(k, l);
    }
    return true;
  }

 private:
  // R(a, phi) with a the third column of F0 R(d).
  Mat3 rotation(const double* d, double phi) const {
    double Rd[9];
    ceres::AngleAxisToRotationMatrix(d, Rd);
    const Vec3 a = base_->F0 * Vec3(Rd[6], Rd[7], Rd[8]);
    return Eigen::AngleAxisd(phi, a.normalized()).toRotationMatrix();
  }
  const ArcBase* base_;
  double u_;
  BasisWeights b_;
};

// w_s F_s of Eq. 7 (Eq. 6 on the profile) as 3m linear residuals: S = B^T B, residual
// sqrt(w_s) B c per coordinate.
template <int M>
class SmoothnessCost : public ceres::SizedCostFunction<3 * M, 3 * M> {
 public:
  explicit SmoothnessCost(const Eigen::Matrix<double, M, M>& B) : B_(B) {}
  double scale = 1.0;  ///< sqrt of the current weight

  bool Evaluate(double const* const* params, double* res, double** jac) const override {
    const double* Q = params[0];
    for (int i = 0; i < M; ++i)
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (int j = 0; j < M; ++j) s += B_(i, j) * Q[3 * j + k];
        res[3 * i + k] = scale * s;
      }
    if (jac && jac[0]) {
      for (int r = 0; r < 3 * M; ++r)
        for (int c = 0; c < 3 * M; ++c) jac[0][r * 3 * M + c] = 0.0;
      for (int i = 0; i < M; ++i)
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < M; ++j) jac[0][(3 * i + k) * 3 * M + 3 * j + k] = scale * B_(i, j);
    }
    return true;
  }

 private:
  Eigen::Matrix<double, M, M> B_;
};

// The state of one orientation's fit.
struct ArcState {
  ArcBase base;
  double d[3] = {0, 0, 0};
  double kappa = 0;
  double L = 0;
};

Vec3 evalProfile(const MatX3& Q, double v) {
  const BasisWeights b = CubicBSpline::basis(static_cast<int>(Q.rows()), v, 0);
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < 4; ++i) p += b.w[i] * Q.row(b.first + i).transpose();
  return p;
}

Vec3 moveBy(const ArcState& st, double s, const Vec3& x) {
  double xin[3] = {x.x(), x.y(), x.z()}, out[3];
  arcMotion<double>(st.base, st.d, st.kappa, s, xin, out);
  return Vec3(out[0], out[1], out[2]);
}

Mat3 currentFrame(const ArcState& st) {
  double Rd[9];
  ceres::AngleAxisToRotationMatrix(st.d, Rd);
  Mat3 R;
  R << Rd[0], Rd[3], Rd[6], Rd[1], Rd[4], Rd[7], Rd[2], Rd[5], Rd[8];
  return st.base.F0 * R;
}

void rebase(ArcState& st) {
  st.base.F0 = currentFrame(st);
  st.d[0] = st.d[1] = st.d[2] = 0;
}

// A circle through a polyline's vertices (plane by PCA, then the algebraic circle fit of Kasa
// in that plane), or "straight" when they are (nearly) collinear or the radius is huge.
struct Circle {
  bool ok = false;
  bool straight = false;
  Vec3 center = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double radius = 0;
};

Circle fitCircle(const std::vector<Vec3>& pts) {
  Circle c;
  const int n = static_cast<int>(pts.size());
  if (n < 2) return c;
  Vec3 mean = Vec3::Zero();
  for (const auto& p : pts) mean += p;
  mean /= n;
  Mat3 cov = Mat3::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  const Vec3 e0 = es.eigenvectors().col(2), e1 = es.eigenvectors().col(1);
  const double extent = (pts.back() - pts.front()).norm() + 1e-300;
  c.ok = true;
  c.normal = es.eigenvectors().col(0);
  if (n < 3 || std::sqrt(std::max(es.eigenvalues()[1], 0.0) / n) < kStraightSpread * extent) {
    c.straight = true;
    return c;
  }
  // x^2 + y^2 + D x + E y + F = 0 in least squares.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (const auto& p : pts) {
    const double x = (p - mean).dot(e0), y = (p - mean).dot(e1);
    const Vec3 row(x, y, 1.0);
    A += row * row.transpose();
    b -= row * (x * x + y * y);
  }
  const Vec3 def = A.ldlt().solve(b);
  const double cx = -def[0] / 2, cy = -def[1] / 2;
  const double r2 = cx * cx + cy * cy - def[2];
  if (!(r2 > 0) || !std::isfinite(r2) || std::sqrt(r2) > kStraightRadius * extent) {
    c.straight = true;
    return c;
  }
  c.radius = std::sqrt(r2);
  c.center = mean + cx * e0 + cy * e1;
  return c;
}

// Signed angle about unit a from x to y (both relative to a point on the axis).
double angleAbout(const Vec3& a, const Vec3& x, const Vec3& y) {
  const Vec3 px = x - x.dot(a) * a, py = y - y.dot(a) * a;
  return std::atan2(a.dot(px.cross(py)), px.dot(py));
}

// One orientation: corners and sides in patch order (see PatchFit::orientation).
struct OrientedSides {
  Vec3 corner[4];           // P(0,0), P(1,0), P(1,1), P(0,1)
  const Polyline* edge[4];  // v = 0, u = 1, v = 1, u = 0 (each in its own direction)
  std::vector<Vec3> arcA, arcC, profD, profB;  // v = 0 and v = 1 arcs, u = 0 and u = 1 profiles,
                                               // each from its v (or u) = 0 end
};

std::vector<Vec3> chain(const QuadRegion& q, int side, bool reversed) {
  std::vector<Vec3> out;
  for (int id : q.sides[side]) out.push_back(q.vertices.row(id).transpose());
  if (reversed) std::reverse(out.begin(), out.end());
  return out;
}

// The point at arc-length fraction f of a polyline.
Vec3 atFraction(const std::vector<Vec3>& pts, double f) {
  const Polyline line(pts);
  return line.atArcLength(f * line.length());
}

class PatchFitter {
 public:
  PatchFitter(const QuadRegion& region, const PatchFitOptions& options)
      : region_(region), options_(options), surface_(region.vertices, region.faces) {
    for (int k = 0; k < 4; ++k) sides_[k] = Polyline(chain(region, k, false));
    Eigen::AlignedBox3d box;
    for (Eigen::Index i = 0; i < region.vertices.rows(); ++i)
      box.extend(Vec3(region.vertices.row(i).transpose()));
    size_ = std::max(box.diagonal().norm(), 1e-300);
    // The region's delta_g axis (Section 3.1.1) as one candidate start.
    MatX3 centers(region.faces.rows(), 3), normals(region.faces.rows(), 3);
    meanNormal_.setZero();
    for (Eigen::Index f = 0; f < region.faces.rows(); ++f) {
      const Vec3 a = region.vertices.row(region.faces(f, 0)).transpose();
      const Vec3 b = region.vertices.row(region.faces(f, 1)).transpose();
      const Vec3 c = region.vertices.row(region.faces(f, 2)).transpose();
      const Vec3 n = (b - a).cross(c - a);
      meanNormal_ += n;
      centers.row(f) = ((a + b + c) / 3).transpose();
      normals.row(f) = (n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero()).transpose();
    }
    meanNormal_ = meanNormal_.norm() > 0 ? Vec3(meanNormal_.normalized()) : Vec3::UnitZ();
    const AxisFit af = fitAxis(centers, normals);
    if (af.valid) regionAxis_ = af.axis;
    haveRegionAxis_ = af.valid;
  }

  // Fits orientation o; returns delta_b and the patch.
  template <int M>
  double fit(int o, RotationalPatch& patch) {
    OrientedSides os = orient(o);
    ArcState st;
    MatX3 Q;
    if (!initialise<M>(os, st, Q)) return std::numeric_limits<double>::infinity();
    return optimise<M>(os, st, Q, patch);
  }

 private:
  OrientedSides orient(int o) const {
    OrientedSides os;
    for (int k = 0; k < 4; ++k)
      os.corner[k] = region_.vertices.row(region_.sides[(o + k) % 4].front()).transpose();
    for (int k = 0; k < 4; ++k) os.edge[k] = &sides_[(o + k) % 4];
    os.arcA = chain(region_, o % 4, false);
    os.profB = chain(region_, (o + 1) % 4, false);
    os.arcC = chain(region_, (o + 2) % 4, true);
    os.profD = chain(region_, (o + 3) % 4, true);
    return os;
  }

  // The targets of the (nu + 1) x (nv + 1) samples at the current positions: corners to the
  // region's corners, boundary samples to their nearest points on the corresponding side,
  // interior samples to their closest points on the region (Section 3.1.2, Fig. 6). W, if
  // given, receives the residual weighting of each sample for the next solve: the identity at
  // corners; at a side, full weight across the side's direction and kSlide along it; inside, full
  // weight along the face normal and kSlide in the tangent plane. The weighted residual
  // vanishes where the unweighted one does (the target is the closest point), so the solves
  // converge to the same patch, but the samples slide to their closest points in far fewer
  // outer iterations than with plain point targets.
  void targets(const OrientedSides& os, const std::vector<Vec3>& pos, std::vector<Vec3>& tgt,
               std::vector<Mat3>* W = nullptr) const {
    constexpr double kSlide = 0.1;
    const int nu = options_.nu, nv = options_.nv;
    tgt.resize(pos.size());
    if (W) W->assign(pos.size(), Mat3::Identity());
    auto alongSide = [&](const Polyline* side, const Vec3& p, size_t k) {
      const PolylineHit h = side->nearest(p);
      tgt[k] = h.point;
      if (W && h.segment >= 0 && side->numVertices() > 1) {
        Vec3 t = side->vertices().row(h.segment + 1).transpose() -
                 side->vertices().row(h.segment).transpose();
        if (t.norm() > 0) {
          t.normalize();
          (*W)[k] = Mat3::Identity() - (1.0 - kSlide) * t * t.transpose();
        }
      }
    };
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        const size_t k = static_cast<size_t>(j * (nu + 1) + i);
        const Vec3& p = pos[k];
        const bool u0 = i == 0, u1 = i == nu, v0 = j == 0, v1 = j == nv;
        if ((u0 || u1) && (v0 || v1)) {
          tgt[k] = os.corner[v0 ? (u0 ? 0 : 1) : (u1 ? 2 : 3)];
        } else if (v0) {
          alongSide(os.edge[0], p, k);
        } else if (u1) {
          alongSide(os.edge[1], p, k);
        } else if (v1) {
          alongSide(os.edge[2], p, k);
        } else if (u0) {
          alongSide(os.edge[3], p, k);
        } else {
          const SurfaceHit h = surface_.closest(p);
          tgt[k] = h.point;
          if (W && h.face >= 0) {
            const Mat3 c = surface_.corners(h.face);
            Vec3 n = (c.row(1) - c.row(0)).cross(c.row(2) - c.row(0)).transpose();
            if (n.norm() > 0) {
              n.normalize();
              (*W)[k] = kSlide * Mat3::Identity() + (1.0 - kSlide) * n * n.transpose();
            }
          }
        }
      }
  }

  std::vector<Vec3> samples(const ArcState& st, const MatX3& Q) const {
    const int nu = options_.nu, nv = options_.nv;
    std::vector<Vec3> pos((nu + 1) * (nv + 1));
    for (int j = 0; j <= nv; ++j) {
      const Vec3 x = evalProfile(Q, static_cast<double>(j) / nv);
      for (int i = 0; i <= nu; ++i) pos[j * (nu + 1) + i] = moveBy(st, st.L * i / nu, x);
    }
    return pos;
  }

  static double meanSquared(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double s = 0;
    for (size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]).squaredNorm();
    return a.empty() ? 0.0 : s / a.size();
  }

  // Arc state from an axis (c, a) (or a translation when straight) for the orientation.
  bool arcFromAxis(const OrientedSides& os, bool straight, const Vec3& c, Vec3 a,
                   ArcState& st) const {
    st.base.r = atFraction(os.profD, 0.5);
    const Vec3 chordA = os.corner[1] - os.corner[0], chordC = os.corner[2] - os.corner[3];
    if (straight) {
      const Vec3 chord = 0.5 * (chordA + chordC);
      if (chord.norm() < 1e-12 * size_) return false;
      const Vec3 et = chord.normalized();
      Vec3 en = meanNormal_ - meanNormal_.dot(et) * et;
      if (en.norm() < 1e-6) en = et.unitOrthogonal();
      en.normalize();
      st.base.F0.col(0) = et;
      st.base.F0.col(1) = en;
      st.base.F0.col(2) = et.cross(en);
      st.kappa = 0;
      st.L = chord.norm();
      return true;
    }
    a.normalize();
    const double phi = 0.5 * (angleAbout(a, os.corner[0] - c, os.corner[1] - c) +
                              angleAbout(a, os.corner[3] - c, os.corner[2] - c));
    if (phi < 0) a = -a;
    const Vec3 w = (c - st.base.r) - (c - st.base.r).dot(a) * a;
    const double dist = w.norm();
    if (dist < 1e-9 * size_ || !std::isfinite(dist)) return false;
    const Vec3 en = w / dist, et = en.cross(a);
    st.base.F0.col(0) = et;
    st.base.F0.col(1) = en;
    st.base.F0.col(2) = a;
    st.kappa = 1.0 / dist;
    st.L = std::abs(phi) * dist;
    return std::isfinite(st.L);
  }

  // The profile for an arc: the u = 0 side and the u = 1 side moved back along the arc,
  // averaged, fitted by m control points.
  MatX3 profileFor(const OrientedSides& os, const ArcState& st, int m) const {
    const int K = kStartProfilePoints;
    MatX3 pts(K, 3);
    Eigen::VectorXd t(K);
    for (int j = 0; j < K; ++j) {
      const double f = static_cast<double>(j) / (K - 1);
      const Vec3 a = atFraction(os.profD, f);
      const Vec3 b = moveBy(st, -st.L, atFraction(os.profB, f));
      pts.row(j) = (0.5 * (a + b)).transpose();
      t[j] = f;
    }
    // Parameters by arc length first, then corrected to the closest points (the ends stay at
    // 0 and 1: they are the corners).
    CubicBSpline curve = fitBSpline(pts, t, m, kStartProfileSmoothing * size_ * size_);
    for (int it = 0; it < kStartProfileCorrections; ++it) {
      for (int j = 1; j + 1 < K; ++j) t[j] = curve.closestParameter(pts.row(j).transpose(), t[j]);
      curve = fitBSpline(pts, t, m, kStartProfileSmoothing * size_ * size_);
    }
    return curve.controlPoints();
  }

  template <int M>
  bool initialise(const OrientedSides& os, ArcState& best, MatX3& bestQ) const {
    std::vector<ArcState> cands;
    ArcState st;
    const Circle ca = fitCircle(os.arcA), cc = fitCircle(os.arcC);
    if (ca.ok && cc.ok && !(ca.straight && cc.straight)) {
      Vec3 a, c;
      if (!ca.straight && !cc.straight) {
        a = ca.normal + (ca.normal.dot(cc.normal) < 0 ? -1.0 : 1.0) * cc.normal;
        c = 0.5 * (ca.center + cc.center);
      } else {
        const Circle& k = ca.straight ? cc : ca;
        a = k.normal;
        c = k.center;
      }
      if (a.norm() > 1e-9 && arcFromAxis(os, false, c, a, st)) cands.push_back(st);
    }
    if (haveRegionAxis_ && arcFromAxis(os, false, regionAxis_.point, regionAxis_.direction, st))
      cands.push_back(st);
    if (arcFromAxis(os, true, Vec3::Zero(), Vec3::UnitZ(), st)) cands.push_back(st);
    double bestCost = std::numeric_limits<double>::infinity();
    std::vector<Vec3> tgt;
    for (const auto& cand : cands) {
      MatX3 Q = profileFor(os, cand, M);
      const auto pos = samples(cand, Q);
      targets(os, pos, tgt);
      const double cost = meanSquared(pos, tgt);
      if (cost < bestCost) {
        bestCost = cost;
        best = cand;
        bestQ = Q;
      }
    }
    return std::isfinite(bestCost);
  }

  template <int M>
  double optimise(const OrientedSides& os, ArcState& st, MatX3& Qm, RotationalPatch& patch) {
    const int nu = options_.nu, nv = options_.nv;
    double Q[3 * M];
    for (int i = 0; i < M; ++i)
      for (int k = 0; k < 3; ++k) Q[3 * i + k] = Qm(i, k);

    ceres::Problem::Options po;
    ceres::Problem problem(po);
    std::vector<SampleCost<M>*> costs;
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        auto* c = new SampleCost<M>(&st.base, static_cast<double>(i) / nu,
                                    CubicBSpline::basis(M, static_cast<double>(j) / nv, 0));
        costs.push_back(c);
        problem.AddResidualBlock(c, nullptr, Q, st.d, &st.kappa, &st.L);
      }
    SmoothnessCost<M>* smooth = nullptr;
    if (options_.ws > 0) {
      // S = B^T B from the eigen-decomposition (S is positive semi-definite).
      const Eigen::MatrixXd S = CubicBSpline::smoothnessMatrix(M);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
      const Eigen::VectorXd l = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
      const Eigen::Matrix<double, M, M> B = l.asDiagonal() * es.eigenvectors().transpose();
      smooth = new SmoothnessCost<M>(B);
      problem.AddResidualBlock(smooth, nullptr, Q);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.minimizer_progress_to_stdout = false;
    so.logging_type = ceres::SILENT;
    so.max_num_iterations = options_.solverIterations;
    so.function_tolerance = kSolverFunctionTolerance;
    so.gradient_tolerance = kSolverGradientTolerance;
    so.parameter_tolerance = kSolverParameterTolerance;
    so.num_threads = 1;

    MatX3 Qcur(M, 3);
    auto readQ = [&] {
      for (int i = 0; i < M; ++i) Qcur.row(i) << Q[3 * i], Q[3 * i + 1], Q[3 * i + 2];
    };
    readQ();
    std::vector<Vec3> pos = samples(st, Qcur), tgt;
    std::vector<Mat3> W;
    targets(os, pos, tgt, &W);
    double delta = meanSquared(pos, tgt);
    double ws = options_.ws;
    for (int outer = 0; outer < options_.outerIterations; ++outer) {
      for (size_t k = 0; k < costs.size(); ++k) {
        costs[k]->target = tgt[k];
        costs[k]->W = W[k];
      }
      if (smooth) smooth->scale = std::sqrt(ws);
      ws *= options_.smoothnessDecay;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      rebase(st);
      readQ();
      pos = samples(st, Qcur);
      std::vector<Vec3> next;
      targets(os, pos, next, &W);
      double moved = 0;
      for (size_t k = 0; k < next.size(); ++k) moved = std::max(moved, (next[k] - tgt[k]).norm());
      tgt.swap(next);
      const double prev = delta;
      delta = meanSquared(pos, tgt);
      if (outer >= options_.minOuterIterations &&
          (moved <= kSettledMove * size_ ||
           std::abs(prev - delta) <= options_.tolerance * delta + 1e-30 * size_ * size_))
        break;
    }

    Qm = Qcur;
    const Mat3 F = currentFrame(st);
    double kappa = st.kappa;
    const double kMin = 1e-6 / size_;  // radius at most 10^6 region diagonals
    if (std::abs(kappa) < kMin) kappa = kappa < 0 ? -kMin : kMin;
    patch.axisDir = F.col(2);
    patch.axisPoint = st.base.r + F.col(1) / kappa;
    patch.profile = CubicBSpline(Qcur);
    patch.angle0 = 0;
    patch.angle1 = kappa * st.L;
    return delta;
  }

  const QuadRegion& region_;
  PatchFitOptions options_;
  TriangleSet surface_;
  Polyline sides_[4];
  double size_ = 1;
  Vec3 meanNormal_ = Vec3::UnitZ();
  Line3 regionAxis_;
  bool haveRegionAxis_ = false;
};

Status validate(const QuadRegion& q, const PatchFitOptions& o) {
  auto bad = [](const std::string& m) { return Status::invalidInput("quad region: " + m); };
  const int nv = static_cast<int>(q.vertices.rows());
  if (q.faces.rows() == 0) return bad("no faces");
  if (!q.vertices.allFinite()) return bad("non-finite vertex coordinates");
  for (Eigen::Index f = 0; f < q.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (q.faces(f, k) < 0 || q.faces(f, k) >= nv) return bad("face index out of range");
  for (int k = 0; k < 4; ++k) {
    const auto& s = q.sides[k];
    if (s.size() < 2) return bad("side " + std::to_string(k) + " has fewer than 2 vertices");
    for (int id : s)
      if (id < 0 || id >= nv)
        return bad("side " + std::to_string(k) + ": vertex index out of range");
    if (s.back() != q.sides[(k + 1) % 4].front())
      return bad("side " + std::to_string(k) + " does not end where side " +
                 std::to_string((k + 1) % 4) + " starts");
  }
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l)
      if (q.sides[k].front() == q.sides[l].front()) return bad("two corners are the same vertex");
  if (o.nu < 1 || o.nv < 1) return bad("nu and nv must be at least 1");
  if (o.profileControlPoints < kMinProfileSize || o.profileControlPoints > kMaxProfileSize)
    return bad("profileControlPoints must be in [4, 8]");
  if (o.outerIterations < 1) return bad("outerIterations must be at least 1");
  if (o.solverIterations < 1) return bad("solverIterations must be at least 1");
  return Status::ok();
}

double fitOrientation(PatchFitter& f, int m, int o, RotationalPatch& p) {
  return withProfileSize(m, [&](auto M) { return f.fit<decltype(M)::value>(o, p); });
}

}  // namespace

Result<PatchFit> fitPatch(const QuadRegion& region, const PatchFitOptions& options) {
  ROTPATCH_RETURN_IF_ERROR(validate(region, options));
  ensureCeresLogging();
  PatchFitter fitter(region, options);
  PatchFit result;
  RotationalPatch p0, p1;
  const double d0 = fitOrientation(fitter, options.profileControlPoints, 0, p0);
  double d1 = std::numeric_limits<double>::infinity();
  if (options.bothOrientations) d1 = fitOrientation(fitter, options.profileControlPoints, 1, p1);
  if (!std::isfinite(d0) && !std::isfinite(d1))
    return Status::notConverged("quad region: no rotational patch could be initialised");
  if (d1 < d0) {
    result.patch = p1;
    result.orientation = 1;
    result.deltaB = d1;
    result.deltaBOther = d0;
  } else {
    result.patch = p0;
    result.orientation = 0;
    result.deltaB = d0;
    result.deltaBOther = options.bothOrientations ? d1 : 0.0;
  }
  return result;
}

}  // namespace rotpatch::geometry

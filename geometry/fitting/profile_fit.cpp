#include "geometry/fitting/profile_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/core/status.h"

namespace rotpatch::geometry {

namespace {

constexpr int kMaxControlPoints = 32;
// Newton iterations of closestFoot at most (from a warm start it takes two or three).
constexpr int kFootNewtonIterations = 12;
// closestFoot takes a Gauss-Newton step where the curvature term leaves less than this share of
// the Gauss-Newton term (away from a minimum).
constexpr double kGaussNewtonSwitch = 0.1;
// Halvings of a closestFoot step at most that try to keep it a descent.
constexpr int kFootHalvings = 8;
using Ctrl2 = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxControlPoints, 2>;
using System = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxControlPoints,
                             2 * kMaxControlPoints>;
using Rhs = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxControlPoints, 1>;

// The curve at one parameter: the segment, the basis weights of the point and of its first
// and second derivatives, and their values.
struct Foot {
  double t = 0;
  int first = 0;
  double w0[4], w1[4], w2[4];
  Vec2 P, d1, d2;
};

inline void evalFoot(const Ctrl2& c, double t, Foot& f) {
  const int n = static_cast<int>(c.rows()) - 3;
  t = std::clamp(t, 0.0, 1.0);
  const double s = t * n;
  const int seg = std::min(static_cast<int>(s), n - 1);
  const double u = s - seg, u2 = u * u, u3 = u2 * u, v = 1 - u;
  const double dn = n, dn2 = dn * dn;
  f.t = t;
  f.first = seg;
  f.w0[0] = v * v * v / 6;
  f.w0[1] = (3 * u3 - 6 * u2 + 4) / 6;
  f.w0[2] = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6;
  f.w0[3] = u3 / 6;
  f.w1[0] = -v * v / 2 * dn;
  f.w1[1] = (3 * u2 - 4 * u) / 2 * dn;
  f.w1[2] = (-3 * u2 + 2 * u + 1) / 2 * dn;
  f.w1[3] = u2 / 2 * dn;
  f.w2[0] = v * dn2;
  f.w2[1] = (3 * u - 2) * dn2;
  f.w2[2] = (-3 * u + 1) * dn2;
  f.w2[3] = u * dn2;
  double px = 0, py = 0, ax = 0, ay = 0, bx = 0, by = 0;
  for (int i = 0; i < 4; ++i) {
    const double cx = c(seg + i, 0), cy = c(seg + i, 1);
    px += f.w0[i] * cx;
    py += f.w0[i] * cy;
    ax += f.w1[i] * cx;
    ay += f.w1[i] * cy;
    bx += f.w2[i] * cx;
    by += f.w2[i] * cy;
  }
  f.P = Vec2(px, py);
  f.d1 = Vec2(ax, ay);
  f.d2 = Vec2(bx, by);
}

// Closest point on the 2D curve to x by safeguarded Newton from the warm start f.t; f is left
// evaluated at the result.
inline void closestFoot(const Ctrl2& c, const Vec2& x, Foot& f) {
  evalFoot(c, f.t, f);
  Foot g;
  for (int it = 0; it < kFootNewtonIterations; ++it) {
    const Vec2 r = f.P - x;
    const double fp = r.dot(f.d1);
    const double s2 = f.d1.squaredNorm();
    double df = s2 + r.dot(f.d2);
    // Away from a minimum (df small or negative) take a Gauss-Newton step instead.
    if (df <= kGaussNewtonSwitch * s2) df = s2;
    if (df <= 1e-300) break;
    double tn = std::clamp(f.t - fp / df, 0.0, 1.0);
    if (std::abs(tn - f.t) < 1e-10) break;
    const double dist0 = r.squaredNorm();
    evalFoot(c, tn, g);
    // Keep the step a descent of the squared distance.
    for (int h = 0; h < kFootHalvings && (g.P - x).squaredNorm() > dist0; ++h)
      evalFoot(c, 0.5 * (f.t + g.t), g);
    if ((g.P - x).squaredNorm() > dist0) break;
    const bool done = std::abs(g.t - f.t) < 1e-9;
    f = g;
    if (done) break;
  }
}

// Adds (w w^T) (x) E to the 8 x 8 block of the four control points of w (unknowns interleaved
// x, y), and w_i * e to the right-hand side: the quadratic form of a term |E^(1/2) (P(c) - X)|^2.
inline void addBlock(System& A, Rhs& rhs, int first, const double w[4], const Eigen::Matrix2d& E,
                     const Vec2& e) {
  const int o = 2 * first;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double ww = w[i] * w[j];
      A(o + 2 * i, o + 2 * j) += ww * E(0, 0);
      A(o + 2 * i, o + 2 * j + 1) += ww * E(0, 1);
      A(o + 2 * i + 1, o + 2 * j) += ww * E(1, 0);
      A(o + 2 * i + 1, o + 2 * j + 1) += ww * E(1, 1);
    }
    rhs[o + 2 * i] += w[i] * e.x();
    rhs[o + 2 * i + 1] += w[i] * e.y();
  }
}

// The planar data of a profile fit: points in the half-plane (radius, height) about their
// centroid, projected normals, and the frame that takes them back to 3D.
struct HalfPlaneData {
  std::vector<Vec2> X;
  std::vector<Vec2> N;
  Vec2 centroid = Vec2::Zero();
  Vec3 e1 = Vec3::UnitX();  // the half-plane's radial direction (theta = 0)
  double angleMin = 0, angleMax = 0;
};

HalfPlaneData toHalfPlane(const Line3& axis, const MatX3& points, const MatX3& normals) {
  HalfPlaneData h;
  const int n = static_cast<int>(points.rows());
  const Vec3 a = axis.direction.normalized();
  const bool withNormals = normals.rows() == n;
  h.X.resize(n);
  if (withNormals) h.N.resize(n);
  // theta = 0 at the mean radial direction, so that the angles of a region stay in (-pi, pi].
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec3 q = points.row(k).transpose() - axis.point;
    const Vec3 rad = q - q.dot(a) * a;
    const double rn = rad.norm();
    if (rn > 0) mean += rad / rn;
  }
  mean -= mean.dot(a) * a;
  if (mean.norm() < 1e-9 * std::max(1, n)) {
    mean = a.unitOrthogonal();
  }
  h.e1 = mean.normalized();
  const Vec3 e2 = a.cross(h.e1);
  h.angleMin = std::numeric_limits<double>::infinity();
  h.angleMax = -h.angleMin;
  for (int k = 0; k < n; ++k) {
    const Vec3 q = points.row(k).transpose() - axis.point;
    const double z = q.dot(a);
    const Vec3 rad = q - z * a;
    const double r = rad.norm();
    const Vec3 rdir = r > 0 ? Vec3(rad / r) : h.e1;
    h.X[k] = Vec2(r, z);
    const double th = std::atan2(rad.dot(e2), rad.dot(h.e1));
    h.angleMin = std::min(h.angleMin, th);
    h.angleMax = std::max(h.angleMax, th);
    if (withNormals) {
      const Vec3 nn = normals.row(k).transpose();
      h.N[k] = Vec2(nn.dot(rdir), nn.dot(a));
    }
  }
  if (n == 0) h.angleMin = h.angleMax = 0;
  for (const auto& x : h.X) h.centroid += x;
  if (n > 0) h.centroid /= n;
  for (auto& x : h.X) x -= h.centroid;
  return h;
}

// The initial parameters of the points: their principal direction (oriented away from the
// axis), their extent along it, and per point its parameter t_k by projection, in [0, 1].
struct PrincipalParameters {
  Vec2 dir;
  double smin = 0, extent = 0;
  std::vector<double> t;
};

PrincipalParameters principalParameters(const HalfPlaneData& h) {
  const int n = static_cast<int>(h.X.size());
  PrincipalParameters pp;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& x : h.X) cov += x * x.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Vec2 dir = es.eigenvectors().col(1);
  // v runs away from the axis (the radius does not depend on the axis' sign, so the result
  // follows rigid motions); a profile parallel to the axis runs along it.
  if (std::abs(dir.x()) > 1e-3 ? dir.x() < 0 : dir.y() < 0) dir = -dir;
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (const auto& x : h.X) {
    const double s = x.dot(dir);
    smin = std::min(smin, s);
    smax = std::max(smax, s);
  }
  const double extent = n > 0 ? smax - smin : 0.0;
  std::vector<double> t(n, 0.5);
  if (extent > 0)
    for (int k = 0; k < n; ++k) t[k] = (h.X[k].dot(dir) - smin) / extent;
  pp.dir = dir;
  pp.smin = smin;
  pp.extent = extent;
  pp.t = std::move(t);
  return pp;
}

// The quadratic program of one iteration of Eq. 4 over the m control points (unknowns
// interleaved x, y): A c = rhs, started from the smoothness term w_s F_s (Eq. 6) and a tiny
// ridge; its solution goes to ctrl.
struct ProfileSystem {
  const int m;
  System Smooth;  // F_s for the interleaved unknowns
  Ctrl2 ctrl;
  System A;
  Rhs rhs;
  Eigen::LDLT<System> ldlt;

  explicit ProfileSystem(int controlPoints)
      : m(controlPoints), ctrl(m, 2), A(2 * m, 2 * m), rhs(2 * m), ldlt(2 * m) {
    const Eigen::MatrixXd Sm = CubicBSpline::smoothnessMatrix(m);
    Smooth = System::Zero(2 * m, 2 * m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        Smooth(2 * i, 2 * j) = Sm(i, j);
        Smooth(2 * i + 1, 2 * j + 1) = Sm(i, j);
      }
  }
  // A = w_s F_s plus the ridge, rhs = 0.
  void reset(double ws, double extent) {
    A = ws * Smooth;
    A.diagonal().array() += 1e-14 * (1.0 + extent * extent);
    rhs.setZero();
  }
  // Solves into ctrl; false (ctrl unchanged) if the factorisation fails or the solution is not
  // finite.
  bool solve() {
    ldlt.compute(A);
    if (ldlt.info() != Eigen::Success) return false;
    Rhs c = ldlt.solve(rhs);
    if (!c.allFinite()) return false;
    for (int i = 0; i < m; ++i) ctrl.row(i) << c[2 * i], c[2 * i + 1];
    return true;
  }
};

// Closest points (warm-started) and the mean squared distance, delta_g.
double updateFeet(const Ctrl2& ctrl, const std::vector<Vec2>& X, std::vector<Foot>& foot) {
  const int n = static_cast<int>(X.size());
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    closestFoot(ctrl, X[k], foot[k]);
    sum += (foot[k].P - X[k]).squaredNorm();
  }
  return n > 0 ? sum / n : 0.0;
}

// Adds the terms of every point at its foot to the system: w_d e_dk (Eq. 13) and, with normals,
// w_n e_nk (Eq. 5) linearised at the current curve.
void addPointTerms(const HalfPlaneData& h, const std::vector<Foot>& foot, const Vec2& dir,
                   double lambda, bool withNormals, const ProfileFitOptions& options,
                   ProfileSystem& sys) {
  System& A = sys.A;
  Rhs& rhs = sys.rhs;
  const int n = static_cast<int>(h.X.size());
  for (int k = 0; k < n; ++k) {
    const Foot& f = foot[k];
    const Vec2& X = h.X[k];
    const double speed = f.d1.norm();
    const Vec2 T = speed > 0 ? Vec2(f.d1 / speed) : Vec2(dir);
    const Vec2 left(-T.y(), T.x());
    const double kappa =
        speed > 0 ? (f.d1.x() * f.d2.y() - f.d1.y() * f.d2.x()) / (speed * speed * speed) : 0.0;
    const Vec2 Nb = kappa >= 0 ? left : Vec2(-left);  // towards the centre of curvature
    const Vec2 D = X - f.P;
    const bool beyondEnd = (f.t <= 0.0 && D.dot(T) < 0) || (f.t >= 1.0 && D.dot(T) > 0);
    // Eq. 13 (Wang et al. 2006). The signed distance d is positive on the side of the centre
    // of curvature. d < 0: the curvature-based squared distance. d >= 0 (below rho, and
    // beyond the centre, where Eq. 13 has no case): the squared distance to the tangent line.
    // Low curvature is the limit rho -> infinity of the first case (d / (d - rho) -> 0),
    // written without dividing by the curvature. A point beyond an end of the curve, whose
    // closest point is the end point, keeps the full point distance so the ends do not slide.
    double alphaT;
    if (beyondEnd) {
      alphaT = 1.0;
    } else {
      const double d = D.dot(Nb), absK = std::abs(kappa);
      alphaT = d < 0 ? (-d * absK) / (1.0 - d * absK) : 0.0;
    }
    const Eigen::Matrix2d E = options.wd * (alphaT * T * T.transpose() + Nb * Nb.transpose());
    addBlock(A, rhs, f.first, f.w0, E, E * X);
    if (withNormals && speed > 0) {
      // Eq. 5 with T_k the unit tangent P'/|P'|, linearised at the current curve
      // (Gauss-Newton): T_k . N_k ~ T.N + (N.left)(left.P') / |P'|, linear in the control
      // points and blind to the speed along T, so a shorter tangent earns nothing.
      const Vec2& N = h.N[k];
      const Vec2 g = (lambda * N.dot(left) / speed) * left;
      const double beta = lambda * T.dot(N);
      addBlock(A, rhs, f.first, f.w1, options.wn * g * g.transpose(), (-options.wn * beta) * g);
    }
  }
}

// Back to 3D: the surface of revolution of the profile ctrl, which lies in the half-plane
// theta = 0 spanned by e1 and the axis, over the points' angle range (Fig. 4(e)).
void setSurface(const Line3& axis, const HalfPlaneData& h, const Ctrl2& ctrl,
                const std::vector<Foot>& foot, ProfileFit& fit) {
  const int m = static_cast<int>(ctrl.rows());
  const int n = static_cast<int>(foot.size());
  const Vec3 a = axis.direction.normalized();
  MatX3 c3(m, 3);
  for (int i = 0; i < m; ++i) {
    const Vec2 q = ctrl.row(i).transpose() + h.centroid;
    c3.row(i) = (axis.point + q.x() * h.e1 + q.y() * a).transpose();
  }
  fit.surface.axisPoint = axis.point;
  fit.surface.axisDir = a;
  fit.surface.profile = CubicBSpline(c3);
  fit.surface.angle0 = h.angleMin;
  fit.surface.angle1 = h.angleMax;
  // du x dv is sweep * r * (right normal of the profile in the half-plane); reverse u where that
  // disagrees with the given normals.
  if (!h.N.empty()) {
    double agree = 0;
    for (int k = 0; k < n; ++k) agree += h.N[k].dot(Vec2(foot[k].d1.y(), -foot[k].d1.x()));
    if (agree < 0) std::swap(fit.surface.angle0, fit.surface.angle1);
  }
}

}  // namespace

ProfileFit fitProfile(const Line3& axis, const MatX3& points, const MatX3& normals,
                      const ProfileFitOptions& options) {
  const int m = options.controlPoints;
  ROTPATCH_ASSERT(m >= 4 && m <= kMaxControlPoints, "profile control points must be in [4, 32]");
  ProfileFit fit;
  const int n = static_cast<int>(points.rows());
  HalfPlaneData h = toHalfPlane(axis, points, normals);
  const bool withNormals = !h.N.empty() && options.wn > 0;

  // Initial profile: the points ordered along their principal direction, parameters by
  // projection onto it, then a least-squares fit with the smoothness term.
  const PrincipalParameters pp = principalParameters(h);
  const Vec2& dir = pp.dir;
  const double smin = pp.smin, extent = pp.extent;
  ProfileSystem sys(m);
  // Length of the tangent vector T_k of Eq. 5: T_k = P'(t_k) * lambda / |P'(t_k)| at the curve
  // of the previous iteration, lambda the length of one knot span of the initial curve. So
  // T_k . N_k = lambda sin(angle between curve and point set), e_nk is the squared offset of the
  // tangent line over one knot span: a squared distance like e_dk, invariant under scaling, and
  // T_k stays linear in the control points within an iteration.
  const double lambda = extent / (m - 3);

  // Start: point distance at the projected parameters. With fewer points than control points
  // the smoothness term keeps the system definite.
  std::vector<Foot> foot(n);
  sys.reset(options.ws, extent);
  const Eigen::Matrix2d wdI = options.wd * Eigen::Matrix2d::Identity();
  for (int k = 0; k < n; ++k) {
    const BasisWeights b = CubicBSpline::basis(m, pp.t[k], 0);
    addBlock(sys.A, sys.rhs, b.first, b.w.data(), wdI, options.wd * h.X[k]);
    foot[k].t = pp.t[k];
  }
  if (!sys.solve()) {
    for (int i = 0; i < m; ++i)
      sys.ctrl.row(i) = (smin + extent * (i - 1.0) / (m - 3)) * dir.transpose();
  }

  // Iterations: feet, then the quadratic program at them, until delta_g settles.
  double delta = updateFeet(sys.ctrl, h.X, foot);
  const double floorAbs = 1e-24 * (1.0 + extent * extent);
  int it = 0;
  for (; it < options.maxIterations && n > 0; ++it) {
    sys.reset(options.ws, extent);
    addPointTerms(h, foot, dir, lambda, withNormals, options, sys);
    if (!sys.solve()) break;
    const double next = updateFeet(sys.ctrl, h.X, foot);
    const double change = std::abs(next - delta);
    delta = next;
    if (change <= options.tolerance * delta + floorAbs) {
      ++it;
      break;
    }
  }
  fit.iterations = it;
  fit.deltaG = delta;
  setSurface(axis, h, sys.ctrl, foot, fit);
  return fit;
}

GeneralFitInput makeGeneralFitInput(const TriMesh& mesh, const std::vector<int>& faces,
                                    std::vector<int>* vertexIds) {
  GeneralFitInput in;
  std::vector<int> all;
  const std::vector<int>* fs = &faces;
  if (faces.empty()) {
    all.resize(mesh.n_faces());
    for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
    fs = &all;
  }
  const int nf = static_cast<int>(fs->size());
  in.faceCenters.resize(nf, 3);
  in.faceNormals.resize(nf, 3);
  std::vector<int> local(mesh.n_vertices(), -1);
  std::vector<int> ids;
  std::vector<Vec3> vn;
  for (int i = 0; i < nf; ++i) {
    const auto fh = mesh.face_handle(static_cast<unsigned>((*fs)[i]));
    Vec3 p[3];
    int j = 0;
    int vid[3];
    for (auto v : mesh.fv_range(fh)) {
      if (j < 3) {
        p[j] = toEigen(mesh.point(v));
        vid[j] = v.idx();
      }
      ++j;
    }
    const Vec3 cr = (p[1] - p[0]).cross(p[2] - p[0]);  // twice the area times the normal
    const double len = cr.norm();
    in.faceCenters.row(i) = ((p[0] + p[1] + p[2]) / 3.0).transpose();
    in.faceNormals.row(i) = (len > 0 ? Vec3(cr / len) : Vec3::Zero()).transpose();
    for (int k = 0; k < 3; ++k) {
      int& l = local[vid[k]];
      if (l < 0) {
        l = static_cast<int>(ids.size());
        ids.push_back(vid[k]);
        vn.push_back(Vec3::Zero());
      }
      vn[l] += cr;
    }
  }
  const int nv = static_cast<int>(ids.size());
  in.vertices.resize(nv, 3);
  in.vertexNormals.resize(nv, 3);
  for (int l = 0; l < nv; ++l) {
    in.vertices.row(l) =
        toEigen(mesh.point(mesh.vertex_handle(static_cast<unsigned>(ids[l])))).transpose();
    const double len = vn[l].norm();
    in.vertexNormals.row(l) = (len > 0 ? Vec3(vn[l] / len) : Vec3::Zero()).transpose();
  }
  if (vertexIds) *vertexIds = std::move(ids);
  return in;
}

GeneralFit fitGeneral(const GeneralFitInput& input, const GeneralFitOptions& options) {
  GeneralFit g;
  g.axis = fitAxis(input.faceCenters, input.faceNormals, options.axis);
  if (!g.axis.valid) {
    g.deltaG = g.profile.deltaG = std::numeric_limits<double>::infinity();
    return g;
  }
  g.profile = fitProfile(g.axis.axis, input.vertices, input.vertexNormals, options.profile);
  g.deltaG = g.profile.deltaG;
  if (options.uniqueness) {
    const auto axes = typicalAxes(input.faceCenters, input.faceNormals, options.axis);
    double lo = g.deltaG, hi = g.deltaG;
    for (int k = 1; k < 3; ++k) {
      const double e =
          fitProfile(axes[k], input.vertices, input.vertexNormals, options.profile).deltaG;
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    g.uniqueness = hi / std::max(lo, options.uniquenessFloor);
  }
  return g;
}

}  // namespace rotpatch::geometry

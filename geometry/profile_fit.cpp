#include "geometry/profile_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/status.h"

namespace rotpatch {

namespace {

constexpr int kMaxControlPoints = 32;
using Ctrl2 = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxControlPoints, 2>;
using System = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxControlPoints,
                             2 * kMaxControlPoints>;
using Rhs = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxControlPoints, 1>;
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;

Vec2 apply(const Ctrl2& c, const BasisWeights& b) {
  Vec2 p = Vec2::Zero();
  for (int i = 0; i < 4; ++i) p += b.w[i] * c.row(b.first + i).transpose();
  return p;
}

// Closest parameter on the 2D curve by safeguarded Newton from a warm start t.
double closestParameter2(const Ctrl2& c, const Vec2& x, double t) {
  const int m = static_cast<int>(c.rows());
  for (int it = 0; it < 10; ++it) {
    const Vec2 p = apply(c, CubicBSpline::basis(m, t, 0));
    const Vec2 d = apply(c, CubicBSpline::basis(m, t, 1));
    const Vec2 dd = apply(c, CubicBSpline::basis(m, t, 2));
    const Vec2 r = p - x;
    const double f = r.dot(d);
    double df = d.squaredNorm() + r.dot(dd);
    // Away from a minimum (df <= 0) fall back to a gradient step of Gauss-Newton length.
    if (df <= 0.1 * d.squaredNorm()) df = d.squaredNorm();
    if (df <= 1e-300) break;
    double tn = std::clamp(t - f / df, 0.0, 1.0);
    // Keep the step a descent of the squared distance.
    double dist0 = r.squaredNorm();
    for (int h = 0; h < 6; ++h) {
      const double dn = (apply(c, CubicBSpline::basis(m, tn, 0)) - x).squaredNorm();
      if (dn <= dist0) break;
      tn = 0.5 * (t + tn);
    }
    const bool done = std::abs(tn - t) < 1e-11;
    t = tn;
    if (done) break;
  }
  return t;
}

// Adds weight * (g . c - beta)^2 for one direction e at the basis b: g has the entries
// b.w[i] * e (interleaved x, y), so the update touches the 8 x 8 block of the 4 control points.
inline void addTerm(System& A, Rhs& rhs, const BasisWeights& b, const Vec2& e, double scale,
                    double beta, double weight) {
  Vec8 g;
  for (int i = 0; i < 4; ++i) {
    g[2 * i] = scale * b.w[i] * e.x();
    g[2 * i + 1] = scale * b.w[i] * e.y();
  }
  const int o = 2 * b.first;
  A.block<8, 8>(o, o).noalias() += (weight * g) * g.transpose();
  rhs.segment<8>(o) += (weight * beta) * g;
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
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& x : h.X) cov += x * x.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Vec2 dir = es.eigenvectors().col(1);
  // Orient along increasing height, then increasing radius, so the result is deterministic.
  if (dir.y() < -1e-12 || (std::abs(dir.y()) <= 1e-12 && dir.x() < 0)) dir = -dir;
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

  const Eigen::MatrixXd Sm = CubicBSpline::smoothnessMatrix(m);
  System Smooth = System::Zero(2 * m, 2 * m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      Smooth(2 * i, 2 * j) = Sm(i, j);
      Smooth(2 * i + 1, 2 * j + 1) = Sm(i, j);
    }
  // Length of the tangent vector T_k of Eq. 5: T_k = P'(t_k) * lambda / |P'(t_k)| at the curve
  // of the previous iteration, lambda the length of one knot span of the initial curve. So
  // T_k . N_k = lambda sin(angle between curve and point set), e_nk is the squared offset of the
  // tangent line over one knot span: a squared distance like e_dk, invariant under scaling, and
  // T_k stays linear in the control points within an iteration.
  const double lambda = extent / (m - 3);

  Ctrl2 ctrl(m, 2);
  System A(2 * m, 2 * m);
  Rhs rhs(2 * m);
  Eigen::LDLT<System> ldlt(2 * m);
  auto solve = [&]() -> bool {
    ldlt.compute(A);
    if (ldlt.info() != Eigen::Success) return false;
    Rhs c = ldlt.solve(rhs);
    if (!c.allFinite()) return false;
    for (int i = 0; i < m; ++i) ctrl.row(i) << c[2 * i], c[2 * i + 1];
    return true;
  };

  // Start: point distance (Eq. 13 with the tangential term at full weight) at the projected
  // parameters. With fewer points than control points the smoothness term keeps it defined.
  A = options.ws * Smooth;
  A.diagonal().array() += 1e-14 * (1.0 + extent * extent);
  rhs.setZero();
  for (int k = 0; k < n; ++k) {
    const BasisWeights b = CubicBSpline::basis(m, t[k], 0);
    addTerm(A, rhs, b, Vec2::UnitX(), 1.0, h.X[k].x(), options.wd);
    addTerm(A, rhs, b, Vec2::UnitY(), 1.0, h.X[k].y(), options.wd);
  }
  if (!solve()) {
    for (int i = 0; i < m; ++i) ctrl.row(i) = (smin + extent * (i - 1.0) / (m - 3)) * dir.transpose();
  }

  auto meanSquaredDistance = [&]() {
    double sum = 0;
    for (int k = 0; k < n; ++k) {
      t[k] = closestParameter2(ctrl, h.X[k], t[k]);
      sum += (apply(ctrl, CubicBSpline::basis(m, t[k], 0)) - h.X[k]).squaredNorm();
    }
    return n > 0 ? sum / n : 0.0;
  };

  double delta = meanSquaredDistance();
  const double floorAbs = 1e-24 * (1.0 + extent * extent);
  int it = 0;
  for (; it < options.maxIterations && n > 0; ++it) {
    A = options.ws * Smooth;
    A.diagonal().array() += 1e-14 * (1.0 + extent * extent);
    rhs.setZero();
    for (int k = 0; k < n; ++k) {
      const BasisWeights b0 = CubicBSpline::basis(m, t[k], 0);
      const BasisWeights b1 = CubicBSpline::basis(m, t[k], 1);
      const BasisWeights b2 = CubicBSpline::basis(m, t[k], 2);
      const Vec2 P = apply(ctrl, b0), d1 = apply(ctrl, b1), d2 = apply(ctrl, b2);
      const Vec2& X = h.X[k];
      const double speed = d1.norm();
      Vec2 T = speed > 0 ? Vec2(d1 / speed) : Vec2(dir);
      const Vec2 left(-T.y(), T.x());
      const double kappa = speed > 0 ? (d1.x() * d2.y() - d1.y() * d2.x()) / (speed * speed * speed)
                                     : 0.0;
      const Vec2 Nb = kappa >= 0 ? left : Vec2(-left);  // towards the centre of curvature
      const double absK = std::abs(kappa);
      const Vec2 D = X - P;
      const bool beyondEnd = (t[k] <= 0.0 && D.dot(T) < 0) || (t[k] >= 1.0 && D.dot(T) > 0);
      // Eq. 13 (Wang et al. 2006). The signed distance d is positive on the side of the centre
      // of curvature. d < 0: the squared-distance approximation. 0 <= d (< rho, and beyond,
      // where Eq. 13 has no case): the squared distance to the tangent line. Low curvature is
      // the limit rho -> infinity of the first case (d / (d - rho) -> 0), written so that it
      // needs no division by the curvature. A point beyond an end of the curve, whose closest
      // point is the end point, keeps the full point distance so that the ends do not slide.
      double alphaT;
      if (beyondEnd) {
        alphaT = 1.0;
      } else {
        const double d = D.dot(Nb);
        alphaT = d < 0 ? (-d * absK) / (1.0 - d * absK) : 0.0;
      }
      if (alphaT > 0) addTerm(A, rhs, b0, T, 1.0, T.dot(X), options.wd * alphaT);
      addTerm(A, rhs, b0, Nb, 1.0, Nb.dot(X), options.wd);
      if (withNormals && speed > 0) {
        // Eq. 5: (T_k . N_k)^2 with T_k = P'(t_k) lambda / |P'(t_k)|.
        addTerm(A, rhs, b1, h.N[k], lambda / speed, 0.0, options.wn);
      }
    }
    if (!solve()) break;
    const double next = meanSquaredDistance();
    const double change = std::abs(next - delta);
    delta = next;
    if (change <= options.tolerance * delta + floorAbs) {
      ++it;
      break;
    }
  }
  fit.iterations = it;
  fit.deltaG = delta;

  // Back to 3D: the profile lies in the half-plane theta = 0 spanned by e1 and the axis.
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
    in.vertices.row(l) = toEigen(mesh.point(mesh.vertex_handle(static_cast<unsigned>(ids[l])))).transpose();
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

}  // namespace rotpatch

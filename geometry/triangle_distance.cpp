#include "geometry/triangle_distance.h"

#include <algorithm>
#include <limits>

namespace rotpatch {

Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (!(l2 > 0)) return a;
  const double t = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
  return a + t * ab;
}

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Vec3(a + (d1 / den) * ab) : a;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Vec3(a + (d2 / den) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Vec3(b + ((d4 - d3) / den) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // Degenerate: the best of the three edges.
    Vec3 best = closestPointOnSegment(p, a, b);
    for (const Vec3& q : {closestPointOnSegment(p, b, c), closestPointOnSegment(p, c, a)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}

Vec3 closestPointOnPolyline(const Vec3& p, const MatX3& poly, Vec3* tangent) {
  if (tangent) tangent->setZero();
  if (poly.rows() == 1) return poly.row(0).transpose();
  Vec3 best = poly.row(0).transpose();
  double bestD = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i + 1 < poly.rows(); ++i) {
    Vec3 q = closestPointOnSegment(p, poly.row(i).transpose(), poly.row(i + 1).transpose());
    double d = (q - p).squaredNorm();
    if (d < bestD) {
      bestD = d;
      best = q;
      if (tangent) {
        Vec3 t = (poly.row(i + 1) - poly.row(i)).transpose();
        *tangent = t.norm() > 0 ? Vec3(t.normalized()) : Vec3::Zero();
      }
    }
  }
  return best;
}

}  // namespace rotpatch

#include "exporters/part_solids.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rotpatch::exporters {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A convex polyhedron {x : n_k . (x - c) <= h}: per plane its face polygon (counter-clockwise
/// seen from outside), empty for planes that touch it in less than a face.
Status convexPolyhedron(const Vec3& c, const std::vector<Vec3>& normals,
                        const std::vector<double>& dist, std::vector<std::vector<Vec3>>& faces) {
  const size_t P = normals.size();
  const double h = *std::max_element(dist.begin(), dist.end());
  const double eps = 1e-9 * h;
  std::vector<Vec3> verts;
  for (size_t i = 0; i < P; ++i)
    for (size_t j = i + 1; j < P; ++j)
      for (size_t k = j + 1; k < P; ++k) {
        Mat3 A;
        A.row(0) = normals[i];
        A.row(1) = normals[j];
        A.row(2) = normals[k];
        if (std::abs(A.determinant()) < 1e-9) continue;
        const Vec3 x = A.inverse() * Vec3(dist[i], dist[j], dist[k]);
        bool inside = true;
        for (size_t q = 0; q < P && inside; ++q) inside = normals[q].dot(x) <= dist[q] + eps;
        if (!inside) continue;
        if (x.norm() > 100.0 * h) return Status::invalidInput("the node's hub is unbounded");
        bool known = false;
        for (const Vec3& v : verts) known = known || (v - x).norm() <= 1e3 * eps;
        if (!known) verts.push_back(x);
      }
  faces.assign(P, {});
  int count = 0;
  for (size_t q = 0; q < P; ++q) {
    std::vector<Vec3> on;
    for (const Vec3& v : verts)
      if (std::abs(normals[q].dot(v) - dist[q]) <= 1e3 * eps) on.push_back(v);
    if (on.size() < 3) continue;
    Vec3 m = Vec3::Zero();
    for (const Vec3& v : on) m += v;
    m /= static_cast<double>(on.size());
    const Vec3 u = normals[q].unitOrthogonal(), w = normals[q].cross(u);
    std::vector<std::pair<double, Vec3>> order;
    for (const Vec3& v : on) order.push_back({std::atan2((v - m).dot(w), (v - m).dot(u)), v});
    std::sort(order.begin(), order.end(),
              [](const auto& l, const auto& r) { return l.first < r.first; });
    for (const auto& ov : order) faces[q].push_back(c + ov.second);
    ++count;
  }
  if (count < 4) return Status::invalidInput("the node's hub is degenerate");
  return Status::ok();
}

}  // namespace

Result<NodeHub> nodeHub(const StepPrototype& p, const StepOptions& o) {
  const BeamSection& sec = o.beamSection;
  NodeHub hub;
  hub.centre = p.nodePosition;
  hub.normal = p.nodeNormal.normalized();
  const Vec3& n = hub.normal;
  if (!n.allFinite()) return Status::invalidInput("a node without a normal");
  for (const Vec3& d : p.nodeDirections) {
    if (!(d.norm() > 0.5)) return Status::invalidInput("a node member without a direction");
    hub.directions.push_back(d.normalized());
  }
  const auto& dirs = hub.directions;
  for (size_t k = 0; k < dirs.size(); ++k) {
    Vec3 off = k < p.nodeSpigotOffsets.size() ? p.nodeSpigotOffsets[k] : Vec3::Zero();
    off -= off.dot(dirs[k]) * dirs[k];
    hub.spigotOffsets.push_back(off);
  }
  // One facet normal to each member at distance h, closed by facets along +-n and two tangent
  // directions where no member is near. h is large enough for each member's section to fit
  // inside its facet.
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  constexpr double kClose = 0.7;  // radians: closing facets nearer a member are left out
  hub.facetNormals = dirs;
  for (const Vec3& q : {e1, Vec3(-e1), e2, Vec3(-e2), n, Vec3(-n)}) {
    bool near = false;
    for (const Vec3& d : dirs) near = near || std::acos(std::clamp(q.dot(d), -1.0, 1.0)) < kClose;
    if (!near) hub.facetNormals.push_back(q);
  }
  double minAngle = kPi;
  for (size_t i = 0; i < dirs.size(); ++i)
    for (size_t k = 0; k < hub.facetNormals.size(); ++k)
      if (k != i)
        minAngle = std::min(minAngle,
                            std::acos(std::clamp(dirs[i].dot(hub.facetNormals[k]), -1.0, 1.0)));
  if (minAngle < 1e-2) return Status::invalidInput("two members of the node point the same way");
  // Round spigots of half the section's smaller extent, thinner where members are close so that
  // each fits on its facet (a facet reaches h tan(angle / 2) from its centre towards a
  // neighbour's).
  const double rho =
      0.5 * (sec.shape == BeamSection::Shape::kCircular ? sec.diameterMm
                                                        : std::min(sec.widthMm, sec.heightMm));
  const double h = p.hubRadiusMm > 0   ? p.hubRadiusMm
                   : o.hubRadiusMm > 0 ? o.hubRadiusMm
                                       : 0.75 * sec.size() + 10.0;
  const double scale = std::min(0.5, 0.98 * h * std::tan(0.5 * minAngle) / rho);
  if (scale < 0.02) return Status::invalidInput("two members of the node are too close for stubs");
  hub.facetDistanceMm = h;
  hub.spigotLengthMm = p.spigotLengthMm > 0 ? p.spigotLengthMm
                       : o.stubLengthMm > 0 ? o.stubLengthMm
                                            : 0.5 * h;
  hub.spigotRadiusMm = scale * rho;
  std::vector<double> dist(hub.facetNormals.size(), h);
  if (p.hubRadiusMm > 0) {
    // The connection model's hubs are tight: each closing facet touches the members' sections
    // where they meet their facets (a section's support in the facet's direction, its z along the
    // node normal made normal to the member), never beyond h. A hub then stays under its panels
    // and clear of its neighbours' hubs.
    const double hw = 0.5 * (sec.shape == BeamSection::Shape::kCircular ? sec.diameterMm
                                                                          : sec.widthMm);
    const double hh = 0.5 * (sec.shape == BeamSection::Shape::kCircular ? sec.diameterMm
                                                                          : sec.heightMm);
    for (size_t q = dirs.size(); q < dist.size(); ++q) {
      const Vec3& m = hub.facetNormals[q];
      double reach = 0.0;
      for (size_t k = 0; k < dirs.size(); ++k) {
        const Vec3& d = dirs[k];
        Vec3 z = n - n.dot(d) * d;
        z = z.norm() > 1e-6 ? Vec3(z.normalized()) : d.unitOrthogonal();
        const Vec3 y = z.cross(d);
        const Vec3 u = m - m.dot(d) * d;
        const double support = sec.shape == BeamSection::Shape::kCircular
                                   ? hw * u.norm()
                                   : hw * std::abs(u.dot(y)) + hh * std::abs(u.dot(z));
        reach = std::max(reach, h * d.dot(m) + hub.spigotOffsets[k].dot(m) + support);
      }
      dist[q] = std::min(h, std::max(reach * 1.001, 0.1 * h));
    }
  }
  // The connection model's caps: the hub's top cut to the undersides of its panels.
  for (size_t k = 0; k < p.hubCapNormals.size() && k < p.hubCapDistancesMm.size(); ++k) {
    hub.facetNormals.push_back(p.hubCapNormals[k].normalized());
    dist.push_back(p.hubCapDistancesMm[k]);
  }
  ROTPATCH_RETURN_IF_ERROR(convexPolyhedron(hub.centre, hub.facetNormals, dist, hub.facets));
  for (size_t k = 0; k < dirs.size(); ++k)
    if (hub.facets[k].empty())
      return Status::invalidInput("a member's facet is missing from the hub");
  // Spigots moved aside with their members (crossing diagonals) stay inside their facets: the
  // radius no more than 0.9 of the least distance of a spigot's axis from its facet's edges.
  bool moved = false;
  for (const Vec3& off : hub.spigotOffsets) moved = moved || off.norm() > 0;
  if (moved) {
    double room = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < dirs.size(); ++k) {
      const Vec3 base = hub.centre + h * dirs[k] + hub.spigotOffsets[k];
      const auto& f = hub.facets[k];
      for (size_t i = 0; i < f.size(); ++i) {
        const Vec3 e = f[(i + 1) % f.size()] - f[i];
        const Vec3 left = dirs[k].cross(e);
        if (!(left.norm() > 0)) continue;
        room = std::min(room, (base - f[i]).dot(left.normalized()));
      }
    }
    if (!(room > 0.02 * rho))
      return Status::invalidInput("a member moved aside leaves its spigot off the hub's facet");
    hub.spigotRadiusMm = std::min(hub.spigotRadiusMm, 0.9 * room);
  }
  return hub;
}

Status memberAxes(const StepPrototype& p, Vec3& x, Vec3& y, Vec3& z, double& L) {
  const Vec3 a = p.beamEnds[0], b = p.beamEnds[1];
  L = (b - a).norm();
  if (!(L > 1e-6)) return Status::invalidInput("a member of zero length");
  x = (b - a) / L;
  z = p.beamFrame.col(2) - p.beamFrame.col(2).dot(x) * x;
  if (z.norm() < 1e-9) z = x.unitOrthogonal();
  z.normalize();
  y = z.cross(x);
  return Status::ok();
}

std::vector<Vec2> sectionOutline(const BeamSection& sec, int sides) {
  if (sec.shape == BeamSection::Shape::kRectangular) {
    const double hw = 0.5 * sec.widthMm, hh = 0.5 * sec.heightMm;
    return {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}};
  }
  const double r = 0.5 * sec.diameterMm / std::cos(kPi / sides);
  std::vector<Vec2> out;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * kPi * (k + 0.5) / sides;
    out.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return out;
}

Result<std::array<std::vector<Vec3>, 2>> memberPrism(const StepPrototype& p,
                                                     const std::vector<Vec2>& outline,
                                                     const BeamSection& sec) {
  Vec3 x, y, z;
  double L;
  ROTPATCH_RETURN_IF_ERROR(memberAxes(p, x, y, z, L));
  const Vec3 a = p.beamEnds[0];
  Vec3 n[2];
  for (int e = 0; e < 2; ++e) {
    n[e] = p.beamCuts[e].normal;
    if (!(n[e].norm() > 0.5)) return Status::invalidInput("an end cut without a normal");
    n[e].normalize();
    if (std::abs(n[e].dot(x)) < 1e-6)
      return Status::invalidInput("an end cut parallel to the member");
  }
  std::array<std::vector<Vec3>, 2> P;
  double worst = 0;
  const Vec3 m = n[1] / x.dot(n[1]) - n[0] / x.dot(n[0]);
  bool crossed = false;
  for (const Vec2& o2 : outline) {
    const Vec3 off = o2.x() * y + o2.y() * z;
    const Vec3 q = a + off;
    double s[2];
    for (int e = 0; e < 2; ++e) {
      s[e] = (p.beamCuts[e].point - q).dot(n[e]) / x.dot(n[e]);
      P[e].push_back(q + s[e] * x);
    }
    crossed = crossed || !(s[1] - s[0] > 1e-6);
    worst = std::max(worst, off.dot(m));
  }
  if (crossed) {
    // The corners' lengths between the cuts are D - off . m (D on the centreline), linear in the
    // section's size: the largest section of the same proportions that fits.
    const double D = (p.beamCuts[1].point - a).dot(n[1]) / x.dot(n[1]) -
                     (p.beamCuts[0].point - a).dot(n[0]) / x.dot(n[0]);
    const double f = worst > 0 && D > 0 ? D / worst : 0.0;
    char buf[320];
    if (sec.shape == BeamSection::Shape::kCircular)
      std::snprintf(buf, sizeof buf,
                    "the section circle:%g is too large for this member (%.0f mm long on its axis, "
                    "its end cuts cross inside it); at most circle:%.0f fits",
                    sec.diameterMm, D, std::floor(f * sec.diameterMm * 0.999));
    else
      std::snprintf(buf, sizeof buf,
                    "the beam section %g x %g mm is too large for this member (%.0f mm long on "
                    "its axis, its end cuts cross inside it); at most %.0f x %.0f mm fits",
                    sec.widthMm, sec.heightMm, D, std::floor(f * sec.widthMm * 0.999),
                    std::floor(f * sec.heightMm * 0.999));
    return Status::invalidInput(buf);
  }
  return P;
}

std::vector<Vec3> panelGrid(const StepPrototype& p, int n) {
  if (p.panel.corners.size() != 4) return p.panel.corners;
  fabrication::PanelSurface s = p.panel;
  s.offsetMm = 0.0;
  std::vector<Vec3> g;
  g.reserve(static_cast<size_t>((n + 1) * (n + 1)));
  for (int b = 0; b <= n; ++b)
    for (int a = 0; a <= n; ++a) g.push_back(s.point(static_cast<double>(a) / n, static_cast<double>(b) / n));
  if (p.panel.offsetMm == 0.0) return g;
  // The offset along the surface normal turned to the front (as the STEP offset surface).
  std::vector<Vec3> out(g.size());
  auto at = [&](int a, int b) { return g[static_cast<size_t>(b * (n + 1) + a)]; };
  for (int b = 0; b <= n; ++b)
    for (int a = 0; a <= n; ++a) {
      const Vec3 du = at(std::min(a + 1, n), b) - at(std::max(a - 1, 0), b);
      const Vec3 dv = at(a, std::min(b + 1, n)) - at(a, std::max(b - 1, 0));
      Vec3 nrm = du.cross(dv);
      if (nrm.dot(p.panelFront) < 0) nrm = -nrm;
      out[static_cast<size_t>(b * (n + 1) + a)] =
          at(a, b) + (nrm.norm() > 0 ? Vec3(p.panel.offsetMm * nrm.normalized()) : Vec3::Zero());
    }
  return out;
}

}  // namespace rotpatch::exporters

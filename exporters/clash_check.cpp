#include "exporters/clash_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "exporters/part_solids.h"

namespace rotpatch::exporters {

namespace {

void addDirection(std::vector<Vec3>& dirs, const Vec3& v) {
  const double n = v.norm();
  if (!(n > 1e-12)) return;
  const Vec3 u = v / n;
  for (const Vec3& d : dirs)
    if (std::abs(d.dot(u)) > 1.0 - 1e-10) return;
  dirs.push_back(u);
}

void updateBox(ConvexPiece& p) {
  p.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  p.hi = -p.lo;
  for (const Vec3& v : p.vertices) {
    p.lo = p.lo.cwiseMin(v);
    p.hi = p.hi.cwiseMax(v);
  }
}

bool boxesOverlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi,
                  double pad) {
  for (int k = 0; k < 3; ++k)
    if (alo[k] > bhi[k] + pad || blo[k] > ahi[k] + pad) return false;
  return true;
}

/// A prism along `axis` from `base` over `length` on a polygon (offsets u, v in the plane).
ConvexPiece spigotPiece(const Vec3& base, const Vec3& axis, double radius, double length) {
  const Vec3 u = axis.unitOrthogonal(), v = axis.cross(u);
  BeamSection circle;
  circle.shape = BeamSection::Shape::kCircular;
  circle.diameterMm = 2 * radius;
  std::vector<Vec3> near, far;
  for (const Vec2& o : sectionOutline(circle, 12)) {
    near.push_back(base + o.x() * u + o.y() * v);
    far.push_back(near.back() + length * axis);
  }
  std::vector<std::vector<Vec3>> faces{near, far};
  for (size_t k = 0; k < near.size(); ++k) {
    const size_t l = (k + 1) % near.size();
    faces.push_back({near[k], near[l], far[l], far[k]});
  }
  ConvexPiece p = convexPiece(faces);
  p.spigot = axis;
  return p;
}

}  // namespace

ConvexPiece convexPiece(const std::vector<std::vector<Vec3>>& faces) {
  ConvexPiece p;
  for (const auto& f : faces) {
    Vec3 nn = Vec3::Zero();
    for (size_t k = 0; k < f.size(); ++k) {
      const Vec3& a = f[k];
      const Vec3& b = f[(k + 1) % f.size()];
      nn += a.cross(b);
      addDirection(p.edges, b - a);
      bool known = false;
      for (const Vec3& v : p.vertices) known = known || (v - a).squaredNorm() < 1e-18;
      if (!known) p.vertices.push_back(a);
    }
    addDirection(p.normals, nn);
  }
  updateBox(p);
  return p;
}

ConvexPiece movedPiece(const ConvexPiece& piece, const Mat3& R, const Vec3& t) {
  ConvexPiece p;
  p.vertices.reserve(piece.vertices.size());
  for (const Vec3& v : piece.vertices) p.vertices.push_back(R * v + t);
  for (const Vec3& n : piece.normals) p.normals.push_back(R * n);
  for (const Vec3& e : piece.edges) p.edges.push_back(R * e);
  p.spigot = R * piece.spigot;
  updateBox(p);
  return p;
}

double penetrationDepth(const ConvexPiece& a, const ConvexPiece& b) {
  double depth = std::numeric_limits<double>::infinity();
  auto test = [&](const Vec3& axis) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin;
    double bmin = amin, bmax = -amin;
    for (const Vec3& v : a.vertices) {
      const double x = v.dot(axis);
      amin = std::min(amin, x);
      amax = std::max(amax, x);
    }
    for (const Vec3& v : b.vertices) {
      const double x = v.dot(axis);
      bmin = std::min(bmin, x);
      bmax = std::max(bmax, x);
    }
    depth = std::min(depth, std::min(amax - bmin, bmax - amin));
    return depth > 0;
  };
  for (const Vec3& n : a.normals)
    if (!test(n)) return 0.0;
  for (const Vec3& n : b.normals)
    if (!test(n)) return 0.0;
  for (const Vec3& ea : a.edges)
    for (const Vec3& eb : b.edges) {
      const Vec3 c = ea.cross(eb);
      const double n = c.norm();
      if (n < 1e-6) continue;
      if (!test(c / n)) return 0.0;
    }
  return std::isfinite(depth) ? std::max(0.0, depth) : 0.0;
}

std::vector<ConvexPiece> prototypePieces(const StepPrototype& p, const StepOptions& o,
                                         int panelCells) {
  std::vector<ConvexPiece> out;
  switch (p.kind) {
    case StepShapeKind::kBeam: {
      auto prism = memberPrism(p, sectionOutline(o.beamSection, 12), o.beamSection);
      if (!prism) return out;
      const auto& P = prism.value();
      std::vector<std::vector<Vec3>> faces{P[0], P[1]};
      for (size_t k = 0; k < P[0].size(); ++k) {
        const size_t l = (k + 1) % P[0].size();
        faces.push_back({P[0][k], P[0][l], P[1][l], P[1][k]});
      }
      out.push_back(convexPiece(faces));
      break;
    }
    case StepShapeKind::kNode: {
      auto hub = nodeHub(p, o);
      if (!hub) return out;
      std::vector<std::vector<Vec3>> faces;
      for (const auto& f : hub->facets)
        if (!f.empty()) faces.push_back(f);
      out.push_back(convexPiece(faces));
      for (size_t k = 0; k < hub->directions.size(); ++k) {
        const Vec3& d = hub->directions[k];
        out.push_back(spigotPiece(hub->centre + hub->facetDistanceMm * d + hub->spigotOffsets[k], d,
                                  hub->spigotRadiusMm, hub->spigotLengthMm));
      }
      break;
    }
    case StepShapeKind::kPanel: {
      const int n = std::max(1, panelCells);
      const std::vector<Vec3> g = panelGrid(p, n);
      std::vector<std::array<Vec3, 3>> tris;
      if (p.panel.corners.size() != 4) {
        for (size_t k = 1; k + 1 < g.size(); ++k) tris.push_back({g[0], g[k], g[k + 1]});
      } else {
        auto at = [&](int a, int b) { return g[static_cast<size_t>(b * (n + 1) + a)]; };
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a) {
            tris.push_back({at(a, b), at(a + 1, b), at(a + 1, b + 1)});
            tris.push_back({at(a, b), at(a + 1, b + 1), at(a, b + 1)});
          }
      }
      const double t = o.panelThicknessMm;
      for (const auto& tri : tris) {
        if (t <= 0) {
          out.push_back(convexPiece({{tri[0], tri[1], tri[2]}}));
          continue;
        }
        Vec3 nrm = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
        if (!(nrm.norm() > 0)) continue;
        nrm.normalize();
        if (nrm.dot(p.panelFront) < 0) nrm = -nrm;
        std::vector<Vec3> top{tri[0], tri[1], tri[2]}, bottom;
        for (const Vec3& q : top) bottom.push_back(q - t * nrm);
        std::vector<std::vector<Vec3>> faces{top, bottom};
        for (int k = 0; k < 3; ++k) {
          const int l = (k + 1) % 3;
          faces.push_back({top[k], top[l], bottom[l], bottom[k]});
        }
        out.push_back(convexPiece(faces));
      }
      break;
    }
  }
  return out;
}

void checkClashes(const fabrication::FabricationModel& model, const StepParts& parts,
                  const StepOptions& stepOptions, const std::vector<int>& failed,
                  const ClashOptions& options, ExportChecks& checks) {
  const auto t0 = std::chrono::steady_clock::now();
  const double tol = options.contactToleranceMm;
  std::vector<char> skip(parts.prototypes.size(), 0);
  for (int f : failed)
    if (f >= 0 && f < static_cast<int>(skip.size())) skip[f] = 1;
  std::vector<std::vector<ConvexPiece>> local(parts.prototypes.size());
  for (size_t i = 0; i < parts.prototypes.size(); ++i)
    if (!skip[i]) local[i] = prototypePieces(parts.prototypes[i], stepOptions, options.panelCells);
  // Every instance in the structure: its pieces, its bounding box.
  struct Placed {
    int part = -1;
    std::vector<ConvexPiece> pieces;
    Vec3 lo, hi;
  };
  std::vector<Placed> placed;
  for (size_t i = 0; i < parts.instances.size(); ++i) {
    const StepInstance& in = parts.instances[i];
    if (skip[in.prototype] || local[in.prototype].empty()) continue;
    Placed q;
    q.part = parts.instancePart[i];
    q.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    q.hi = -q.lo;
    const Mat3 R = nearestRotation(in.placement.R);
    for (const ConvexPiece& piece : local[in.prototype]) {
      q.pieces.push_back(movedPiece(piece, R, in.placement.t));
      q.lo = q.lo.cwiseMin(q.pieces.back().lo);
      q.hi = q.hi.cwiseMax(q.pieces.back().hi);
    }
    placed.push_back(std::move(q));
  }
  // The direction from a node to each of its members' other ends (for the spigots).
  auto memberDirection = [&](int nodePart, int memberPart) -> Vec3 {
    const auto& np = model.parts[nodePart];
    const auto& mp = model.parts[memberPart];
    if (np.kind != fabrication::PartKind::kNode) return Vec3::Zero();
    if (mp.kind != fabrication::PartKind::kBeam && mp.kind != fabrication::PartKind::kWeb)
      return Vec3::Zero();
    const auto& m = model.members[mp.element];
    if (m.nodes[0] != np.element && m.nodes[1] != np.element) return Vec3::Zero();
    const int other = m.nodes[0] == np.element ? m.nodes[1] : m.nodes[0];
    return (model.nodes[other].position - model.nodes[np.element].position).normalized();
  };
  std::vector<int> order(placed.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return placed[a].lo.x() < placed[b].lo.x(); });
  int tested = 0;
  for (size_t ia = 0; ia < order.size(); ++ia) {
    const Placed& A = placed[order[ia]];
    for (size_t ib = ia + 1; ib < order.size(); ++ib) {
      const Placed& B = placed[order[ib]];
      if (B.lo.x() > A.hi.x() + tol) break;
      if (!boxesOverlap(A.lo, A.hi, B.lo, B.hi, -tol)) continue;
      ++tested;
      const Vec3 dirAB = memberDirection(A.part, B.part), dirBA = memberDirection(B.part, A.part);
      double worst = 0;
      for (const ConvexPiece& pa : A.pieces) {
        if (!boxesOverlap(pa.lo, pa.hi, B.lo, B.hi, -tol)) continue;
        if (pa.spigot.dot(dirAB) > 0.999) continue;
        for (const ConvexPiece& pb : B.pieces) {
          if (!boxesOverlap(pa.lo, pa.hi, pb.lo, pb.hi, -tol)) continue;
          if (pb.spigot.dot(dirBA) > 0.999) continue;
          worst = std::max(worst, penetrationDepth(pa, pb));
        }
      }
      if (worst > tol) {
        ClashPair c;
        c.a = model.parts[A.part].id;
        c.b = model.parts[B.part].id;
        if (c.b < c.a) std::swap(c.a, c.b);
        c.depthMm = worst;
        checks.clashes.push_back(c);
      }
    }
  }
  std::sort(checks.clashes.begin(), checks.clashes.end(), [](const ClashPair& x, const ClashPair& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  checks.clashesChecked = true;
  checks.contactToleranceMm = tol;
  checks.clashPairsTested = tested;
  checks.clashSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace rotpatch::exporters

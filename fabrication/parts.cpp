#include "fabrication/parts.h"

#include <cmath>

#include "fabrication/space_frame.h"

namespace rotpatch::fabrication {

namespace {

Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 1e-300 ? Vec3(v / n) : fallback;
}

/// Any unit vector normal to x.
Vec3 anyNormal(const Vec3& x) {
  const Vec3 t = std::abs(x.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return x.cross(t).normalized();
}

/// Length, end cuts, end angles, section frame and twist from ends and end normals.
void finishMember(Member& m, double setbackMm) {
  const Vec3 d = m.ends[1] - m.ends[0];
  m.length = d.norm();
  const Vec3 x = unitOr(d, Vec3::UnitX());
  for (int e = 0; e < 2; ++e) {
    const Vec3 out = e == 0 ? x : Vec3(-x);  // from the node into the member
    const Vec3& n = m.endNormals[e];
    // Along the normal (a vertical web) the cut is normal to the member.
    const Vec3 proj = out - out.dot(n) * n;
    const Vec3 dir = proj.norm() > 1e-9 ? Vec3(proj.normalized()) : out;
    m.endCuts[e].point = m.ends[e] + setbackMm * out;
    m.endCuts[e].normal = -dir;  // towards the node, away from the body
    m.endAngles[e] = std::acos(std::clamp(std::abs(out.dot(dir)), 0.0, 1.0));
  }
  const Vec3 zSum = m.endNormals[0] + m.endNormals[1];
  Vec3 z = zSum - zSum.dot(x) * x;
  z = z.norm() > 1e-6 * std::max(1.0, zSum.norm()) ? Vec3(z.normalized()) : anyNormal(x);
  z = (z - z.dot(x) * x).normalized();
  const Vec3 y = z.cross(x);
  m.sectionFrame.col(0) = x;
  m.sectionFrame.col(1) = y;
  m.sectionFrame.col(2) = z;
  const Vec3 n0 = m.endNormals[0] - m.endNormals[0].dot(x) * x;
  const Vec3 n1 = m.endNormals[1] - m.endNormals[1].dot(x) * x;
  m.twist =
      (n0.norm() > 1e-12 && n1.norm() > 1e-12) ? std::atan2(x.dot(n0.cross(n1)), n0.dot(n1)) : 0.0;
}

}  // namespace

std::vector<Vec3> nodePoints(const FabricationModel& model, int node) {
  const Node& n = model.nodes[node];
  std::vector<Vec3> pts{n.position};
  for (int mi : n.members) {
    const Member& m = model.members[mi];
    const Vec3 other = m.nodes[0] == node ? m.ends[1] : m.ends[0];
    pts.push_back(n.position + kPointOffsetMm * unitOr(other - n.position, n.normal));
  }
  return pts;
}

std::vector<Vec3> memberPoints(const Member& m) {
  return {m.ends[0], m.ends[1], m.ends[0] + kPointOffsetMm * m.endNormals[0],
          m.ends[1] + kPointOffsetMm * m.endNormals[1]};
}

std::vector<Vec3> panelPoints(const Panel& panel) {
  std::vector<Vec3> pts = panel.surface.corners;
  const auto type = panel.surface.type;
  if (pts.size() == 4 &&
      (type == PanelSurfaceType::kRotational || type == PanelSurfaceType::kGrid)) {
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) pts.push_back(panel.surface.point(a / 2.0, b / 2.0));
  }
  return pts;
}

StructureParts buildStructure(const QuadTopology& topo, const std::vector<Vec3>& V,
                              FabricationModel& model) {
  StructureParts sp;
  sp.vertices = V;
  const int nV = topo.numVertices, nF = static_cast<int>(topo.faces.size());
  // Panels: corners, centre, Newell normal.
  model.panels.assign(nF, Panel{});
  for (int f = 0; f < nF; ++f) {
    Panel& p = model.panels[f];
    p.face = f;
    p.vertices = topo.faces[f];
    Vec3 c = Vec3::Zero(), nn = Vec3::Zero();
    const int k = static_cast<int>(p.vertices.size());
    for (int i = 0; i < k; ++i) {
      const Vec3& a = V[p.vertices[i]];
      const Vec3& b = V[p.vertices[(i + 1) % k]];
      c += a;
      nn += a.cross(b);
    }
    p.centre = c / k;
    p.normal = unitOr(nn, Vec3::UnitZ());
    p.surface.corners.clear();
    for (int v : p.vertices) p.surface.corners.push_back(V[v]);
    p.surface.type = k == 4 ? PanelSurfaceType::kBilinear : PanelSurfaceType::kPlanar;
    p.jointOutline = p.surface.corners;
  }
  // Top nodes: one per vertex; normal from the fan of incident faces.
  model.nodes.assign(nV, Node{});
  sp.nodeKeys.resize(nV);
  for (int v = 0; v < nV; ++v) {
    Node& n = model.nodes[v];
    n.layer = Layer::kTop;
    n.source = v;
    n.position = V[v];
    n.boundary = topo.boundary[v];
    Vec3 s = Vec3::Zero();
    const auto& nb = topo.neighbours[v];
    for (size_t k = 0; k < nb.size(); ++k)
      if (topo.starFaces[v][k] >= 0)
        s += (V[nb[k]] - V[v]).cross(V[nb[(k + 1) % nb.size()]] - V[v]);
    Vec3 fallback = Vec3::UnitZ();
    if (!topo.vertexFaces[v].empty()) fallback = model.panels[topo.vertexFaces[v][0]].normal;
    n.normal = unitOr(s, fallback);
    sp.nodeKeys[v] = {PartKey::kTopNode, v, -1};
  }
  // Top chords: one per edge.
  const int nE = static_cast<int>(topo.edges.size());
  model.members.assign(nE, Member{});
  sp.memberKeys.resize(nE);
  for (int e = 0; e < nE; ++e) {
    Member& m = model.members[e];
    m.kind = PartKind::kBeam;
    m.layer = Layer::kTop;
    m.edge = e;
    m.nodes = {topo.edges[e][0], topo.edges[e][1]};
    sp.memberKeys[e] = {PartKey::kTopChord, topo.edges[e][0], topo.edges[e][1]};
  }
  addSpaceFrame(topo, model, sp);
  // Member geometry from the nodes.
  for (size_t i = 0; i < model.members.size(); ++i) {
    Member& m = model.members[i];
    for (int e = 0; e < 2; ++e) {
      m.ends[e] = model.nodes[m.nodes[e]].position;
      m.endNormals[e] = model.nodes[m.nodes[e]].normal;
    }
    finishMember(m, model.nodeSetbackMm);
  }
  return sp;
}

}  // namespace rotpatch::fabrication

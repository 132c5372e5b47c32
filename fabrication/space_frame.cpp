#include "fabrication/space_frame.h"

#include <algorithm>

namespace rotpatch::fabrication {

namespace {

int addMember(FabricationModel& model, StructureParts& sp, PartKind kind, Layer layer, int n0,
              int n1, PartKey key, int edge = -1) {
  Member m;
  m.kind = kind;
  m.layer = layer;
  m.nodes = {n0, n1};
  m.edge = edge;
  model.members.push_back(m);
  sp.memberKeys.push_back(key);
  return static_cast<int>(model.members.size()) - 1;
}

int addNode(FabricationModel& model, StructureParts& sp, Layer layer, int source,
            const Vec3& position, const Vec3& normal, PartKey key) {
  Node n;
  n.layer = layer;
  n.source = source;
  n.position = position;
  n.normal = normal;
  model.nodes.push_back(n);
  sp.nodeKeys.push_back(key);
  sp.nodeFixed.push_back(1);
  sp.nodeGroup.push_back(1);
  return static_cast<int>(model.nodes.size()) - 1;
}

}  // namespace

void addSpaceFrame(const QuadTopology& topo, FabricationModel& model, StructureParts& sp) {
  const int nV = topo.numVertices, nF = static_cast<int>(topo.faces.size());
  const int nE = static_cast<int>(topo.edges.size());
  sp.nodeFixed.assign(model.nodes.size(), 1);
  sp.nodeGroup.assign(model.nodes.size(), 1);
  const double D = model.depthMm;
  const size_t extraMembers = model.frame == FrameType::kSquare ? nV + 3 * nE : 4 * nF + nE;
  if (model.frame != FrameType::kNone) {
    model.members.reserve(model.members.size() + extraMembers);
    sp.memberKeys.reserve(model.members.capacity());
    model.nodes.reserve(model.nodes.size() + std::max(nV, nF));
  }
  switch (model.frame) {
    case FrameType::kNone: {
      for (int v = 0; v < nV; ++v)
        for (int w : topo.neighbours[v]) model.nodes[v].members.push_back(topo.edgeOf(v, w));
      break;
    }
    case FrameType::kSquare: {
      for (int v = 0; v < nV; ++v) {
        const Node top = model.nodes[v];
        addNode(model, sp, Layer::kBottom, v, top.position - D * top.normal, top.normal,
                {PartKey::kBottomNode, v, -1});
      }
      std::vector<int> vertical(nV), bottomChord(nE);
      std::vector<std::array<int, 2>> diag(nE, {-1, -1});
      for (int v = 0; v < nV; ++v)
        vertical[v] = addMember(model, sp, PartKind::kWeb, Layer::kWeb, v, nV + v,
                                {PartKey::kVertical, v, -1});
      for (int e = 0; e < nE; ++e) {
        const int a = topo.edges[e][0], b = topo.edges[e][1];
        bottomChord[e] = addMember(model, sp, PartKind::kBeam, Layer::kBottom, nV + a, nV + b,
                                   {PartKey::kBottomChord, a, b}, e);
      }
      if (model.diagonals)
        for (int e = 0; e < nE; ++e) {
          const int a = topo.edges[e][0], b = topo.edges[e][1];
          diag[e][0] = addMember(model, sp, PartKind::kWeb, Layer::kWeb, a, nV + b,
                                 {PartKey::kDiagonal, a, b}, e);
          diag[e][1] = addMember(model, sp, PartKind::kWeb, Layer::kWeb, b, nV + a,
                                 {PartKey::kDiagonal, b, a}, e);
        }
      // Diagonal from top x to bottom y' of edge e.
      auto diagonal = [&](int e, int x) { return diag[e][topo.edges[e][0] == x ? 0 : 1]; };
      for (int v = 0; v < nV; ++v) {
        auto& top = model.nodes[v].members;
        auto& bottom = model.nodes[nV + v].members;
        top = {vertical[v]};
        bottom = {vertical[v]};
        for (int w : topo.neighbours[v]) {
          const int e = topo.edgeOf(v, w);
          top.push_back(e);
          bottom.push_back(bottomChord[e]);
          if (model.diagonals) {
            top.push_back(diagonal(e, v));
            bottom.push_back(diagonal(e, w));
          }
        }
        for (int n : {v, nV + v}) {
          sp.nodeFixed[n] = 2;
          sp.nodeGroup[n] = model.diagonals ? 2 : 1;
        }
      }
      break;
    }
    case FrameType::kDiagonal: {
      for (int f = 0; f < nF; ++f) {
        const Panel& p = model.panels[f];
        addNode(model, sp, Layer::kBottom, f, p.centre - D * p.normal, p.normal,
                {PartKey::kFaceNode, f, -1});
      }
      std::vector<std::vector<int>> web(nF);
      std::vector<int> dual(nE, -1);
      for (int f = 0; f < nF; ++f)
        for (int v : topo.faces[f])
          web[f].push_back(addMember(model, sp, PartKind::kWeb, Layer::kWeb, v, nV + f,
                                     {PartKey::kFaceWeb, f, v}));
      for (int e = 0; e < nE; ++e) {
        int f = topo.edgeFaces[e][0], g = topo.edgeFaces[e][1];
        if (f < 0 || g < 0) continue;
        if (f > g) std::swap(f, g);
        dual[e] = addMember(model, sp, PartKind::kBeam, Layer::kBottom, nV + f, nV + g,
                            {PartKey::kDualChord, f, g}, e);
      }
      auto webOf = [&](int f, int v) {
        const auto& c = topo.faces[f];
        return web[f][std::find(c.begin(), c.end(), v) - c.begin()];
      };
      for (int v = 0; v < nV; ++v) {
        auto& top = model.nodes[v].members;
        top.clear();
        const auto& nb = topo.neighbours[v];
        for (size_t k = 0; k < nb.size(); ++k) {
          top.push_back(topo.edgeOf(v, nb[k]));
          if (topo.starFaces[v][k] >= 0) top.push_back(webOf(topo.starFaces[v][k], v));
        }
      }
      for (int f = 0; f < nF; ++f) {
        auto& bottom = model.nodes[nV + f].members;
        for (size_t k = 0; k < topo.faces[f].size(); ++k) {
          bottom.push_back(web[f][k]);
          const int e = topo.faceEdges[f][k];
          if (dual[e] >= 0) bottom.push_back(dual[e]);
        }
      }
      break;
    }
  }
}

}  // namespace rotpatch::fabrication
